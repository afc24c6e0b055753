#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "pebblepack/geometry/container.h"

namespace pebblepack::geometry {

class TriangleBvh;

/// The region enclosed by a closed, consistently oriented triangle mesh (for instance read from
/// STL), in the coordinates of its vertices. Distance queries go through a bounding-volume
/// hierarchy over the faces; points provably far from the surface are answered without one.
class TriangleMesh final : public Container {
 public:
  /// Vertex indices of one triangle, counter-clockwise seen from outside.
  using Face = std::array<std::uint32_t, 3>;

  /// Validates and builds the mesh: indices in range, no degenerate face, closed (every edge
  /// shared by exactly two faces), consistently oriented (each edge traversed once in each
  /// direction). A mesh whose faces all point inwards is turned outwards. Throws
  /// std::invalid_argument naming the defect, e.g. "TriangleMesh: not closed (edge 17-42 has 1
  /// adjacent face)".
  TriangleMesh(std::vector<core::Vec3> vertices, std::vector<Face> faces);
  ~TriangleMesh() override;
  TriangleMesh(const TriangleMesh& other);
  TriangleMesh& operator=(const TriangleMesh& other);
  TriangleMesh(TriangleMesh&&) noexcept;
  TriangleMesh& operator=(TriangleMesh&&) noexcept;

  /// The vertices (shared between faces).
  const std::vector<core::Vec3>& vertices() const { return vertices_; }
  /// The faces, oriented with outward normals.
  const std::vector<Face>& faces() const { return faces_; }

  std::string shape() const override { return "mesh"; }
  double volume() const override;
  core::Aabb bounding_box() const override;
  std::array<bool, 3> periodic_axes() const override { return {false, false, false}; }
  double inradius() const override;
  core::Vec3 sample_interior(core::RandomEngine& engine, double clearance) const override;
  double signed_distance(const core::Vec3& point, core::Vec3* inward_normal) const override;
  core::Vec3 push_inside(const core::Vec3& centre, double radius) const override;
  std::unique_ptr<Container> scaled(double factor) const override;
  std::unique_ptr<Container> clone() const override;

 private:
  std::vector<core::Vec3> vertices_;
  std::vector<Face> faces_;
  std::unique_ptr<TriangleBvh> bvh_;
};

}  // namespace pebblepack::geometry
