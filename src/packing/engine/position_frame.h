#pragma once

// Internal to the Jodrey-Tory engine: the fixed-point frame of the sphere centres (position
// units, periodic images) and the wall step (step 3) that keeps spheres inside.

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <vector>

#include "pebblepack/core/aabb.h"
#include "pebblepack/core/vec3.h"
#include "pebblepack/geometry/container.h"
#include "sphere_record.h"

namespace pebblepack::packing {

/// 2^64 and 2^-64: a periodic edge is 2^64 position units.
inline constexpr double TWO_64 = 18446744073709551616.0;
inline constexpr double INVERSE_TWO_64 = 1.0 / TWO_64;
/// A walled axis of extent L is mapped onto WALLED_RANGE * L = 2^64 units with the container in
/// the middle, [1.5 L, 2.5 L): differences of two coordinates then never wrap around, and a move
/// that leaves the container for an instant (step 2, before the wall step) stays representable.
inline constexpr double WALLED_RANGE = 4.0;
inline constexpr double WALLED_FIRST = 1.5;

/// A length in units rounded to the nearest whole unit (|units| < 2^63).
inline std::int64_t round_units(double units) {
  return static_cast<std::int64_t>(units + (units >= 0.0 ? 0.5 : -0.5));
}

/// How position units (Sphere::x, y, z: uint64_t) map onto the container's frame: along a
/// periodic axis of edge L, L = 2^64 units and coordinates wrap by themselves (the signed
/// difference of two is the minimum image); along a walled axis 4 L = 2^64 units, the container
/// in [1.5 L, 2.5 L). Reference centres (Sphere::ref_x, ...) are the top 32 bits.
struct PositionFrame {
  std::array<bool, 3> periodic{};
  core::Vec3 origin;        ///< container-frame coordinates of position 0 along each axis
  core::Vec3 unit;          ///< engine length of one position unit along each axis, (L or 4 L) / 2^64
  core::Vec3 inverse_unit;  ///< 1 / unit
  core::Vec3 unit32;        ///< engine length of one reference unit, (L or 4 L) / 2^32

  PositionFrame() = default;
  /// The frame of a container with bounding box `bounds`, periodic along `periodic_axes`.
  PositionFrame(const core::Aabb& bounds, std::array<bool, 3> periodic_axes)
      : periodic(periodic_axes) {
    const core::Vec3 edges = bounds.extent();
    for (int a = 0; a < 3; ++a) {
      const double range = periodic[a] ? edges[a] : WALLED_RANGE * edges[a];
      origin[a] = bounds.lower[a] - (periodic[a] ? 0.0 : WALLED_FIRST * edges[a]);
      unit[a] = range * INVERSE_TWO_64;
      inverse_unit[a] = TWO_64 / range;
      unit32[a] = range * (1.0 / 4294967296.0);
    }
  }

  /// Whether every axis is periodic (no wall bounds the container).
  bool fully_periodic() const { return periodic[0] && periodic[1] && periodic[2]; }

  /// The position units of a container-frame coordinate along axis a (wrapped into the period
  /// along a periodic axis).
  std::uint64_t to_units(double coordinate, int a) const {
    double t = (coordinate - origin[a]) * inverse_unit[a];
    if (periodic[a]) t -= TWO_64 * std::floor(t * INVERSE_TWO_64);
    return static_cast<std::uint64_t>(std::clamp(t, 0.0, 0x1.fffffffffffffp63));
  }
  /// Centre of sphere s in the container's frame (engine units); along periodic axes within
  /// one period of the bounding box.
  core::Vec3 position(const Sphere& s) const {
    return {origin.x + static_cast<double>(s.x) * unit.x,
            origin.y + static_cast<double>(s.y) * unit.y,
            origin.z + static_cast<double>(s.z) * unit.z};
  }
  /// Minimum-image vector from sphere a to sphere b in engine units.
  core::Vec3 separation(const Sphere& a, const Sphere& b) const {
    return {static_cast<double>(static_cast<std::int64_t>(b.x - a.x)) * unit.x,
            static_cast<double>(static_cast<std::int64_t>(b.y - a.y)) * unit.y,
            static_cast<double>(static_cast<std::int64_t>(b.z - a.z)) * unit.z};
  }
  /// Squared minimum-image distance between spheres a and b in engine units, given the frame's
  /// `unit` (a copy the caller holds in a local, so that stores cannot force reloads).
  static double distance2(const Sphere& a, const Sphere& b, const core::Vec3& unit) {
    const double dx = static_cast<double>(static_cast<std::int64_t>(b.x - a.x)) * unit.x;
    const double dy = static_cast<double>(static_cast<std::int64_t>(b.y - a.y)) * unit.y;
    const double dz = static_cast<double>(static_cast<std::int64_t>(b.z - a.z)) * unit.z;
    return dx * dx + dy * dy + dz * dz;
  }
  /// Moves sphere s by `length` along the unit vector u.
  void displace(Sphere& s, const core::Vec3& u, double length) const {
    s.x += static_cast<std::uint64_t>(round_units(length * u.x * inverse_unit.x));
    s.y += static_cast<std::uint64_t>(round_units(length * u.y * inverse_unit.y));
    s.z += static_cast<std::uint64_t>(round_units(length * u.z * inverse_unit.z));
  }
  /// Moves sphere s by `shift` (engine units).
  void shift(Sphere& s, const core::Vec3& shift) const {
    s.x += static_cast<std::uint64_t>(round_units(shift.x * inverse_unit.x));
    s.y += static_cast<std::uint64_t>(round_units(shift.y * inverse_unit.y));
    s.z += static_cast<std::uint64_t>(round_units(shift.z * inverse_unit.z));
  }
  /// Squared distance of sphere a from its reference centre.
  double drift2(const Sphere& a) const {
    auto axis = [](std::uint64_t x, std::uint32_t ref, double unit) {
      return static_cast<double>(static_cast<std::int64_t>(x - (std::uint64_t{ref} << 32))) * unit;
    };
    const double dx = axis(a.x, a.ref_x, unit.x);
    const double dy = axis(a.y, a.ref_y, unit.y);
    const double dz = axis(a.z, a.ref_z, unit.z);
    return dx * dx + dy * dy + dz * dz;
  }
  /// Makes the current centre of sphere a its reference centre.
  static void set_reference(Sphere& a) {
    a.ref_x = static_cast<std::uint32_t>(a.x >> 32);
    a.ref_y = static_cast<std::uint32_t>(a.y >> 32);
    a.ref_z = static_cast<std::uint32_t>(a.z >> 32);
  }
};

/// Step 3, the walls: a sphere whose outer sphere crosses a wall is shifted into the interior
/// along the wall's inward normal (paper section 4.1). Per sphere a clearance is kept, so that
/// a sphere provably clear of every wall is not looked at (see after_move).
struct Walls {
  bool present = false;  ///< whether any wall bounds the container (step 3 is needed)
  /// Per sphere, the clearance left before step 3 must look (see after_move); 0 at the start,
  /// so that the first move of each sphere checks.
  std::vector<double> slack;
  double margin = 0.0;    ///< kept clear of rounding in the containers' distances
  double rounding = 0.0;  ///< bound on the rounding of one displacement to whole units

  /// Walls for `count` spheres in a container of bounding-box edges `edges`, or none if the
  /// frame is periodic along every axis.
  void start(std::size_t count, const core::Vec3& edges, const PositionFrame& frame) {
    present = !frame.fully_periodic();
    if (!present) return;
    slack.assign(count, 0.0);
    // Far above the rounding of any container's distances, far below any physical scale.
    margin = 1e-6 * core::norm(edges);
    // Rounding a displacement to whole units moves it by at most half a unit per axis.
    rounding = frame.unit.x + frame.unit.y + frame.unit.z;
  }

  /// Shifts sphere s, if its outer sphere (radius f_I r~_out, `outer` = r~_out) crosses a wall
  /// of `container`, into the interior along the wall's inward normal.
  static void push_inside(Sphere& s, const geometry::Container& container,
                          const PositionFrame& frame, double outer) {
    const core::Vec3 p = frame.position(s);
    const core::Vec3 q = container.push_inside(p, s.f * outer);
    if (q.x == p.x && q.y == p.y && q.z == p.z) return;
    frame.shift(s, q - p);
  }

  /// Step 3 for sphere s (number i), which has just been displaced by `moved` (engine units):
  /// push_inside, skipped while the sphere is provably clear of every wall. slack[i] is a lower
  /// bound on signed_distance - f_I r~_out - margin at the last check, less the distances moved
  /// since: the signed distance changes by at most the distance moved and r~_out never grows,
  /// so a positive slack means push_inside would return the centre unchanged (the trajectory is
  /// the same either way).
  void after_move(std::uint32_t i, Sphere& s, double moved, const geometry::Container& container,
                  const PositionFrame& frame, double outer) {
    double& clearance = slack[i];
    clearance -= std::abs(moved) + rounding;
    const double radius = s.f * outer;
    if (clearance > 0.0) {
#ifndef NDEBUG
      const core::Vec3 p = frame.position(s);
      const core::Vec3 q = container.push_inside(p, radius);
      assert(q.x == p.x && q.y == p.y && q.z == p.z && "JodreyTory: wall slack is wrong");
#endif
      return;
    }
    // One query: a sphere that clears the walls (push_inside would return it unchanged) gets its
    // new slack; one that crosses is pushed and then touches a wall, so slack 0 checks it again
    // at its next move.
    const double distance = container.signed_distance(frame.position(s), nullptr);
    if (distance >= radius) {
      clearance = distance - radius - margin;
    } else {
      push_inside(s, container, frame, outer);
      clearance = 0.0;
    }
  }
};

}  // namespace pebblepack::packing
