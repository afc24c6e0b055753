#pragma once

#include <cstdint>
#include <vector>

#include "pebblepack/grid/flat_lists.h"

namespace pebblepack::grid {

/// Per-item neighbour lists (docs/design.md §5): item i's list holds the indices of its
/// neighbours, in one flat pool (see FlatLists).
class VerletLists : public FlatLists<std::uint32_t> {
 public:
  /// Lists for `item_count` items, each with room for `initial_capacity` entries.
  VerletLists(std::size_t item_count, std::uint32_t initial_capacity);
  /// Lists for capacities.size() items, item i with room for capacities[i] entries.
  explicit VerletLists(const std::vector<std::uint32_t>& capacities)
      : FlatLists<std::uint32_t>(capacities) {}

  /// Removes neighbour `j` from item i's list (order not kept); does nothing if it is absent.
  void remove(std::uint32_t i, std::uint32_t j) {
    const std::uint32_t* first = begin(i);
    const std::uint32_t n = size(i);
    for (std::uint32_t k = 0; k < n; ++k) {
      if (first[k] == j) {
        remove_at(i, k);
        return;
      }
    }
  }
};

}  // namespace pebblepack::grid
