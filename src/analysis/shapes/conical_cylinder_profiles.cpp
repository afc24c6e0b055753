// The cylinder with a conical bottom in the packing-factor profiles: the axial cross-section, the
// radial shells and the region at least w from every wall in closed form; a sphere's material in
// that region by slices (16-point mapped Gauss-Legendre between the heights where the slice's
// regime changes).

#include <algorithm>
#include <array>
#include <cmath>

#include "../profile/profile_bins.h"
#include "../profile/profile_math.h"
#include "shape_profiles.h"

namespace pebblepack::analysis::profile {

VolumeBelow volume_below(const geometry::ConicalCylinder& vessel, double /*z0*/) {
  const double big_r = vessel.radius();
  const double r_o = vessel.outlet_radius();
  const double h_c = vessel.cone_height();
  const double top = vessel.total_height();
  const double widening = (big_r - r_o) / h_c;  // tan(alpha): d rho / d z along the cone
  const auto frustum = [=](double z) {  // the cone's volume below z in [0, h_c]
    const double rho = r_o + z * widening;
    return PI * z * (r_o * r_o + r_o * rho + rho * rho) / 3.0;
  };
  const double cone = frustum(h_c);
  return [=](double z) {
    const double c = std::clamp(z, 0.0, top);
    return c <= h_c ? frustum(c) : cone + PI * big_r * big_r * (c - h_c);
  };
}

Profile radial_profile_of(const geometry::ConicalCylinder& vessel, const Spheres& spheres,
                          double width, const char* who) {
  const double big_r = vessel.radius();
  const double r_o = vessel.outlet_radius();
  const double top = vessel.total_height();
  const double slope = vessel.cone_height() / (big_r - r_o);  // d z / d rho along the cone
  // Volume of the vessel within the distance x of the axis: the cylinder of radius x over the
  // whole height less the part below the cone, 2 pi slope (x^3/3 - r_o x^2/2 + r_o^3/6) beyond
  // the outlet.
  const auto within = [=](double x) {
    double v = PI * x * x * top;
    if (x > r_o) v -= 2.0 * PI * slope * (x * x * x / 3.0 - r_o * x * x / 2.0 + r_o * r_o * r_o / 6.0);
    return v;
  };
  Profile profile = make_bins("r", 0.0, big_r, width, who);
  for (std::size_t b = 0; b < profile.lower.size(); ++b) {
    profile.bin_volume[b] = within(profile.upper[b]) - within(profile.lower[b]);
  }
  // A sphere inside the vessel: its material at each distance from the axis is inside too.
  accumulate_spheres(spheres, profile, [&](std::size_t i, std::vector<double>& bins) {
    const core::Vec3& c = spheres.centres[i];
    add_shells(profile, width, std::hypot(c.x, c.y), spheres.radii[i], 0.0, 1.0, false, bins);
  });
  return profile;
}

namespace {

/// The vessel shrunk by the wall distance w: its slices z in [bottom, top] are discs about the
/// axis of radius min(side, cone_offset + widening z) (the cone's surface moved in by w along
/// its normal: (r_o - rho) cos(alpha) + z sin(alpha) >= w).
struct Inset {
  double bottom = 0.0;       ///< w: above the outlet plate
  double top = 0.0;          ///< T - w: below the lid
  double side = 0.0;         ///< R - w: inside the side wall
  double cone_offset = 0.0;  ///< r_o - w / cos(alpha)
  double widening = 0.0;     ///< tan(alpha)

  Inset(const geometry::ConicalCylinder& vessel, double w) {
    const double tan_alpha = (vessel.radius() - vessel.outlet_radius()) / vessel.cone_height();
    bottom = w;
    top = vessel.total_height() - w;
    side = vessel.radius() - w;
    widening = tan_alpha;
    cone_offset = vessel.outlet_radius() - w * std::sqrt(1.0 + tan_alpha * tan_alpha);
  }

  /// Height above which the slice radius is the side's, R - w.
  double kink() const { return (side - cone_offset) / widening; }
  /// Height below which the cone leaves no slice (its radius is <= 0).
  double tip() const { return -cone_offset / widening; }
  /// The slice radius at height z (<= 0: none).
  double radius(double z) const { return std::min(side, cone_offset + widening * z); }

  /// Volume: the cone's part, pi (c^3(z1) - c^3(z0)) / (3 tan alpha), and the cylinder's.
  double volume() const {
    if (!(side > 0.0) || !(top > bottom)) return 0.0;
    const double lo = std::max(bottom, tip());
    const double k = std::clamp(kink(), lo, top);
    double v = 0.0;
    if (k > lo) {
      const double c0 = cone_offset + widening * lo;
      const double c1 = cone_offset + widening * k;
      v += PI * (c1 * c1 * c1 - c0 * c0 * c0) / (3.0 * widening);
    }
    v += PI * side * side * (top - std::max(k, lo));
    return v;
  }
};

/// Volume of the ball of radius r (centre at height cz, distance d from the axis) inside the
/// inset vessel. Slices t = z - cz: the lens of the ball's disc (radius sqrt(r^2 - t^2)) and the
/// inset's disc; split where the inset's radius changes law (the kink, the tip) and where the
/// two circles become tangent, |rho(t) -+ d| = sqrt(r^2 - t^2), roots of a quadratic on each
/// piece where rho(t) = p + b t is linear.
double ball_in_inset(const Inset& inset, double r, double d, double cz) {
  const double t0 = std::max(-r, std::max(inset.bottom, inset.tip()) - cz);
  const double t1 = std::min(r, inset.top - cz);
  if (!(t1 > t0) || !(inset.side > 0.0)) return 0.0;
  std::array<double, 12> cuts{};
  int n = 0;
  cuts[n++] = t0;
  cuts[n++] = t1;
  const double t_kink = inset.kink() - cz;
  if (t_kink > t0 && t_kink < t1) cuts[n++] = t_kink;
  // Tangencies on the cone's piece (rho = p + b t) and the side's (rho = R - w).
  const auto tangencies = [&](double p, double b, double lo, double hi) {
    for (const double e : {p - d, p + d}) {
      // (e + b t)^2 = r^2 - t^2: (1 + b^2) t^2 + 2 b e t + e^2 - r^2 = 0.
      const double qa = 1.0 + b * b;
      const double qb = 2.0 * b * e;
      const double qc = e * e - r * r;
      const double disc = qb * qb - 4.0 * qa * qc;
      if (!(disc > 0.0)) continue;
      for (const double sign : {-1.0, 1.0}) {
        const double t = (-qb + sign * std::sqrt(disc)) / (2.0 * qa);
        if (t > lo && t < hi) cuts[n++] = t;
      }
    }
  };
  tangencies(inset.cone_offset + inset.widening * cz, inset.widening, t0, std::min(t1, t_kink));
  tangencies(inset.side, 0.0, std::max(t0, t_kink), t1);
  std::sort(cuts.begin(), cuts.begin() + n);
  return sum_of_slices(r, cuts.data(), n, [&](double t, double a) {
    return lens_area(inset.radius(cz + t), a, d);
  });
}

}  // namespace

WallDistanceModel wall_distance_model(const geometry::ConicalCylinder& vessel,
                                      const Spheres& spheres, const Profile& /*profile*/,
                                      double /*width*/) {
  WallDistanceModel model;
  model.region_volume = [&vessel](double w) { return Inset(vessel, w).volume(); };
  model.sphere_in_region = [&vessel, &spheres](std::size_t i, double w) {
    const core::Vec3& c = spheres.centres[i];
    return ball_in_inset(Inset(vessel, w), spheres.radii[i], std::hypot(c.x, c.y), c.z);
  };
  return model;
}

}  // namespace pebblepack::analysis::profile
