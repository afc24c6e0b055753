#pragma once

// Internal to the Jodrey-Tory engine: the smallest key of Eq. 2 over all spheres, and the
// keys one iteration changed.

#include <cstdint>
#include <vector>

#include "pebblepack/packing/block_minimum.h"
#include "sphere_record.h"

namespace pebblepack::packing {

/// The keys of Eq. 2 across spheres. Each sphere's own key and nearest neighbour (with its
/// STALE bit) live in its Sphere record; this keeps their smallest in block minima — its sphere
/// is one of the worst pair, its key r~_in^2 — and files the spheres whose key an iteration
/// changed, each once, so that the block minima are told of every change once.
struct KeyIndex {
  BlockMinimum minimum;  ///< the smallest key: its sphere is one of the worst pair
  std::uint32_t stamp = 0;  ///< Sphere::stamp of the spheres in `changed` this iteration
  std::vector<std::uint32_t> changed;

  /// Files sphere k, whose record is s, in `changed` (once per iteration).
  void mark_changed(Sphere& s, std::uint32_t k) {
    if (s.stamp != stamp) {
      s.stamp = stamp;
      changed.push_back(k);
    }
  }
};

}  // namespace pebblepack::packing
