#include "pebblepack/analysis/spheres.h"

#include <cmath>

#include "pebblepack/core/minimum_image.h"

namespace pebblepack::analysis {

double mean_diameter(const Spheres& spheres) {
  if (spheres.radii.empty()) return 0.0;
  double sum = 0.0;
  for (double r : spheres.radii) sum += 2.0 * r;
  return sum / static_cast<double>(spheres.radii.size());
}

core::Vec3 separation(const geometry::Container& container, const core::Vec3& a,
                      const core::Vec3& b) {
  const std::array<bool, 3> periodic = container.periodic_axes();
  const core::Vec3 edges = container.bounding_box().extent();
  return core::minimum_image(b - a, edges, periodic);
}

std::vector<std::uint8_t> interior_spheres(const Spheres& spheres,
                                           const geometry::Container& container,
                                           double min_wall_distance) {
  std::vector<std::uint8_t> interior(spheres.centres.size(), 1);
  const std::array<bool, 3> periodic = container.periodic_axes();
  if (periodic[0] && periodic[1] && periodic[2]) return interior;
  for (std::size_t i = 0; i < spheres.centres.size(); ++i) {
    interior[i] = container.signed_distance(spheres.centres[i], nullptr) >= min_wall_distance;
  }
  return interior;
}

}  // namespace pebblepack::analysis
