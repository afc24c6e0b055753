#include "pebblepack/geometry/cylinder.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "walls.h"

namespace pebblepack::geometry {

Cylinder::Cylinder(double radius, double height, bool periodic_z)
    : radius_(radius), height_(height), periodic_z_(periodic_z) {
  detail::require_positive("Cylinder", "radius", radius);
  detail::require_positive("Cylinder", "height", height);
}

double Cylinder::volume() const { return std::numbers::pi * radius_ * radius_ * height_; }

core::Aabb Cylinder::bounding_box() const {
  return {{-radius_, -radius_, 0.0}, {radius_, radius_, height_}};
}

double Cylinder::inradius() const {
  return periodic_z_ ? radius_ : std::min(radius_, 0.5 * height_);
}

core::Vec3 Cylinder::sample_interior(core::RandomEngine& engine, double clearance) const {
  detail::require_clearance("Cylinder", clearance, inradius());
  // Rejection from the square around the disc of radius R - clearance (acceptance pi / 4); at
  // clearance = R the square is the point (0, 0), which is accepted at once.
  const double reach = radius_ - clearance;
  double x = 0.0;
  double y = 0.0;
  do {
    x = (2.0 * core::uniform01(engine) - 1.0) * reach;
    y = (2.0 * core::uniform01(engine) - 1.0) * reach;
  } while (x * x + y * y > reach * reach);
  const double u = core::uniform01(engine);
  const double z = periodic_z_ ? u * height_ : clearance + u * (height_ - 2.0 * clearance);
  // Rounding can leave the point an ulp short of the clearance.
  return push_inside({x, y, z}, clearance);
}

double Cylinder::signed_distance(const core::Vec3& point, core::Vec3* inward_normal) const {
  const double rho = detail::distance_from_axis(point.x, point.y);
  // Radial unit vector e_r. On the axis every point of the curved wall is nearest; the one at
  // (-R, 0) is taken, so that the normal there is +x.
  const double ex = rho > 0.0 ? point.x / rho : -1.0;
  const double ey = rho > 0.0 ? point.y / rho : 0.0;
  const double side = radius_ - rho;  // to the curved wall, whose inward normal is -e_r
  if (periodic_z_) {
    if (inward_normal != nullptr) *inward_normal = {-ex, -ey, 0.0};
    return side;
  }
  const double lower = point.z;
  const double upper = height_ - point.z;
  if (side >= 0.0 && lower >= 0.0 && upper >= 0.0) {
    // Inside: the nearest of the three walls; ties go to the curved wall, then the bottom.
    double distance = side;
    core::Vec3 normal{-ex, -ey, 0.0};
    detail::nearer_end_plate(lower, upper, distance, normal);
    if (inward_normal != nullptr) *inward_normal = normal;
    return distance;
  }
  // Outside: the cylinder is a solid of revolution, so its nearest point lies in the point's own
  // half-plane through the axis, where the cylinder is the rectangle [0, R] x [0, H] in (rho, z).
  const double radial = side < 0.0 ? side : 0.0;  // displacement along e_r
  const double axial = lower < 0.0 ? -lower : (upper < 0.0 ? upper : 0.0);
  return detail::outside_distance_of_revolution(radial, axial, ex, ey, inward_normal);
}

core::Vec3 Cylinder::push_inside(const core::Vec3& centre, double radius) const {
  assert(radius <= inradius());
  core::Vec3 pushed = centre;
  const double rho = detail::distance_from_axis(centre.x, centre.y);
  if (radius_ - rho < radius) {
    // Here rho > R - radius >= 0: the radial direction is defined. Onto the radius R - radius.
    detail::move_to_radius(pushed.x, pushed.y, centre.x / rho, centre.y / rho, radius_ - radius,
                           [&](double moved) { return radius_ - moved >= radius ? 0 : -1; });
  }
  if (!periodic_z_) pushed.z = detail::clamp_into_slab(centre.z, height_, radius);
  return pushed;
}

std::unique_ptr<Container> Cylinder::scaled(double factor) const {
  detail::require_positive("Cylinder", "scale factor", factor);
  return std::make_unique<Cylinder>(radius_ * factor, height_ * factor, periodic_z_);
}

std::unique_ptr<Container> Cylinder::clone() const { return std::make_unique<Cylinder>(*this); }

}  // namespace pebblepack::geometry
