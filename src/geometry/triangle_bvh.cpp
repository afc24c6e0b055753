#include "triangle_bvh.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

namespace pebblepack::geometry {

using core::Vec3;

TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                        const Vec3& c) {
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const Vec3 ap = p - a;
  const double d1 = dot(ab, ap);
  const double d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, TriangleFeature::vertex_a};

  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp);
  const double d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, TriangleFeature::vertex_b};

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, TriangleFeature::edge_ab};
  }

  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp);
  const double d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, TriangleFeature::vertex_c};

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, TriangleFeature::edge_ca};
  }

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), TriangleFeature::edge_bc};
  }

  const double denominator = 1.0 / (va + vb + vc);
  const double v = vb * denominator;
  const double w = vc * denominator;
  return {a + v * ab + w * ac, TriangleFeature::face};
}

namespace {

Vec3 unit(const Vec3& v) {
  const double length = norm(v);
  return length > 0.0 ? v * (1.0 / length) : v;
}

/// Angle between u and v, accurate also near 0 and pi.
double angle_between(const Vec3& u, const Vec3& v) {
  return std::atan2(norm(cross(u, v)), dot(u, v));
}

/// An axis-aligned box grown point by point (empty until the first).
struct Bounds {
  static constexpr double EMPTY = std::numeric_limits<double>::infinity();
  Vec3 lower{EMPTY, EMPTY, EMPTY};
  Vec3 upper{-EMPTY, -EMPTY, -EMPTY};

  void grow(const Vec3& p) {
    for (int axis = 0; axis < 3; ++axis) {
      lower[axis] = std::min(lower[axis], p[axis]);
      upper[axis] = std::max(upper[axis], p[axis]);
    }
  }
  void grow(const Bounds& other) {
    for (int axis = 0; axis < 3; ++axis) {
      lower[axis] = std::min(lower[axis], other.lower[axis]);
      upper[axis] = std::max(upper[axis], other.upper[axis]);
    }
  }
  /// Half the surface area (0 when empty or flat in two axes).
  double half_area() const {
    if (!(upper.x >= lower.x)) return 0.0;
    const Vec3 e = upper - lower;
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
};

/// Squared distance from `p` to the box [lower, upper] (0 inside).
inline double box_distance2(const Vec3& p, const Vec3& lower, const Vec3& upper) {
  const double dx = std::max(std::max(lower.x - p.x, p.x - upper.x), 0.0);
  const double dy = std::max(std::max(lower.y - p.y, p.y - upper.y), 0.0);
  const double dz = std::max(std::max(lower.z - p.z, p.z - upper.z), 0.0);
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

TriangleBvh::TriangleBvh(const std::vector<Vec3>& vertices,
                         const std::vector<std::array<std::uint32_t, 3>>& faces) {
  const auto face_count = static_cast<std::uint32_t>(faces.size());
  std::vector<Triangle> by_face(face_count);
  std::vector<Vec3> centroids(face_count);
  std::vector<Vec3> face_normals(face_count);
  std::vector<Vec3> vertex_normals(vertices.size());
  for (std::uint32_t f = 0; f < face_count; ++f) {
    const auto& face = faces[f];
    const Vec3& a = vertices[face[0]];
    const Vec3& b = vertices[face[1]];
    const Vec3& c = vertices[face[2]];
    const Vec3 n = unit(cross(b - a, c - a));
    const Triangle t{a, b, c, n};
    by_face[f] = t;
    centroids[f] = (a + b + c) * (1.0 / 3.0);
    face_normals[f] = n;
    vertex_normals[face[0]] += angle_between(t.b - t.a, t.c - t.a) * n;
    vertex_normals[face[1]] += angle_between(t.c - t.b, t.a - t.b) * n;
    vertex_normals[face[2]] += angle_between(t.a - t.c, t.b - t.c) * n;
  }

  // Each directed edge u->v of a closed, consistently oriented mesh has exactly one twin v->u,
  // on the neighbouring face.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> directed;
  directed.reserve(3 * std::size_t{face_count});
  const auto key = [](std::uint32_t u, std::uint32_t v) {
    return (std::uint64_t{u} << 32) | std::uint64_t{v};
  };
  for (std::uint32_t f = 0; f < face_count; ++f) {
    for (int e = 0; e < 3; ++e) directed.emplace_back(key(faces[f][e], faces[f][(e + 1) % 3]), f);
  }
  std::sort(directed.begin(), directed.end());
  const auto twin_face = [&](std::uint32_t u, std::uint32_t v) {
    const auto it = std::lower_bound(directed.begin(), directed.end(),
                                     std::make_pair(key(v, u), std::uint32_t{0}));
    assert(it != directed.end() && it->first == key(v, u));
    return it->second;
  };

  std::vector<Pseudonormals> normals_by_face(face_count);
  for (std::uint32_t f = 0; f < face_count; ++f) {
    const auto& face = faces[f];
    Pseudonormals& n = normals_by_face[f];
    n[static_cast<int>(TriangleFeature::face)] = face_normals[f];
    n[static_cast<int>(TriangleFeature::vertex_a)] = unit(vertex_normals[face[0]]);
    n[static_cast<int>(TriangleFeature::vertex_b)] = unit(vertex_normals[face[1]]);
    n[static_cast<int>(TriangleFeature::vertex_c)] = unit(vertex_normals[face[2]]);
    // Both faces meet the edge at an angle of pi: equal weights.
    n[static_cast<int>(TriangleFeature::edge_ab)] =
        unit(face_normals[f] + face_normals[twin_face(face[0], face[1])]);
    n[static_cast<int>(TriangleFeature::edge_bc)] =
        unit(face_normals[f] + face_normals[twin_face(face[1], face[2])]);
    n[static_cast<int>(TriangleFeature::edge_ca)] =
        unit(face_normals[f] + face_normals[twin_face(face[2], face[0])]);
  }

  Vec3 lower = by_face[0].a;
  Vec3 upper = lower;
  for (const Triangle& t : by_face) {
    for (const Vec3* v : {&t.a, &t.b, &t.c}) {
      for (int axis = 0; axis < 3; ++axis) {
        lower[axis] = std::min(lower[axis], (*v)[axis]);
        upper[axis] = std::max(upper[axis], (*v)[axis]);
      }
    }
  }
  double largest_coordinate = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    largest_coordinate =
        std::max({largest_coordinate, std::abs(lower[axis]), std::abs(upper[axis])});
  }
  slack_ = 1e-12 * (norm(upper - lower) + largest_coordinate);

  std::vector<std::uint32_t> order(face_count);
  for (std::uint32_t f = 0; f < face_count; ++f) order[f] = f;
  nodes_.reserve(2 * std::size_t{face_count} / LEAF_SIZE + 2);
  nodes_.emplace_back();
  build(0, 0, face_count, order, by_face, centroids, 0);

  triangles_.resize(face_count);
  pseudonormals_.resize(face_count);
  planes_.resize(face_count);
  for (std::uint32_t i = 0; i < face_count; ++i) {
    const Triangle& t = by_face[order[i]];
    triangles_[i] = t;
    pseudonormals_[i] = normals_by_face[order[i]];
    // Counter-clockwise seen against the normal: edge x normal points away from the third vertex.
    Planes& s = planes_[i];
    s.normal = t.normal;
    s.offset = dot(t.normal, t.a);
    s.edge_normal = {unit(cross(t.b - t.a, t.normal)), unit(cross(t.c - t.b, t.normal)),
                     unit(cross(t.a - t.c, t.normal))};
    s.edge_offset = {dot(s.edge_normal[0], t.a), dot(s.edge_normal[1], t.b),
                     dot(s.edge_normal[2], t.c)};
  }
}

void TriangleBvh::build(std::uint32_t node, std::uint32_t begin, std::uint32_t end,
                        std::vector<std::uint32_t>& order, const std::vector<Triangle>& by_face,
                        const std::vector<Vec3>& centroids, int depth) {
  const auto triangle_bounds = [](const Triangle& t) {
    Bounds b;
    b.grow(t.a);
    b.grow(t.b);
    b.grow(t.c);
    return b;
  };
  Bounds box;
  Bounds centroid_box;
  for (std::uint32_t i = begin; i < end; ++i) {
    box.grow(triangle_bounds(by_face[order[i]]));
    centroid_box.grow(centroids[order[i]]);
  }
  nodes_[node].lower = box.lower;
  nodes_[node].upper = box.upper;

  const std::uint32_t count = end - begin;
  if (count <= LEAF_SIZE || depth >= MAX_DEPTH) {
    // Face order inside a leaf fixes which of two equidistant faces a query reports: make it
    // independent of the standard library's partitioning.
    std::sort(order.begin() + begin, order.begin() + end);
    nodes_[node].first = begin;
    nodes_[node].count = count;
    return;
  }

  // Binned surface-area heuristic: of the planes between SAH_BINS bins of the centroids along
  // each axis, the one minimising area(left) * count(left) + area(right) * count(right). Long
  // thin faces (a faceted cylinder's sides, the fans of its caps) then end up in subtrees apart
  // from the faces they cross, which halves the nodes a query visits compared with a median
  // split.
  const Vec3 extent = centroid_box.upper - centroid_box.lower;
  const auto bin_of = [&](std::uint32_t face, int axis) {
    const double t = (centroids[face][axis] - centroid_box.lower[axis]) / extent[axis];
    return std::min(SAH_BINS - 1, static_cast<int>(t * SAH_BINS));
  };
  double best_cost = std::numeric_limits<double>::infinity();
  int best_axis = -1;
  int best_plane = 0;  // faces in bins <= best_plane go left
  for (int axis = 0; axis < 3; ++axis) {
    if (!(extent[axis] > 0.0)) continue;
    std::array<Bounds, SAH_BINS> bins;
    std::array<std::uint32_t, SAH_BINS> counts{};
    for (std::uint32_t i = begin; i < end; ++i) {
      const auto bin = static_cast<std::size_t>(bin_of(order[i], axis));
      bins[bin].grow(triangle_bounds(by_face[order[i]]));
      ++counts[bin];
    }
    std::array<double, SAH_BINS> right_cost{};  // cost of bins [b, SAH_BINS)
    Bounds right;
    std::uint32_t right_count = 0;
    for (std::size_t b = SAH_BINS - 1; b > 0; --b) {
      right.grow(bins[b]);
      right_count += counts[b];
      right_cost[b] = right.half_area() * right_count;
    }
    Bounds left;
    std::uint32_t left_count = 0;
    for (std::size_t b = 0; b + 1 < SAH_BINS; ++b) {
      left.grow(bins[b]);
      left_count += counts[b];
      if (left_count == 0 || left_count == count) continue;
      const double cost = left.half_area() * left_count + right_cost[b + 1];
      if (cost < best_cost) {
        best_cost = cost;
        best_axis = axis;
        best_plane = static_cast<int>(b);
      }
    }
  }

  std::uint32_t middle = begin + count / 2;
  if (best_axis >= 0) {
    const auto split =
        std::partition(order.begin() + begin, order.begin() + end,
                       [&](std::uint32_t f) { return bin_of(f, best_axis) <= best_plane; });
    middle = static_cast<std::uint32_t>(split - order.begin());
  } else {
    // All centroids in one bin of every axis: halve by count along the longest axis, in a total
    // order (ties by face number) so that both halves are determined uniquely.
    int axis = 0;
    if (extent.y > extent[axis]) axis = 1;
    if (extent.z > extent[axis]) axis = 2;
    std::nth_element(order.begin() + begin, order.begin() + middle, order.begin() + end,
                     [&](std::uint32_t i, std::uint32_t j) {
                       const double ci = centroids[i][axis];
                       const double cj = centroids[j][axis];
                       return ci < cj || (ci == cj && i < j);
                     });
  }

  const auto left_child = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  nodes_.emplace_back();
  nodes_[node].first = left_child;
  nodes_[node].count = 0;
  build(left_child, begin, middle, order, by_face, centroids, depth + 1);
  build(left_child + 1, middle, end, order, by_face, centroids, depth + 1);
}

bool TriangleBvh::closest(const Vec3& p, double max_distance2, Hit& hit) const {
  struct Entry {
    std::uint32_t node;
    double distance2;
  };
  std::array<Entry, MAX_DEPTH + 4> stack;
  int top = 0;
  double best = max_distance2;
  // A box or plane is skipped only when farther than the best distance plus the slack: then no
  // rounding can make a face in it the nearest.
  const auto threshold_of = [&](double distance2) {
    const double reach = std::sqrt(distance2) + slack_;
    return reach * reach;
  };
  double threshold = threshold_of(best);
  bool found = false;

  const double root = box_distance2(p, nodes_[0].lower, nodes_[0].upper);
  if (!(root < threshold)) return false;
  stack[top++] = {0, root};
  while (top > 0) {
    const Entry entry = stack[--top];
    if (entry.distance2 >= threshold) continue;
    const Node& node = nodes_[entry.node];
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const Triangle& t = triangles_[i];
        const double plane = dot(p - t.a, t.normal);
        if (plane * plane >= threshold) continue;
        const TrianglePoint q = closest_point_on_triangle(p, t.a, t.b, t.c);
        const double d2 = norm2(p - q.point);
        if (d2 < best) {
          best = d2;
          threshold = threshold_of(best);
          found = true;
          hit.distance2 = d2;
          hit.triangle = i;
          hit.feature = q.feature;
          hit.point = q.point;
        }
      }
      continue;
    }
    const Node& left = nodes_[node.first];
    const Node& right = nodes_[node.first + 1];
    const double dl = box_distance2(p, left.lower, left.upper);
    const double dr = box_distance2(p, right.lower, right.upper);
    // The nearer child goes on top, so that it is searched first and tightens the bound.
    assert(top + 2 <= static_cast<int>(stack.size()));
    if (dl <= dr) {
      if (dr < threshold) stack[top++] = {node.first + 1, dr};
      if (dl < threshold) stack[top++] = {node.first, dl};
    } else {
      if (dl < threshold) stack[top++] = {node.first, dl};
      if (dr < threshold) stack[top++] = {node.first + 1, dr};
    }
  }
  return found;
}

bool TriangleBvh::any_within(const Vec3& p, double distance2) const {
  std::array<std::uint32_t, MAX_DEPTH + 4> stack;
  int top = 0;
  if (!(box_distance2(p, nodes_[0].lower, nodes_[0].upper) < distance2)) return false;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const Triangle& t = triangles_[i];
        const double plane = dot(p - t.a, t.normal);
        if (plane * plane >= distance2) continue;
        if (norm2(p - closest_point_on_triangle(p, t.a, t.b, t.c).point) < distance2) return true;
      }
      continue;
    }
    const Node& left = nodes_[node.first];
    const Node& right = nodes_[node.first + 1];
    const double dl = box_distance2(p, left.lower, left.upper);
    const double dr = box_distance2(p, right.lower, right.upper);
    assert(top + 2 <= static_cast<int>(stack.size()));
    // Nearer child on top: the likelier to hold a triangle within reach.
    if (dl <= dr) {
      if (dr < distance2) stack[top++] = node.first + 1;
      if (dl < distance2) stack[top++] = node.first;
    } else {
      if (dl < distance2) stack[top++] = node.first;
      if (dr < distance2) stack[top++] = node.first + 1;
    }
  }
  return false;
}

bool TriangleBvh::closest_among(const Vec3& p, const std::uint32_t* candidates,
                                std::size_t count, Hit& hit) const {
  double best = std::numeric_limits<double>::infinity();
  double threshold = best;
  bool found = false;
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t i = candidates[k];
    const Planes& s = planes_[i];
    // Skipped by the plane alone, or with an edge plane (see Planes), against the best so far
    // plus the slack of closest().
    const double plane = s.plane(p);
    const double plane2 = plane * plane;
    if (plane2 >= threshold) continue;
    const double b0 = s.edge(0, p);
    if (b0 > 0.0 && plane2 + b0 * b0 >= threshold) continue;
    const double b1 = s.edge(1, p);
    if (b1 > 0.0 && plane2 + b1 * b1 >= threshold) continue;
    const double b2 = s.edge(2, p);
    if (b2 > 0.0 && plane2 + b2 * b2 >= threshold) continue;
    TrianglePoint q;
    if (b0 > 0.0 || b1 > 0.0 || b2 > 0.0) {
      const Triangle& t = triangles_[i];
      q = closest_point_on_triangle(p, t.a, t.b, t.c);
    } else {
      q = {p - s.normal * plane, TriangleFeature::face};
    }
    // As in closest(): the distance of the point reported, so that the offset to it over the
    // distance is a unit vector to rounding.
    const double d2 = norm2(p - q.point);
    if (d2 < best) {
      best = d2;
      const double reach = std::sqrt(d2) + slack_;
      threshold = reach * reach;
      found = true;
      hit.distance2 = d2;
      hit.triangle = i;
      hit.feature = q.feature;
      hit.point = q.point;
    }
  }
  return found;
}

bool TriangleBvh::collect_within(const Vec3& p, double distance2, std::size_t max_count,
                                 std::vector<std::uint32_t>& out) const {
  const double reach = std::sqrt(distance2) + slack_;
  const double threshold = reach * reach;
  std::array<std::uint32_t, MAX_DEPTH + 4> stack;
  int top = 0;
  std::size_t appended = 0;
  if (!(box_distance2(p, nodes_[0].lower, nodes_[0].upper) < threshold)) return true;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const Triangle& t = triangles_[i];
        const double plane = dot(p - t.a, t.normal);
        if (plane * plane >= threshold) continue;
        if (!(distance2_lower_bound(i, p) < threshold)) continue;
        if (++appended > max_count) return false;
        out.push_back(i);
      }
      continue;
    }
    assert(top + 2 <= static_cast<int>(stack.size()));
    for (std::uint32_t child = node.first; child < node.first + 2; ++child) {
      if (box_distance2(p, nodes_[child].lower, nodes_[child].upper) < threshold) {
        stack[top++] = child;
      }
    }
  }
  return true;
}

const Vec3& TriangleBvh::outward_pseudonormal(const Hit& hit) const {
  return pseudonormals_[hit.triangle][static_cast<int>(hit.feature)];
}

}  // namespace pebblepack::geometry
