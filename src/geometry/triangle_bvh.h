#pragma once

// Bounding-volume hierarchy over the faces of a closed triangle mesh, answering nearest-point
// queries, with the angle-weighted pseudonormals that give the side of the surface a point is on
// (private to src/geometry).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "pebblepack/core/vec3.h"

namespace pebblepack::geometry {

/// Which part of a triangle abc holds the point nearest to a query point.
enum class TriangleFeature : std::uint8_t {
  face,
  vertex_a,
  vertex_b,
  vertex_c,
  edge_ab,
  edge_bc,
  edge_ca
};

/// The point of triangle abc nearest to a query point and the feature it lies on.
struct TrianglePoint {
  core::Vec3 point;
  TriangleFeature feature = TriangleFeature::face;
};

/// Exact nearest point of triangle abc to `p` by Voronoi regions of its features (Ericson,
/// Real-Time Collision Detection, section 5.1.5).
TrianglePoint closest_point_on_triangle(const core::Vec3& p, const core::Vec3& a,
                                        const core::Vec3& b, const core::Vec3& c);

/// Cross product.
constexpr core::Vec3 cross(const core::Vec3& a, const core::Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// A nearest-triangle answer.
struct TriangleHit {
  double distance2 = std::numeric_limits<double>::infinity();  ///< squared distance
  std::uint32_t triangle = 0;  ///< triangle in the tree's own order
  TriangleFeature feature = TriangleFeature::face;
  core::Vec3 point;  ///< the nearest point of the surface
};

/// AABB tree over the triangles of a closed, consistently outward-oriented mesh, split by a binned
/// surface-area heuristic and stored as a flat node array (the two children of a node adjacent).
class TriangleBvh {
 public:
  /// A nearest-triangle answer.
  using Hit = TriangleHit;

  /// Builds the tree over `faces` (indices into `vertices`), which must form a validated closed,
  /// consistently oriented mesh: the pseudonormals need each edge's two faces.
  TriangleBvh(const std::vector<core::Vec3>& vertices,
              const std::vector<std::array<std::uint32_t, 3>>& faces);

  /// The nearest triangle to `p` if it is closer than sqrt(max_distance2) (into `hit`), else false
  /// with `hit` untouched. Subtrees whose boxes are farther than the best so far are skipped, so a
  /// small bound ("is any triangle within r?") stops early. Skipping keeps a slack far above
  /// rounding, and the traversal order depends on the point alone: the answer, ties included, is
  /// bit for bit the one an unbounded query gives whenever that one is within the bound.
  bool closest(const core::Vec3& p, double max_distance2, Hit& hit) const;

  /// Whether some triangle is closer to `p` than sqrt(distance2); stops at the first one found.
  bool any_within(const core::Vec3& p, double distance2) const;

  /// The nearest to `p` of the triangles candidates[0, count) (tree order), as closest() would
  /// find it among them without bound: the first of the list at the smallest distance. False only
  /// for an empty list or a NaN point.
  bool closest_among(const core::Vec3& p, const std::uint32_t* candidates, std::size_t count,
                     Hit& hit) const;

  /// Appends to `out` (tree order) every triangle nearer to `p` than sqrt(distance2) plus the
  /// pruning slack, and some farther (those that distance2_lower_bound does not rule out); false,
  /// with `out` partly filled, as soon as more than `max_count` have been appended.
  bool collect_within(const core::Vec3& p, double distance2, std::size_t max_count,
                      std::vector<std::uint32_t>& out) const;

  /// Squared distance from `p` to triangle `triangle` (tree order).
  double distance2_to(std::uint32_t triangle, const core::Vec3& p) const {
    const Planes& s = planes_[triangle];
    if (s.edge(0, p) <= 0.0 && s.edge(1, p) <= 0.0 && s.edge(2, p) <= 0.0) {
      const double plane = s.plane(p);  // over the face: its plane is nearest
      return plane * plane;
    }
    const Triangle& t = triangles_[triangle];
    return norm2(p - closest_point_on_triangle(p, t.a, t.b, t.c).point);
  }

  /// A lower bound of distance2_to(triangle, p), cheaper: by the triangle's plane and the edge
  /// planes (see edge_normals_).
  double distance2_lower_bound(std::uint32_t triangle, const core::Vec3& p) const {
    const Planes& s = planes_[triangle];
    const double plane = s.plane(p);
    const double beyond = std::max({0.0, s.edge(0, p), s.edge(1, p), s.edge(2, p)});
    return plane * plane + beyond * beyond;
  }

  /// A lower bound of the distance from any point of the cube about `centre` with half edge
  /// `half_edge` to triangle `triangle`: by the triangle's plane and edge planes.
  double box_distance_lower_bound(std::uint32_t triangle, const core::Vec3& centre,
                                  double half_edge) const {
    const Planes& s = planes_[triangle];
    // The largest change of dot(x, n) over the cube.
    const auto reach = [half_edge](const core::Vec3& n) {
      return half_edge * (std::abs(n.x) + std::abs(n.y) + std::abs(n.z));
    };
    const double plane = std::max(0.0, std::abs(s.plane(centre)) - reach(s.normal));
    const double beyond = std::max({0.0, s.edge(0, centre) - reach(s.edge_normal[0]),
                                    s.edge(1, centre) - reach(s.edge_normal[1]),
                                    s.edge(2, centre) - reach(s.edge_normal[2])});
    return std::sqrt(plane * plane + beyond * beyond);
  }

  /// Pruning slack (see closest()).
  double slack() const { return slack_; }

  /// Unit outward angle-weighted pseudonormal at the feature of `hit` (Baerentzen & Aanaes, IEEE
  /// TVCG 11(3), 2005): the face normal inside a face, the mean of the two face normals on an
  /// edge, the incident face normals weighted by their angles at a vertex. The sign of
  /// dot(p - hit.point, pseudonormal) tells outside (> 0) from inside for any query point p.
  const core::Vec3& outward_pseudonormal(const Hit& hit) const;

  /// Number of triangles.
  std::size_t size() const { return triangles_.size(); }

 private:
  struct Node {
    core::Vec3 lower;
    core::Vec3 upper;
    std::uint32_t first = 0;  ///< leaf: first triangle; inner node: left child (right = first + 1)
    std::uint32_t count = 0;  ///< leaf: number of triangles; 0 for an inner node
  };
  struct Triangle {
    core::Vec3 a;
    core::Vec3 b;
    core::Vec3 c;
    core::Vec3 normal;  ///< unit: the distance to the plane bounds the distance to the face
  };
  /// The plane of a triangle and the planes through its edges ab, bc, ca along its normal, as
  /// unit normals (the edge normals pointing away from the triangle) and offsets: beyond an edge
  /// plane by b > 0, a point at distance h from the triangle's plane is at least sqrt(h^2 + b^2)
  /// from the triangle (which lies in its plane behind the edge plane); behind all three, its
  /// nearest point is its projection onto the plane. One cache-line pair per triangle.
  struct Planes {
    core::Vec3 normal;
    double offset = 0.0;  ///< dot(normal, a)
    std::array<core::Vec3, 3> edge_normal;
    std::array<double, 3> edge_offset{};  ///< dot(edge_normal[i], a vertex of the edge)

    /// Signed distance of `p` from the triangle's plane, positive outside.
    double plane(const core::Vec3& p) const { return dot(p, normal) - offset; }
    /// Signed distance of `p` beyond edge plane `i`.
    double edge(std::size_t i, const core::Vec3& p) const {
      return dot(p, edge_normal[i]) - edge_offset[i];
    }
  };
  /// Face, vertex (a, b, c) and edge (ab, bc, ca) pseudonormals, in TriangleFeature order.
  using Pseudonormals = std::array<core::Vec3, 7>;

  static constexpr std::uint32_t LEAF_SIZE = 4;
  /// Candidate split planes per axis: SAH_BINS - 1.
  static constexpr int SAH_BINS = 32;
  /// Bound on the depth (and so on the traversal stack); deeper nodes become leaves.
  static constexpr int MAX_DEPTH = 60;

  /// Fills node `node` over order[begin, end) (face numbers) and, unless it is a leaf, its
  /// subtrees. The faces of each subtree depend only on the faces of its node (not on the order
  /// the standard library's algorithms leave them in), so the tree is reproducible.
  void build(std::uint32_t node, std::uint32_t begin, std::uint32_t end,
             std::vector<std::uint32_t>& order, const std::vector<Triangle>& by_face,
             const std::vector<core::Vec3>& centroids, int depth);

  /// Pruning slack: 1e-12 of the mesh's diagonal plus its largest coordinate magnitude.
  double slack_ = 0.0;
  std::vector<Node> nodes_;
  std::vector<Triangle> triangles_;           ///< in leaf order
  std::vector<Pseudonormals> pseudonormals_;  ///< in leaf order
  std::vector<Planes> planes_;                ///< in leaf order
};

}  // namespace pebblepack::geometry
