// The box and the periodic box in the packing-factor profiles.

#include <algorithm>
#include <array>
#include <cmath>

#include "../profile/profile_bins.h"
#include "../profile/profile_math.h"
#include "shape_profiles.h"

namespace pebblepack::analysis::profile {

VolumeBelow volume_below(const geometry::PeriodicBox& box, double z0) {
  const double area = box.edges().x * box.edges().y;
  return [area, z0](double z) { return area * (z - z0); };
}

VolumeBelow volume_below(const geometry::Box& box, double z0) {
  const double area = box.edges().x * box.edges().y;
  return [area, z0](double z) { return area * (z - z0); };
}

WallDistanceModel wall_distance_model(const geometry::Box& box, const Spheres& spheres,
                                      const Profile& profile, double width) {
  const core::Vec3 l = box.edges();
  const std::array<bool, 3> periodic = box.periodic_axes();
  WallDistanceModel model;
  model.region_volume = [l, periodic](double w) {
    double v = 1.0;
    for (int axis = 0; axis < 3; ++axis) v *= periodic[axis] ? l[axis] : std::max(0.0, l[axis] - 2.0 * w);
    return v;
  };
  model.sphere_in_region = [&spheres, l, periodic](std::size_t i, double w) {
    const core::Vec3& c = spheres.centres[i];
    const double r = spheres.radii[i];
    const double x0 = periodic[0] ? -INF : w;
    const double x1 = periodic[0] ? INF : l.x - w;
    const double y0 = periodic[1] ? -INF : w;
    const double y1 = periodic[1] ? INF : l.y - w;
    const double t0 = periodic[2] ? -INF : w - c.z;
    const double t1 = periodic[2] ? INF : l.z - w - c.z;
    if (x1 <= x0 || y1 <= y0 || t1 <= t0) return 0.0;
    const double cx = periodic[0] ? 0.0 : c.x;
    const double cy = periodic[1] ? 0.0 : c.y;
    // Tangencies: the slice disc touching a side line or reaching a corner of the rectangle.
    std::array<double, 8> critical{};
    int n = 0;
    const std::array<double, 2> xs = {x0, x1};
    const std::array<double, 2> ys = {y0, y1};
    for (double x : xs) {
      if (std::isfinite(x)) critical[n++] = std::abs(x - cx);
    }
    for (double y : ys) {
      if (std::isfinite(y)) critical[n++] = std::abs(y - cy);
    }
    for (double x : xs) {
      for (double y : ys) {
        if (std::isfinite(x) && std::isfinite(y)) critical[n++] = std::hypot(x - cx, y - cy);
      }
    }
    return slice_integral(r, t0, t1, critical.data(), n, [&](double a) {
      return disc_in_rectangle(a, cx, cy, x0, x1, y0, y1);
    });
  };
  model.one_wall = [&spheres, &profile, width, l, periodic](std::size_t i,
                                                             std::vector<double>& bins) {
    const core::Vec3& c = spheres.centres[i];
    const double r = spheres.radii[i];
    // Heights above the six faces (periodic axes have none); the nearest face is the only
    // one seen when the sphere's highest point above it is below its lowest above any other.
    std::array<double, 6> height{};
    int n = 0;
    int nearest = -1;
    for (int axis = 0; axis < 3; ++axis) {
      if (periodic[axis]) continue;
      for (double h : {c[axis], l[axis] - c[axis]}) {
        if (nearest < 0 || h < height[nearest]) nearest = n;
        height[n++] = h;
      }
    }
    for (int f = 0; f < n; ++f) {
      if (f != nearest && height[f] - r < height[nearest] + r) return false;
    }
    add_caps(profile, width, height[nearest], r, bins);
    return true;
  };
  return model;
}

}  // namespace pebblepack::analysis::profile
