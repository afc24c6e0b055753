// The spherical container in the packing-factor profiles.

#include <algorithm>
#include <cmath>

#include "../profile/profile_bins.h"
#include "../profile/profile_math.h"
#include "shape_profiles.h"

namespace pebblepack::analysis::profile {

VolumeBelow volume_below(const geometry::SphericalContainer& sphere, double /*z0*/) {
  const double big_r = sphere.radius();
  return [big_r](double z) { return ball_below(z, 0.0, big_r); };
}

Profile radial_profile_of(const geometry::SphericalContainer& sphere, const Spheres& spheres,
                          double width, const char* who) {
  const double big_r = sphere.radius();
  Profile profile = make_bins("r", 0.0, big_r, width, who);
  for (std::size_t b = 0; b < profile.lower.size(); ++b) {
    profile.bin_volume[b] = ball_volume(profile.upper[b]) - ball_volume(profile.lower[b]);
  }
  accumulate_spheres(spheres, profile, [&](std::size_t i, std::vector<double>& bins) {
    const double r = spheres.radii[i];
    const double d = norm(spheres.centres[i]);
    add_increasing(profile, width, std::max(0.0, d - r), d + r, 0.0, ball_volume(r),
                   [&](double rho) { return ball_in_ball(rho, r, d); }, bins);
  });
  return profile;
}

WallDistanceModel wall_distance_model(const geometry::SphericalContainer& sphere,
                                      const Spheres& spheres, const Profile& /*profile*/,
                                      double /*width*/) {
  const double big_r = sphere.radius();
  WallDistanceModel model;
  model.region_volume = [big_r](double w) { return ball_volume(std::max(0.0, big_r - w)); };
  model.sphere_in_region = [&spheres, big_r](std::size_t i, double w) {
    return ball_in_ball(big_r - w, spheres.radii[i], norm(spheres.centres[i]));
  };
  return model;
}

}  // namespace pebblepack::analysis::profile
