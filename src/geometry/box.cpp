#include "pebblepack/geometry/box.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "walls.h"

namespace pebblepack::geometry {

namespace {
constexpr double INF = std::numeric_limits<double>::infinity();
}  // namespace

Box::Box(const core::Vec3& edges, std::array<bool, 3> periodic)
    : edges_(edges), periodic_(periodic) {
  detail::require_positive("Box", "edge Lx", edges.x);
  detail::require_positive("Box", "edge Ly", edges.y);
  detail::require_positive("Box", "edge Lz", edges.z);
}

double Box::volume() const { return edges_.x * edges_.y * edges_.z; }

core::Aabb Box::bounding_box() const { return {{0.0, 0.0, 0.0}, edges_}; }

double Box::inradius() const {
  double inradius = INF;
  for (int axis = 0; axis < 3; ++axis) {
    if (!periodic_[axis]) inradius = std::min(inradius, 0.5 * edges_[axis]);
  }
  return inradius;
}

core::Vec3 Box::sample_interior(core::RandomEngine& engine, double clearance) const {
  detail::require_clearance("Box", clearance, inradius());
  // The points clearing the walls form the box shrunk by `clearance` along each walled axis:
  // sampled directly, no rejection needed.
  core::Vec3 p;
  for (int axis = 0; axis < 3; ++axis) {
    const double u = core::uniform01(engine);
    const double length = edges_[axis];
    p[axis] = periodic_[axis] ? u * length : clearance + u * (length - 2.0 * clearance);
  }
  // Rounding can leave a coordinate an ulp too close to the upper wall.
  return push_inside(p, clearance);
}

double Box::signed_distance(const core::Vec3& point, core::Vec3* inward_normal) const {
  double inside = INF;  // the nearest wall, while no walled coordinate is outside [0, L]
  core::Vec3 normal{0.0, 0.0, 0.0};
  bool outside = false;
  core::Vec3 to_region{0.0, 0.0, 0.0};  // from the point to the nearest point of the region
  for (int axis = 0; axis < 3; ++axis) {
    if (periodic_[axis]) continue;
    const double lower = point[axis];
    const double upper = edges_[axis] - point[axis];
    if (lower < 0.0) {
      outside = true;
      to_region[axis] = -lower;
    } else if (upper < 0.0) {
      outside = true;
      to_region[axis] = upper;
    } else if (!outside) {
      // Ties go to the lower wall and the first axis.
      if (lower < inside) {
        inside = lower;
        normal = {0.0, 0.0, 0.0};
        normal[axis] = 1.0;
      }
      if (upper < inside) {
        inside = upper;
        normal = {0.0, 0.0, 0.0};
        normal[axis] = -1.0;
      }
    }
  }
  if (!outside) {
    // With every axis periodic there is no wall: +infinity and a zero normal.
    if (inward_normal != nullptr) *inward_normal = normal;
    return inside;
  }
  // Outside: the nearest point of the region is the point clamped into [0, L] along the walled
  // axes (a face, edge or corner of the box).
  const double distance = std::hypot(to_region.x, to_region.y, to_region.z);
  if (inward_normal != nullptr) {
    *inward_normal = {to_region.x / distance, to_region.y / distance, to_region.z / distance};
  }
  return -distance;
}

core::Vec3 Box::push_inside(const core::Vec3& centre, double radius) const {
  assert(radius <= inradius());
  core::Vec3 pushed = centre;
  for (int axis = 0; axis < 3; ++axis) {
    if (periodic_[axis]) continue;
    pushed[axis] = detail::clamp_into_slab(centre[axis], edges_[axis], radius);
  }
  return pushed;
}

std::unique_ptr<Container> Box::scaled(double factor) const {
  detail::require_positive("Box", "scale factor", factor);
  return std::make_unique<Box>(edges_ * factor, periodic_);
}

std::unique_ptr<Container> Box::clone() const { return std::make_unique<Box>(*this); }

}  // namespace pebblepack::geometry
