#include "pebblepack/analysis/packing_fraction_profile.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "pebblepack/geometry/shapes.h"
#include "profile/plane_clipping.h"
#include "profile/profile_bins.h"
#include "profile/profile_math.h"
#include "shapes/shape_profiles.h"

// The packing-factor profiles: bins and accumulation in profile/, each shape's closed forms in
// shapes/, the general wall-distance path in profile/plane_clipping.cpp.

namespace pebblepack::analysis {

using namespace profile;

namespace {

/// Centre coordinate z wrapped into the period [z0, z0 + period) when periodic.
double wrapped(double z, double z0, double period) {
  double u = std::fmod(z - z0, period);
  if (u < 0.0) u += period;
  return z0 + u;
}

}  // namespace


double Profile::packing_fraction(std::size_t i) const {
  return bin_volume[i] > 0.0 ? sphere_volume[i] / bin_volume[i] : 0.0;
}

double packing_fraction(const Spheres& spheres, const geometry::Container& container) {
  double volume = 0.0;
  for (double r : spheres.radii) volume += ball_volume(r);
  return volume / container.volume();
}

bool has_radial_profile(const geometry::Container& container) {
  return geometry::visit(
      container, [](const geometry::PeriodicBox&) { return false; },
      [](const geometry::Box&) { return false; }, [](const geometry::Cylinder&) { return true; },
      [](const geometry::Annulus&) { return true; },
      [](const geometry::SphericalContainer&) { return true; },
      [](const geometry::TriangleMesh&) { return false; },
      [](const geometry::ConicalCylinder&) { return true; });
}

Profile radial_profile(const Spheres& spheres, const geometry::Container& container,
                       const ProfileParameters& parameters) {
  const char* who = "radial_profile";
  const double width = checked_bin_width(spheres, parameters, who);
  const auto no_axis = [&](const auto&) -> Profile {
    throw std::invalid_argument(
        "radial_profile: container must be a cylinder, an annulus, a sphere or a conical "
        "cylinder (got '" +
        container.shape() + "')");
  };
  return geometry::visit(
      container, [&](const geometry::PeriodicBox& box) { return no_axis(box); },
      [&](const geometry::Box& box) { return no_axis(box); },
      [&](const geometry::Cylinder& c) { return radial_profile_of(c, spheres, width, who); },
      [&](const geometry::Annulus& a) { return radial_profile_of(a, spheres, width, who); },
      [&](const geometry::SphericalContainer& s) {
        return radial_profile_of(s, spheres, width, who);
      },
      [&](const geometry::TriangleMesh& mesh) { return no_axis(mesh); },
      [&](const geometry::ConicalCylinder& v) { return radial_profile_of(v, spheres, width, who); });
}

Profile axial_profile(const Spheres& spheres, const geometry::Container& container,
                      const ProfileParameters& parameters) {
  const char* who = "axial_profile";
  const double width = checked_bin_width(spheres, parameters, who);
  const core::Aabb box = container.bounding_box();
  const double z0 = box.lower.z;
  const double z1 = box.upper.z;
  Profile profile = make_bins("z", z0, z1, width, who);
  // Container volume below height z, per shape.
  const VolumeBelow below = geometry::visit(
      container, [&](const auto& shape) { return volume_below(shape, z0); });
  for (std::size_t b = 0; b < profile.lower.size(); ++b) {
    profile.bin_volume[b] = below(profile.upper[b]) - below(profile.lower[b]);
  }
  const bool periodic = container.periodic_axes()[2];
  const double period = z1 - z0;
  accumulate_spheres(spheres, profile, [&](std::size_t i, std::vector<double>& bins) {
    const double r = spheres.radii[i];
    const double c = periodic ? wrapped(spheres.centres[i].z, z0, period) : spheres.centres[i].z;
    const auto add_image = [&](double cz) {
      add_increasing(profile, width, cz - r, cz + r, 0.0, ball_volume(r),
                     [&](double z) { return ball_below(z, cz, r); }, bins);
    };
    add_image(c);
    if (periodic) {
      // Images reaching into the period from below and above (several when r > period).
      for (double shift = period; c - shift + r > z0; shift += period) add_image(c - shift);
      for (double shift = period; c + shift - r < z1; shift += period) add_image(c + shift);
    }
  });
  return profile;
}

Profile wall_distance_profile(const Spheres& spheres, const geometry::Container& container,
                              const ProfileParameters& parameters) {
  const char* who = "wall_distance_profile";
  const double width = checked_bin_width(spheres, parameters, who);
  const std::array<bool, 3> periodic = container.periodic_axes();
  if (periodic[0] && periodic[1] && periodic[2]) {
    throw std::invalid_argument("wall_distance_profile: container has no walls (got '" +
                                container.shape() + "', periodic along x, y and z)");
  }
  const double depth = container.inradius();
  Profile profile = make_bins("wall_distance", 0.0, depth, width, who);
  const std::size_t n_bins = profile.lower.size();

  // Shapes with a closed form (shapes/): the region at least w from the walls and its
  // intersection with a sphere; the others (meshes) take the general path below.
  const WallDistanceModel model = geometry::visit(
      container, [](const geometry::PeriodicBox&) { return WallDistanceModel{}; },
      [](const geometry::TriangleMesh&) { return WallDistanceModel{}; },
      [&](const auto& shape) { return wall_distance_model(shape, spheres, profile, width); });
  const auto& region_volume = model.region_volume;
  const auto& sphere_in_region = model.sphere_in_region;
  const auto& one_wall = model.one_wall;
  if (region_volume) {
    for (std::size_t b = 0; b < n_bins; ++b) {
      profile.bin_volume[b] = region_volume(profile.lower[b]) - region_volume(profile.upper[b]);
    }
    accumulate_spheres(spheres, profile, [&](std::size_t i, std::vector<double>& bins) {
      const double r = spheres.radii[i];
      const double wc = container.signed_distance(spheres.centres[i], nullptr);
      const double full = ball_volume(r);
      // G(w) = volume of the sphere at least w from every wall, decreasing; w in [wc - r, wc + r]
      // by the 1-Lipschitz wall distance. A sphere inside the container has G(0) = full exactly.
      const double w_min = std::max(0.0, wc - r);
      const double w_max = wc + r;
      if (w_max <= 0.0) return;
      if (wc >= r && bin_of(profile, width, w_min) == bin_of(profile, width, w_max)) {
        bins[bin_of(profile, width, w_min)] += full;  // the whole sphere within one bin
        return;
      }
      if (one_wall && one_wall(i, bins)) return;
      const std::size_t first = bin_of(profile, width, w_min);
      const std::size_t last = bin_of(profile, width, w_max);
      const auto g = [&](double w) {
        if (w <= wc - r) return full;
        if (w >= w_max) return 0.0;
        return sphere_in_region(i, w);
      };
      double previous = g(profile.lower[first]);
      for (std::size_t b = first; b <= last; ++b) {
        const double value = b + 1 == n_bins ? 0.0 : g(profile.upper[b]);
        bins[b] += previous - value;
        previous = value;
      }
    });
    return profile;
  }

  general_bin_volumes(container, width, profile);
  accumulate_spheres(spheres, profile, [&](std::size_t i, std::vector<double>& bins) {
    general_sphere_cells(container, profile, width, spheres.centres[i], spheres.radii[i], bins);
  });
  return profile;
}

}  // namespace pebblepack::analysis
