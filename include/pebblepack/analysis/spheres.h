#pragma once

#include <cstdint>
#include <vector>

#include "pebblepack/core/vec3.h"
#include "pebblepack/geometry/container.h"

namespace pebblepack::analysis {

/// The spheres of a packing (ours or one read from elsewhere) and the container holding them:
/// what every analysis takes. Physical units; along periodic axes centres may lie anywhere (they
/// are taken modulo the period of the container's bounding box).
struct Spheres {
  std::vector<core::Vec3> centres;  ///< sphere centres
  std::vector<double> radii;        ///< sphere radii, index-aligned with `centres`
};

/// Number-weighted mean diameter of `spheres` (0 when there are none): the length unit of the
/// analyses' defaults (bin widths, neighbour cutoffs, the interior criterion).
double mean_diameter(const Spheres& spheres);

/// b - a, taken as the minimum image along the periodic axes of `container` (whose bounding box
/// gives the periods).
core::Vec3 separation(const geometry::Container& container, const core::Vec3& a,
                      const core::Vec3& b);

/// Which spheres are interior: those whose centre lies at least `min_wall_distance` from every
/// wall of `container` (all of them in a periodic box). The interior criterion of the
/// coordination, g(r) and bond-order analyses.
std::vector<std::uint8_t> interior_spheres(const Spheres& spheres,
                                           const geometry::Container& container,
                                           double min_wall_distance);

}  // namespace pebblepack::analysis
