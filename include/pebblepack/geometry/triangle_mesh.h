#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "pebblepack/geometry/container.h"

namespace pebblepack::geometry {

class TriangleBvh;
struct TriangleHit;

/// The region enclosed by a closed, consistently oriented triangle mesh (for instance read from
/// STL), in the coordinates of its vertices. Distance queries near the surface scan a short
/// list of candidate faces kept per grid cell, elsewhere they go through a bounding-volume
/// hierarchy over the faces; the side of the surface comes from angle-weighted pseudonormals,
/// and points provably far from the surface are answered without any face. Self-intersecting surfaces are not
/// detected (their inside is not well defined).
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
  ShapeRef shape_ref() const override { return this; }
  double volume() const override;
  core::Aabb bounding_box() const override;
  std::array<bool, 3> periodic_axes() const override { return {false, false, false}; }
  /// A lower bound of the radius of the largest inscribed sphere, found by searching from the
  /// deepest cells of the clearance grid: the clearance of an actual point, short of the true
  /// inradius by a small margin (about 1e-8 of the diagonal for polyhedra where the search
  /// converges, more where it stalls on a ridge).
  double inradius() const override;
  /// Rejection sampling from the grid cells that can hold points this far inside (uniform).
  /// Within a hair of the inradius, where the accepted region has (nearly) no volume, the deepest
  /// point found is returned after 65536 draws.
  core::Vec3 sample_interior(core::RandomEngine& engine, double clearance) const override;
  double signed_distance(const core::Vec3& point, core::Vec3* inward_normal) const override;
  /// Pushes along the nearest wall's inward normal, then onto the walls met so far together (a
  /// corner), until clear; where that fails (64 pushes), bisects towards the deepest point.
  core::Vec3 push_inside(const core::Vec3& centre, double radius) const override;
  /// The mesh with every vertex multiplied by `factor` (finite, > 0), rebuilt.
  std::unique_ptr<Container> scaled(double factor) const override;
  std::unique_ptr<Container> clone() const override;

 private:
  /// Coarse uniform grid of cubic cells over the bounding box holding the signed distance at each
  /// cell centre: a point within a cell is at least that minus half the cell diagonal from the
  /// surface (the distance is 1-Lipschitz), which lets far spheres skip the BVH.
  struct ClearanceGrid {
    core::Vec3 origin;                     ///< lower corner of cell (0, 0, 0)
    double cell_size = 0.0;                ///< edge of a cubic cell
    double inverse_cell_size = 0.0;        ///< 1 / cell_size
    double half_diagonal = 0.0;            ///< half the diagonal of a cell
    std::array<std::uint32_t, 3> cells{};  ///< cells along x, y, z
    std::vector<double> centre_distance;   ///< signed distance at each centre, x fastest
    /// Cells by decreasing upper bound of their largest signed distance (centre_distance plus
    /// half_diagonal), and those bounds: the candidates sample_interior draws from.
    std::vector<std::uint32_t> cells_by_upper_bound;
    std::vector<double> upper_bounds;
  };

  /// Finer uniform grid over the surface band (the clearance grid's cells, and one more layer of
  /// them outside, each split into SUBDIVISION^3 cells), holding for each cell near the surface
  /// the faces that can be nearest to some point of it: a query there scans that short list
  /// instead of walking the BVH. A face is listed when a lower bound of its distance to the cell
  /// is at most the smallest upper bound over all faces (distance-field candidate culling).
  struct CandidateGrid {
    core::Vec3 origin;                     ///< lower corner of cell (0, 0, 0)
    double cell_size = 0.0;                ///< edge of a cubic cell
    double inverse_cell_size = 0.0;        ///< 1 / cell_size
    std::array<std::uint32_t, 3> cells{};  ///< cells along x, y, z
    /// Per cell, x fastest: its faces are triangles[first[c], first[c] + count[c]), BVH order,
    /// by increasing lower bound; count 0 for a cell without a list (the BVH answers there).
    std::vector<std::uint32_t> first;
    std::vector<std::uint8_t> count;
    std::vector<std::uint32_t> triangles;
  };

  void validate_and_orient();
  void build_clearance_grid();
  void build_candidate_grid();
  void find_inradius();
  /// Index of the grid cell holding `point`, or false when it lies outside the grid.
  bool locate_cell(const core::Vec3& point, std::uint32_t& cell) const;
  core::Vec3 cell_centre(std::uint32_t cell) const;
  /// The nearest triangle to `point` (false only for a NaN point): from the candidate list of its
  /// cell where it has one, else through the BVH, searching first within sqrt(bound2).
  bool nearest_hit(const core::Vec3& point, double bound2, TriangleHit& hit) const;
  /// The candidate list of the cell holding `point`, or false when there is none.
  bool candidates_of(const core::Vec3& point, const std::uint32_t*& list,
                     std::size_t& length) const;
  core::Vec3 fall_back_towards_deepest_point(core::Vec3 point, double radius) const;

  std::vector<core::Vec3> vertices_;
  std::vector<Face> faces_;
  std::unique_ptr<TriangleBvh> bvh_;
  core::Aabb bounding_box_;
  double volume_ = 0.0;
  /// Absolute length below which differences are floating-point noise (1e-12 of the mesh's
  /// diagonal plus its largest coordinate magnitude).
  double tolerance_ = 0.0;
  double inradius_ = 0.0;
  core::Vec3 deepest_point_;  ///< a point whose signed distance is >= inradius_
  ClearanceGrid grid_;
  CandidateGrid candidates_;
};

}  // namespace pebblepack::geometry
