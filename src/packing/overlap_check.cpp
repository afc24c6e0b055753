#include "pebblepack/packing/overlap_check.h"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "pebblepack/grid/close_pairs.h"

namespace pebblepack::packing {

namespace {
/// Throws std::invalid_argument unless there is one radius per centre.
void require_one_radius_per_centre(const std::vector<core::Vec3>& centres,
                                   const std::vector<double>& radii, const char* function) {
  if (centres.size() != radii.size()) {
    throw std::invalid_argument(
        fmt::format("{}: {} centres but {} radii", function, centres.size(), radii.size()));
  }
}
}  // namespace

double max_relative_overlap(const std::vector<core::Vec3>& centres,
                            const std::vector<double>& radii,
                            const geometry::Container& container) {
  require_one_radius_per_centre(centres, radii, "max_relative_overlap");
  if (centres.size() < 2) return 0.0;
  double worst = 0.0;
  grid::for_each_contact_pair(centres, radii, container.bounding_box(),
                              container.periodic_axes(),
                              [&](std::uint32_t i, std::uint32_t j, double d) {
                                const double contact = radii[i] + radii[j];
                                worst = std::max(worst, (contact - d) / contact);
                              });
  return worst;
}

double verify_no_overlap(const std::vector<core::Vec3>& centres, const std::vector<double>& radii,
                         const geometry::Container& container, double relative_tolerance) {
  const double worst = max_relative_overlap(centres, radii, container);
  if (worst > relative_tolerance) {
    throw std::runtime_error(fmt::format(
        "packing verification failed: two spheres overlap by {:.3e} of their contact distance "
        "(tolerance {:.1e})",
        worst, relative_tolerance));
  }
  return worst;
}

double max_relative_wall_overlap(const std::vector<core::Vec3>& centres,
                                 const std::vector<double>& radii,
                                 const geometry::Container& container) {
  require_one_radius_per_centre(centres, radii, "max_relative_wall_overlap");
  double worst = 0.0;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const double d = container.signed_distance(centres[i], nullptr);
    worst = std::max(worst, (radii[i] - d) / radii[i]);
  }
  return worst;
}

double verify_inside(const std::vector<core::Vec3>& centres, const std::vector<double>& radii,
                     const geometry::Container& container, double relative_tolerance) {
  const double worst = max_relative_wall_overlap(centres, radii, container);
  if (worst > relative_tolerance) {
    throw std::runtime_error(fmt::format(
        "packing verification failed: a sphere crosses the wall of the {} by {:.3e} of its "
        "radius (tolerance {:.1e})",
        container.shape(), worst, relative_tolerance));
  }
  return worst;
}

}  // namespace pebblepack::packing
