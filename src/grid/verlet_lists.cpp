#include "pebblepack/grid/verlet_lists.h"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace pebblepack::grid {

namespace {
std::vector<std::uint32_t> uniform_capacities(std::size_t item_count, std::uint32_t capacity) {
  if (item_count > VerletLists::MAX_ITEMS) {
    throw std::invalid_argument(
        fmt::format("VerletLists: at most {} items (got {})", VerletLists::MAX_ITEMS, item_count));
  }
  return std::vector<std::uint32_t>(item_count, std::max<std::uint32_t>(capacity, 1));
}
}  // namespace

VerletLists::VerletLists(std::size_t item_count, std::uint32_t initial_capacity)
    : FlatLists<std::uint32_t>(uniform_capacities(item_count, initial_capacity)) {}

}  // namespace pebblepack::grid
