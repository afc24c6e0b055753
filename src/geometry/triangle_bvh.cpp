#include "triangle_bvh.h"

#include <algorithm>
#include <cassert>
#include <cmath>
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
    largest_coordinate = std::max({largest_coordinate, std::abs(lower[axis]), std::abs(upper[axis])});
  }
  slack_ = 1e-12 * (norm(upper - lower) + largest_coordinate);

  std::vector<std::uint32_t> order(face_count);
  for (std::uint32_t f = 0; f < face_count; ++f) order[f] = f;
  nodes_.reserve(2 * std::size_t{face_count} / LEAF_SIZE + 2);
  nodes_.emplace_back();
  build(0, 0, face_count, order, by_face, centroids, 0);

  triangles_.resize(face_count);
  pseudonormals_.resize(face_count);
  for (std::uint32_t i = 0; i < face_count; ++i) {
    triangles_[i] = by_face[order[i]];
    pseudonormals_[i] = normals_by_face[order[i]];
  }
}

void TriangleBvh::build(std::uint32_t node, std::uint32_t begin, std::uint32_t end,
                        std::vector<std::uint32_t>& order, const std::vector<Triangle>& by_face,
                        const std::vector<Vec3>& centroids, int depth) {
  Vec3 lower = by_face[order[begin]].a;
  Vec3 upper = lower;
  Vec3 centroid_lower = centroids[order[begin]];
  Vec3 centroid_upper = centroid_lower;
  for (std::uint32_t i = begin; i < end; ++i) {
    const Triangle& t = by_face[order[i]];
    const Vec3& centroid = centroids[order[i]];
    for (int axis = 0; axis < 3; ++axis) {
      lower[axis] = std::min({lower[axis], t.a[axis], t.b[axis], t.c[axis]});
      upper[axis] = std::max({upper[axis], t.a[axis], t.b[axis], t.c[axis]});
      centroid_lower[axis] = std::min(centroid_lower[axis], centroid[axis]);
      centroid_upper[axis] = std::max(centroid_upper[axis], centroid[axis]);
    }
  }
  nodes_[node].lower = lower;
  nodes_[node].upper = upper;

  const std::uint32_t count = end - begin;
  if (count <= LEAF_SIZE || depth >= MAX_DEPTH) {
    // Face order inside a leaf fixes which of two equidistant faces a query reports: make it
    // independent of the standard library's nth_element.
    std::sort(order.begin() + begin, order.begin() + end);
    nodes_[node].first = begin;
    nodes_[node].count = count;
    return;
  }

  const Vec3 extent = centroid_upper - centroid_lower;
  int axis = 0;
  if (extent.y > extent[axis]) axis = 1;
  if (extent.z > extent[axis]) axis = 2;
  const std::uint32_t middle = begin + count / 2;
  // A total order (ties by face number), so that both halves are determined uniquely.
  std::nth_element(order.begin() + begin, order.begin() + middle, order.begin() + end,
                   [&](std::uint32_t i, std::uint32_t j) {
                     const double ci = centroids[i][axis];
                     const double cj = centroids[j][axis];
                     return ci < cj || (ci == cj && i < j);
                   });

  const auto left = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  nodes_.emplace_back();
  nodes_[node].first = left;
  nodes_[node].count = 0;
  build(left, begin, middle, order, by_face, centroids, depth + 1);
  build(left + 1, middle, end, order, by_face, centroids, depth + 1);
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

const Vec3& TriangleBvh::outward_pseudonormal(const Hit& hit) const {
  return pseudonormals_[hit.triangle][static_cast<int>(hit.feature)];
}

}  // namespace pebblepack::geometry
