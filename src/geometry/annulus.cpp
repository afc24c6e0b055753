#include "pebblepack/geometry/annulus.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "walls.h"

namespace pebblepack::geometry {

Annulus::Annulus(double inner_radius, double outer_radius, double height, bool periodic_z)
    : inner_radius_(inner_radius),
      outer_radius_(outer_radius),
      height_(height),
      periodic_z_(periodic_z) {
  detail::require_positive("Annulus", "inner_radius", inner_radius);
  detail::require_positive("Annulus", "outer_radius", outer_radius);
  detail::require_positive("Annulus", "height", height);
  if (!(inner_radius < outer_radius)) {
    throw std::invalid_argument(
        fmt::format("Annulus: inner_radius must be < outer_radius (got {} and {})", inner_radius,
                    outer_radius));
  }
}

double Annulus::volume() const {
  return std::numbers::pi * (outer_radius_ - inner_radius_) * (outer_radius_ + inner_radius_) *
         height_;
}

core::Aabb Annulus::bounding_box() const {
  return {{-outer_radius_, -outer_radius_, 0.0}, {outer_radius_, outer_radius_, height_}};
}

double Annulus::inradius() const {
  const double gap = 0.5 * (outer_radius_ - inner_radius_);
  return periodic_z_ ? gap : std::min(gap, 0.5 * height_);
}

core::Vec3 Annulus::sample_interior(core::RandomEngine& engine, double clearance) const {
  detail::require_clearance("Annulus", clearance, inradius());
  // Not by rejection from the bounding box: its acceptance falls to zero as the clearance nears
  // the half gap (at clearance = inradius() the admissible points form a circle). Instead a
  // direction, uniform by rejection from the square around the unit disc (acceptance pi / 4),
  // and rho^2 uniform in [a^2, b^2], which makes the point uniform over the ring a <= rho <= b.
  // Only +, *, / and sqrt, which IEEE 754 rounds exactly, so the samples reproduce everywhere.
  const double a = inner_radius_ + clearance;
  const double b = outer_radius_ - clearance;
  double dx = 0.0;
  double dy = 0.0;
  double d2 = 0.0;
  do {
    dx = 2.0 * core::uniform01(engine) - 1.0;
    dy = 2.0 * core::uniform01(engine) - 1.0;
    d2 = dx * dx + dy * dy;
  } while (d2 > 1.0 || d2 == 0.0);
  const double rho2 = a * a + core::uniform01(engine) * std::max(0.0, b * b - a * a);
  const double scale = std::sqrt(rho2) / std::sqrt(d2);
  const double u = core::uniform01(engine);
  const double z = periodic_z_ ? u * height_ : clearance + u * (height_ - 2.0 * clearance);
  // Rounding can leave the point an ulp short of the clearance.
  return push_inside({dx * scale, dy * scale, z}, clearance);
}

double Annulus::signed_distance(const core::Vec3& point, core::Vec3* inward_normal) const {
  const double rho = detail::distance_from_axis(point.x, point.y);
  // Radial unit vector e_r; on the axis (outside the region) +x.
  const double ex = rho > 0.0 ? point.x / rho : 1.0;
  const double ey = rho > 0.0 ? point.y / rho : 0.0;
  const double inner = rho - inner_radius_;  // to the inner wall, whose inward normal is +e_r
  const double outer = outer_radius_ - rho;  // to the outer wall, whose inward normal is -e_r
  const double lower = periodic_z_ ? 0.0 : point.z;
  const double upper = periodic_z_ ? 0.0 : height_ - point.z;
  if (inner >= 0.0 && outer >= 0.0 && lower >= 0.0 && upper >= 0.0) {
    // Inside: the nearest wall; ties go to the inner wall, then the outer, the bottom, the top.
    double distance = inner;
    core::Vec3 normal{ex, ey, 0.0};
    if (outer < distance) {
      distance = outer;
      normal = {-ex, -ey, 0.0};
    }
    if (!periodic_z_) detail::nearer_end_plate(lower, upper, distance, normal);
    if (inward_normal != nullptr) *inward_normal = normal;
    return distance;
  }
  // Outside: in the point's own half-plane through the axis the annulus is the rectangle
  // [R_i, R_o] x [0, H] in (rho, z), and the nearest point of a solid of revolution lies there.
  const double radial = inner < 0.0 ? -inner : (outer < 0.0 ? outer : 0.0);  // along e_r
  const double axial = lower < 0.0 ? -lower : (upper < 0.0 ? upper : 0.0);
  return detail::outside_distance_of_revolution(radial, axial, ex, ey, inward_normal);
}

core::Vec3 Annulus::push_inside(const core::Vec3& centre, double radius) const {
  assert(radius <= inradius());
  core::Vec3 pushed = centre;
  const double rho = detail::distance_from_axis(centre.x, centre.y);
  const bool too_near_axis = rho - inner_radius_ < radius;
  if (too_near_axis || outer_radius_ - rho < radius) {
    // Onto the nearer admissible radius, R_i + radius or R_o - radius; from the axis along +x.
    const double ux = rho > 0.0 ? centre.x / rho : 1.0;
    const double uy = rho > 0.0 ? centre.y / rho : 0.0;
    const double target = too_near_axis ? inner_radius_ + radius : outer_radius_ - radius;
    detail::move_to_radius(pushed.x, pushed.y, ux, uy, target, [&](double moved) {
      if (moved - inner_radius_ < radius) return 1;
      return outer_radius_ - moved < radius ? -1 : 0;
    });
  }
  if (!periodic_z_) pushed.z = detail::clamp_into_slab(centre.z, height_, radius);
  return pushed;
}

std::unique_ptr<Container> Annulus::scaled(double factor) const {
  detail::require_positive("Annulus", "scale factor", factor);
  return std::make_unique<Annulus>(inner_radius_ * factor, outer_radius_ * factor, height_ * factor,
                                   periodic_z_);
}

std::unique_ptr<Container> Annulus::clone() const { return std::make_unique<Annulus>(*this); }

}  // namespace pebblepack::geometry
