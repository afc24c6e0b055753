#pragma once

#include <array>
#include <cmath>

#include "pebblepack/core/vec3.h"

namespace pebblepack::core {

/// The periodic image of the separation `d` of smallest length: along each axis that wraps
/// (`periodic`), d minus the whole number of `edges` nearest to it. The one minimum-image rule
/// of the library outside the engine (whose fixed-point positions wrap by themselves,
/// docs/design.md §5).
inline Vec3 minimum_image(Vec3 d, const Vec3& edges, const std::array<bool, 3>& periodic) {
  for (int axis = 0; axis < 3; ++axis) {
    if (periodic[axis]) d[axis] -= edges[axis] * std::nearbyint(d[axis] / edges[axis]);
  }
  return d;
}

}  // namespace pebblepack::core
