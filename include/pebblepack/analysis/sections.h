#pragma once

#include <cstdint>
#include <vector>

#include "pebblepack/analysis/spheres.h"

namespace pebblepack::analysis {

/// One circle of a cross-section: where a sphere cuts the plane z = height (paper Fig. 6).
struct SectionCircle {
  std::uint32_t sphere = 0;  ///< index of the sphere
  double x = 0.0;            ///< centre of the circle in the plane
  double y = 0.0;
  double radius = 0.0;       ///< sqrt(r^2 - (z - height)^2)
};

/// The circles in which the spheres cut the plane z = height, in sphere order (spheres that only
/// touch the plane are left out). Along a periodic z axis every image is taken.
std::vector<SectionCircle> cross_section(const Spheres& spheres,
                                         const geometry::Container& container, double height);

}  // namespace pebblepack::analysis
