#include "pebblepack/geometry/periodic_box.h"

#include "pebblepack/core/minimum_image.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace pebblepack::geometry {

namespace {
void require_positive_edge(double value, const char* axis) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(
        fmt::format("PeriodicBox: edge L{} must be a finite number > 0 (got {})", axis, value));
  }
}
}  // namespace

PeriodicBox::PeriodicBox(const core::Vec3& edges) : edges_(edges) {
  require_positive_edge(edges.x, "x");
  require_positive_edge(edges.y, "y");
  require_positive_edge(edges.z, "z");
}

core::Vec3 PeriodicBox::wrap(const core::Vec3& point) const {
  core::Vec3 wrapped;
  for (int axis = 0; axis < 3; ++axis) {
    const double length = edges_[axis];
    double value = point[axis] - length * std::floor(point[axis] / length);
    // floor can leave exactly L for tiny negative inputs; [0, L) is the promise.
    if (value >= length) value -= length;
    if (value < 0.0) value = 0.0;
    wrapped[axis] = value;
  }
  return wrapped;
}

core::Vec3 PeriodicBox::minimum_image(const core::Vec3& a, const core::Vec3& b) const {
  return core::minimum_image(b - a, edges_, periodic_axes());
}

double PeriodicBox::volume() const { return edges_.x * edges_.y * edges_.z; }

double PeriodicBox::inradius() const { return std::numeric_limits<double>::infinity(); }

core::Aabb PeriodicBox::bounding_box() const { return {{0.0, 0.0, 0.0}, edges_}; }

core::Vec3 PeriodicBox::sample_interior(core::RandomEngine& engine, double /*clearance*/) const {
  // No walls: the clearance never constrains a periodic box.
  const double x = core::uniform01(engine) * edges_.x;
  const double y = core::uniform01(engine) * edges_.y;
  const double z = core::uniform01(engine) * edges_.z;
  return {x, y, z};
}

double PeriodicBox::signed_distance(const core::Vec3& /*point*/, core::Vec3* inward_normal) const {
  if (inward_normal != nullptr) *inward_normal = {0.0, 0.0, 0.0};
  return std::numeric_limits<double>::infinity();
}

core::Vec3 PeriodicBox::push_inside(const core::Vec3& centre, double /*radius*/) const {
  return centre;
}

std::unique_ptr<Container> PeriodicBox::scaled(double factor) const {
  return std::make_unique<PeriodicBox>(edges_ * factor);
}

std::unique_ptr<Container> PeriodicBox::clone() const {
  return std::make_unique<PeriodicBox>(*this);
}

}  // namespace pebblepack::geometry
