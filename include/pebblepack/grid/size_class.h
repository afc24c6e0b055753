#pragma once

#include <algorithm>
#include <cmath>

namespace pebblepack::grid {

/// Largest size class number (classes 0 .. MAX_SIZE_CLASS).
constexpr int MAX_SIZE_CLASS = 63;

/// The size class of `size` among sizes up to `largest` (both > 0): class c holds the sizes in
/// (largest 2^-(c+1), largest 2^-c], so that sizes within a class differ by at most a factor 2
/// (exact powers of two, to a relative 1e-12, fall in the class above). Neighbour searches over
/// wide size ranges keep one grid per class.
inline int size_class(double size, double largest) {
  const double c = std::floor(-std::log2(size / largest) + 1e-12);
  return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(MAX_SIZE_CLASS)));
}

}  // namespace pebblepack::grid
