#pragma once

// Internal to the walled containers (Box, Cylinder, Annulus, Sphere): parameter checks and the
// rounding-safe clamps behind push_inside and sample_interior.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "pebblepack/core/vec3.h"

namespace pebblepack::geometry::detail {

/// Throws std::invalid_argument unless `value` is a finite number > 0.
inline void require_positive(const char* shape, const char* name, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(
        fmt::format("{}: {} must be a finite number > 0 (got {})", shape, name, value));
  }
}

/// Throws std::invalid_argument unless 0 <= clearance <= inradius (sample_interior's rule).
inline void require_clearance(const char* shape, double clearance, double inradius) {
  if (!(clearance >= 0.0) || clearance > inradius) {
    throw std::invalid_argument(fmt::format(
        "{}: clearance must be in [0, inradius] = [0, {}] (got {})", shape, inradius, clearance));
  }
}

/// Distance from the axis z of the point (x, y, .). Every wall test of the cylinder and the
/// annulus goes through this one expression, so that push_inside checks exactly what
/// signed_distance computes.
inline double distance_from_axis(double x, double y) { return std::sqrt(x * x + y * y); }

/// The coordinate nearest to `x` at which a sphere of `radius` clears both walls of the slab
/// [0, length], as signed_distance evaluates them: x >= radius and length - x >= radius, both in
/// floating point. `x` itself (bit for bit) when it already clears them. Precondition:
/// radius <= length / 2.
inline double clamp_into_slab(double x, double length, double radius) {
  assert(radius <= 0.5 * length);
  if (x < radius) return radius;  // then length - radius >= length / 2 >= radius
  if (length - x >= radius) return x;
  // length - radius can round up so that length - (length - radius) < radius: step down by ulps.
  // The loop ends by length / 2 at the latest, which passes exactly (length / 2 >= radius).
  double upper = length - radius;
  while (length - upper < radius) upper = std::nextafter(upper, 0.0);
  return upper;
}

/// The point (x, y) moved along its radial direction (ux, uy) (a unit vector) to the radius
/// `target`, then by whole ulps of `target` until the rounded result clears the walls:
/// `direction(distance_from_axis)` is 0 when it does, +1 when it lies too near the axis, -1 when
/// too far. A few steps at most; bounded for the case that no representable radius clears (an
/// annulus at radius == inradius(), where the admissible radius may fall between two doubles),
/// which ends within an ulp or two of it.
template <class Direction>
inline void move_to_radius(double& x, double& y, double ux, double uy, double target,
                           Direction direction) {
  constexpr int MAX_STEPS = 64;
  constexpr double INF = std::numeric_limits<double>::infinity();
  for (int step = 0;; ++step) {
    const double nx = ux * target;
    const double ny = uy * target;
    const int way = direction(distance_from_axis(nx, ny));
    if (way == 0 || step == MAX_STEPS) {
      x = nx;
      y = ny;
      return;
    }
    target = std::max(0.0, std::nextafter(target, way > 0 ? INF : 0.0));
  }
}

/// Inside a cylinder or annulus with end plates at z = 0 and z = H: lowers `distance` to the
/// nearer plate's (`lower` = z, `upper` = H - z) where that is nearer, `normal` following; ties
/// keep the wall found before, then the bottom.
inline void nearer_end_plate(double lower, double upper, double& distance, core::Vec3& normal) {
  if (lower < distance) {
    distance = lower;
    normal = {0.0, 0.0, 1.0};
  }
  if (upper < distance) {
    distance = upper;
    normal = {0.0, 0.0, -1.0};
  }
}

/// Outside a solid of revolution about the z axis (cylinder, annulus): minus the distance to
/// its nearest point, which lies in the point's own half-plane through the axis; `radial` and
/// `axial` are the displacements to that point along e_r = (ex, ey, 0) and along z, and
/// `inward_normal` (if given) receives the unit vector along the displacement.
inline double outside_distance_of_revolution(double radial, double axial, double ex, double ey,
                                             core::Vec3* inward_normal) {
  const double distance = std::hypot(radial, axial);
  if (inward_normal != nullptr) {
    *inward_normal = {ex * radial / distance, ey * radial / distance, axial / distance};
  }
  return -distance;
}

}  // namespace pebblepack::geometry::detail
