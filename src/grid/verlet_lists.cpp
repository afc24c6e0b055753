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
  allocate(std::vector<std::uint32_t>(item_count, std::max<std::uint32_t>(initial_capacity, 1)));
}

VerletLists::VerletLists(const std::vector<std::uint32_t>& capacities) {
  if (capacities.size() > MAX_ITEMS) {
    throw std::invalid_argument(
        fmt::format("VerletLists: at most {} items (got {})", MAX_ITEMS, capacities.size()));
  }
  allocate(capacities);
}

void VerletLists::allocate(const std::vector<std::uint32_t>& capacities) {
  const std::size_t n = capacities.size();
  begin_.resize(n);
  size_.assign(n, 0);
  capacity_.resize(n);
  live_slots_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    begin_[i] = static_cast<std::uint32_t>(live_slots_);
    capacity_[i] = std::max<std::uint32_t>(capacities[i], 1);
    live_slots_ += capacity_[i];
    if (live_slots_ >= 0xffffffffu) {
      throw std::length_error(
          fmt::format("VerletLists: {} items need more than 2^32 entries", n));
    }
  }
  pool_.reserve(live_slots_ + live_slots_ / 8);
  pool_.resize(live_slots_);
}

void VerletLists::grow(std::uint32_t i) {
  // Lists grow by half: they outgrow their room seldom, and a doubling would waste memory on
  // every list that does.
  const std::uint32_t old_capacity = capacity_[i];
  const std::uint32_t new_capacity = old_capacity + old_capacity / 2 + 4;
  if (pool_.size() + new_capacity > pool_.capacity()) {
    // Out of room: reclaim abandoned slots if they are a quarter of the pool, else add an
    // eighth (a geometric step, so appends stay amortised O(1) without doubling the pool).
    if (4 * (pool_.size() - live_slots_) > pool_.size()) {
      compact();
    } else {
      pool_.reserve(pool_.size() + std::max<std::size_t>(new_capacity, pool_.size() / 8));
    }
  }
  if (pool_.size() + new_capacity >= 0xffffffffu) {
    throw std::length_error("VerletLists: neighbour pool exceeds 2^32 entries");
  }
  const std::size_t at = pool_.size();
  pool_.resize(at + new_capacity);
  std::copy_n(pool_.begin() + begin_[i], size_[i], pool_.begin() + static_cast<std::ptrdiff_t>(at));
  begin_[i] = static_cast<std::uint32_t>(at);
  capacity_[i] = new_capacity;
  live_slots_ += new_capacity - old_capacity;
}

void VerletLists::compact() {
  std::vector<std::uint32_t> packed;
  packed.reserve(live_slots_ + live_slots_ / 8);
  packed.resize(live_slots_);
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
