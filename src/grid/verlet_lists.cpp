#include "pebblepack/grid/verlet_lists.h"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace pebblepack::grid {

VerletLists::VerletLists(std::size_t item_count, std::uint32_t initial_capacity) {
  if (item_count > MAX_ITEMS) {
    throw std::invalid_argument(
        fmt::format("VerletLists: at most {} items (got {})", MAX_ITEMS, item_count));
  }
  const std::uint32_t capacity = std::max<std::uint32_t>(initial_capacity, 1);
  live_slots_ = item_count * capacity;
  if (live_slots_ >= 0xffffffffu) {
    throw std::length_error(
        fmt::format("VerletLists: {} items x {} slots exceed 2^32 entries", item_count, capacity));
  }
  pool_.assign(live_slots_, 0);
  begin_.resize(item_count);
  size_.assign(item_count, 0);
  capacity_.assign(item_count, capacity);
  for (std::size_t i = 0; i < item_count; ++i) begin_[i] = static_cast<std::uint32_t>(i * capacity);
}

void VerletLists::grow(std::uint32_t i) {
  const std::uint32_t old_capacity = capacity_[i];
  const std::uint32_t new_capacity = old_capacity * 2;
  if (pool_.size() + new_capacity > 0xffffffffu) {
    compact();
    if (pool_.size() + new_capacity > 0xffffffffu) {
      throw std::length_error("VerletLists: neighbour pool exceeds 2^32 entries");
    }
  }
  const std::size_t at = pool_.size();
  pool_.resize(at + new_capacity);
  std::copy_n(pool_.begin() + begin_[i], size_[i], pool_.begin() + static_cast<std::ptrdiff_t>(at));
  begin_[i] = static_cast<std::uint32_t>(at);
  capacity_[i] = new_capacity;
  live_slots_ += new_capacity - old_capacity;
  if (pool_.size() > 2 * live_slots_ + 1024) compact();
}

void VerletLists::compact() {
  std::vector<std::uint32_t> packed(live_slots_);
  std::size_t at = 0;
  for (std::size_t i = 0; i < begin_.size(); ++i) {
    std::copy_n(pool_.begin() + begin_[i], size_[i], packed.begin() + static_cast<std::ptrdiff_t>(at));
    begin_[i] = static_cast<std::uint32_t>(at);
    at += capacity_[i];
  }
  pool_.swap(packed);
}

std::size_t VerletLists::memory_bytes() const {
  return pool_.capacity() * sizeof(std::uint32_t) +
         (begin_.capacity() + size_.capacity() + capacity_.capacity()) * sizeof(std::uint32_t);
}

std::size_t VerletLists::total_entries() const {
  std::size_t total = 0;
  for (std::uint32_t s : size_) total += s;
  return total;
}

}  // namespace pebblepack::grid
