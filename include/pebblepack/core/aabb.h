#pragma once

#include "pebblepack/core/vec3.h"

namespace pebblepack::core {

/// Axis-aligned box [lower, upper] (value type).
struct Aabb {
  Vec3 lower;
  Vec3 upper;

  /// Edge lengths upper - lower.
  constexpr Vec3 extent() const { return upper - lower; }
};

}  // namespace pebblepack::core
