#include "pebblepack/geometry/spherical_container.h"

#include <cassert>
#include <cmath>
#include <numbers>

#include "walls.h"

namespace pebblepack::geometry {

namespace {
/// Distance from the origin; every wall test goes through this one expression, so that
/// push_inside checks exactly what signed_distance computes.
double central_distance(const core::Vec3& p) {
  return std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
}
}  // namespace

SphericalContainer::SphericalContainer(double radius) : radius_(radius) {
  detail::require_positive("SphericalContainer", "radius", radius);
}

double SphericalContainer::volume() const { return 4.0 / 3.0 * std::numbers::pi * radius_ * radius_ * radius_; }

core::Aabb SphericalContainer::bounding_box() const {
  return {{-radius_, -radius_, -radius_}, {radius_, radius_, radius_}};
}

core::Vec3 SphericalContainer::sample_interior(core::RandomEngine& engine, double clearance) const {
  detail::require_clearance("SphericalContainer", clearance, inradius());
  // Rejection from the cube around the ball of radius R - clearance (acceptance pi / 6); at
  // clearance = R the cube is the origin, which is accepted at once.
  const double reach = radius_ - clearance;
  core::Vec3 p;
  do {
    p.x = (2.0 * core::uniform01(engine) - 1.0) * reach;
    p.y = (2.0 * core::uniform01(engine) - 1.0) * reach;
    p.z = (2.0 * core::uniform01(engine) - 1.0) * reach;
  } while (p.x * p.x + p.y * p.y + p.z * p.z > reach * reach);
  // Rounding can leave the point an ulp short of the clearance.
  return push_inside(p, clearance);
}

double SphericalContainer::signed_distance(const core::Vec3& point, core::Vec3* inward_normal) const {
  const double rho = central_distance(point);
  if (inward_normal != nullptr) {
    // Towards the centre, inside and outside alike; at the centre itself, +x.
    *inward_normal = rho > 0.0 ? core::Vec3{-point.x / rho, -point.y / rho, -point.z / rho}
                               : core::Vec3{1.0, 0.0, 0.0};
  }
  return radius_ - rho;
}

core::Vec3 SphericalContainer::push_inside(const core::Vec3& centre, double radius) const {
  assert(radius <= radius_);
  const double rho = central_distance(centre);
  if (radius_ - rho >= radius) return centre;
  // Here rho > R - radius >= 0. Onto the radius R - radius, then down by ulps of the target
  // until the rounded result clears the wall (a few steps at most).
  constexpr int MAX_STEPS = 64;
  const core::Vec3 direction{centre.x / rho, centre.y / rho, centre.z / rho};
  double target = radius_ - radius;
  core::Vec3 pushed = direction * target;
  for (int step = 0; step < MAX_STEPS && radius_ - central_distance(pushed) < radius; ++step) {
    target = std::nextafter(target, 0.0);
    pushed = direction * target;
  }
  return pushed;
}

std::unique_ptr<Container> SphericalContainer::scaled(double factor) const {
  detail::require_positive("SphericalContainer", "scale factor", factor);
  return std::make_unique<SphericalContainer>(radius_ * factor);
}

std::unique_ptr<Container> SphericalContainer::clone() const { return std::make_unique<SphericalContainer>(*this); }

}  // namespace pebblepack::geometry
