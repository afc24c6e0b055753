// The cylinder in the packing-factor profiles.

#include <algorithm>
#include <cmath>

#include "../profile/profile_bins.h"
#include "../profile/profile_math.h"
#include "shape_profiles.h"

namespace pebblepack::analysis::profile {

VolumeBelow volume_below(const geometry::Cylinder& cylinder, double z0) {
  const double area = PI * cylinder.radius() * cylinder.radius();
  return [area, z0](double z) { return area * (z - z0); };
}

Profile shell_radial_profile(double inner, double outer, double height, const Spheres& spheres,
                             double width, const char* who) {
  Profile profile = make_bins("r", inner, outer, width, who);
  for (std::size_t b = 0; b < profile.lower.size(); ++b) {
    const double lo = profile.lower[b];
    const double hi = profile.upper[b];
    profile.bin_volume[b] = PI * (hi - lo) * (hi + lo) * height;
  }
  accumulate_spheres(spheres, profile, [&](std::size_t i, std::vector<double>& bins) {
    const double r = spheres.radii[i];
    const core::Vec3& c = spheres.centres[i];
    add_shells(profile, width, std::hypot(c.x, c.y), r, 0.0, 1.0, false, bins);
  });
  return profile;
}

Profile radial_profile_of(const geometry::Cylinder& cylinder, const Spheres& spheres,
                          double width, const char* who) {
  return shell_radial_profile(0.0, cylinder.radius(), cylinder.height(), spheres, width, who);
}

WallDistanceModel wall_distance_model(const geometry::Cylinder& cylinder, const Spheres& spheres,
                                      const Profile& profile, double width) {
  const double big_r = cylinder.radius();
  const double height = cylinder.height();
  const bool ends = !cylinder.periodic_axes()[2];
  WallDistanceModel model;
  model.region_volume = [=](double w) {
    const double rho = std::max(0.0, big_r - w);
    return PI * rho * rho * (ends ? std::max(0.0, height - 2.0 * w) : height);
  };
  model.sphere_in_region = [&spheres, big_r, height, ends](std::size_t i, double w) {
    const core::Vec3& c = spheres.centres[i];
    const double r = spheres.radii[i];
    const double d = std::hypot(c.x, c.y);
    return ball_in_cylinder(big_r - w, r, d, ends ? w - c.z : -INF,
                            ends ? height - w - c.z : INF);
  };
  model.one_wall = [&spheres, &profile, width, big_r, height, ends](std::size_t i,
                                                                     std::vector<double>& bins) {
    const core::Vec3& c = spheres.centres[i];
    const double r = spheres.radii[i];
    const double s = std::hypot(c.x, c.y);
    const double side_lo = big_r - (s + r);  // side distance over the sphere: [lo, hi]
    const double side_hi = big_r - std::max(0.0, s - r);
    const double bottom = c.z;
    const double top = height - c.z;
    const double end_lo = ends ? std::min(bottom, top) - r : INF;
    if (side_hi <= end_lo) {
      add_shells(profile, width, s, r, big_r, -1.0, true, bins);
      return true;
    }
    if (!ends) return false;
    const double end = std::min(bottom, top);
    const double other_end = std::max(bottom, top);
    if (end + r <= side_lo && end + r <= other_end - r) {
      add_caps(profile, width, end, r, bins);
      return true;
    }
    return false;
  };
  return model;
}

}  // namespace pebblepack::analysis::profile
