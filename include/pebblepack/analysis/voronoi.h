#pragma once

#include <vector>

#include "pebblepack/analysis/spheres.h"

namespace pebblepack::analysis {

/// Radical (Laguerre) Voronoi tessellation of the packing through voro++: each sphere's cell,
/// bounded by the container's walls (docs/analysis.md says exactly how each shape is handled).
struct Voronoi {
  std::vector<double> cell_volume;  ///< volume of every sphere's cell
  /// sphere volume / cell volume of every sphere
  std::vector<double> local_packing_fraction;
  double total_volume = 0.0;  ///< sum of the cell volumes
  /// False where the cells approximate the walls (curved walls cut by planes, meshes); then
  /// total_volume differs from the container volume.
  bool exact_walls = true;
};

/// Curved walls (cylinder, annulus outer wall, sphere) and mesh walls: each cell is cut by
/// tangent planes of the wall until none of its vertices lies more than this many mean sphere
/// diameters (the mean spacing where all radii are zero) outside it.
inline constexpr double VORONOI_WALL_TOLERANCE = 1e-3;

/// The tessellation; throws std::invalid_argument if a centre lies outside the container.
Voronoi voronoi(const Spheres& spheres, const geometry::Container& container);

}  // namespace pebblepack::analysis
