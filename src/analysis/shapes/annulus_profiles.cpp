// The annulus in the packing-factor profiles.

#include <algorithm>
#include <cmath>

#include "../profile/profile_bins.h"
#include "../profile/profile_math.h"
#include "shape_profiles.h"

namespace pebblepack::analysis::profile {

VolumeBelow volume_below(const geometry::Annulus& annulus, double z0) {
  const double ri = annulus.inner_radius();
  const double ro = annulus.outer_radius();
  const double area = PI * (ro - ri) * (ro + ri);
  return [area, z0](double z) { return area * (z - z0); };
}

Profile radial_profile_of(const geometry::Annulus& annulus, const Spheres& spheres, double width,
                          const char* who) {
  return shell_radial_profile(annulus.inner_radius(), annulus.outer_radius(), annulus.height(),
                              spheres, width, who);
}

WallDistanceModel wall_distance_model(const geometry::Annulus& annulus, const Spheres& spheres,
                                      const Profile& profile, double width) {
  const double ri = annulus.inner_radius();
  const double ro = annulus.outer_radius();
  const double height = annulus.height();
  const bool ends = !annulus.periodic_axes()[2];
  WallDistanceModel model;
  model.region_volume = [=](double w) {
    const double a = ri + w;
    const double b = ro - w;
    if (b <= a) return 0.0;
    return PI * (b - a) * (b + a) * (ends ? std::max(0.0, height - 2.0 * w) : height);
  };
  model.sphere_in_region = [&spheres, ri, ro, height, ends](std::size_t i, double w) {
    const core::Vec3& c = spheres.centres[i];
    const double r = spheres.radii[i];
    const double d = std::hypot(c.x, c.y);
    const double t0 = ends ? w - c.z : -INF;
    const double t1 = ends ? height - w - c.z : INF;
    return ball_in_cylinder(ro - w, r, d, t0, t1) - ball_in_cylinder(ri + w, r, d, t0, t1);
  };
  model.one_wall = [&spheres, &profile, width, ri, ro, height, ends](std::size_t i,
                                                                      std::vector<double>& bins) {
    const core::Vec3& c = spheres.centres[i];
    const double r = spheres.radii[i];
    const double s = std::hypot(c.x, c.y);
    const double rho_lo = std::max(0.0, s - r);
    const double rho_hi = s + r;
    const double outer_lo = ro - rho_hi;
    const double outer_hi = ro - rho_lo;
    const double inner_lo = rho_lo - ri;
    const double inner_hi = rho_hi - ri;
    const double end = std::min(c.z, height - c.z);
    const double other_end = std::max(c.z, height - c.z);
    const double end_lo = ends ? end - r : INF;
    if (outer_hi <= std::min(inner_lo, end_lo)) {
      add_shells(profile, width, s, r, ro, -1.0, true, bins);
      return true;
    }
    if (inner_hi <= std::min(outer_lo, end_lo)) {
      add_shells(profile, width, s, r, ri, 1.0, true, bins);
      return true;
    }
    if (ends && end + r <= std::min(outer_lo, inner_lo) && end + r <= other_end - r) {
      add_caps(profile, width, end, r, bins);
      return true;
    }
    return false;
  };
  return model;
}

}  // namespace pebblepack::analysis::profile
