#include "pebblepack/analysis/sections.h"

#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace pebblepack::analysis {
namespace {

std::string to_text(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

double wrap(double value, double lower, double period) {
  double t = value - lower;
  t -= period * std::floor(t / period);
  if (!(t < period)) t = 0.0;
  return lower + t;
}

}  // namespace

std::vector<SectionCircle> cross_section(const Spheres& spheres,
                                         const geometry::Container& container, double height) {
  const std::size_t count = spheres.centres.size();
  if (spheres.radii.size() != count) {
    throw std::invalid_argument("cross_section: spheres need one radius per centre (got " +
                                std::to_string(spheres.radii.size()) + " radii for " +
                                std::to_string(count) + " centres)");
  }
  if (count > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("cross_section: at most 2^32 - 1 spheres (got " +
                                std::to_string(count) + ")");
  }
  if (!std::isfinite(height)) {
    throw std::invalid_argument("cross_section: height must be finite (got " + to_text(height) +
                                ")");
  }
  const core::Aabb bounds = container.bounding_box();
  const core::Vec3 extent = bounds.extent();
  const std::array<bool, 3> periodic = container.periodic_axes();

  std::vector<SectionCircle> circles;
  auto add = [&](std::size_t i, double x, double y, double dz, double r) {
    // Strictly inside the slab |dz| < r: a sphere that only touches the plane gives no circle.
    const double h2 = r * r - dz * dz;
    if (!(h2 > 0.0)) return;
    circles.push_back(SectionCircle{static_cast<std::uint32_t>(i), x, y, std::sqrt(h2)});
  };
  for (std::size_t i = 0; i < count; ++i) {
    const double r = spheres.radii[i];
    if (!std::isfinite(r) || r < 0.0) {
      throw std::invalid_argument("cross_section: radius " + std::to_string(i) +
                                  " must be finite and >= 0 (got " + to_text(r) + ")");
    }
    core::Vec3 c = spheres.centres[i];
    // Circle centres along periodic x, y in one period (a circle across a periodic edge is
    // reported once; its images are the reader's to draw).
    for (int axis = 0; axis < 2; ++axis) {
      if (periodic[axis]) c[axis] = wrap(c[axis], bounds.lower[axis], extent[axis]);
    }
    if (!periodic[2]) {
      add(i, c.x, c.y, c.z - height, r);
      continue;
    }
    // Periodic z: every image z + k H of the centre that cuts the plane, in increasing k.
    const double period = extent[2];
    const double z = wrap(c.z, bounds.lower[2], period);
    const double first = std::ceil((height - r - z) / period);
    const double last = std::floor((height + r - z) / period);
    for (double k = first; k <= last; k += 1.0) add(i, c.x, c.y, z + k * period - height, r);
  }
  return circles;
}

}  // namespace pebblepack::analysis
