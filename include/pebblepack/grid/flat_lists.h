#pragma once

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace pebblepack::grid {

/// Many short lists of T in one flat pool (docs/design.md §5): owner i holds the slots
/// [begin(i), begin(i) + size(i)). A list that outgrows its slots moves to the end of the pool
/// with half as much room again; when the pool is full, abandoned slots are reclaimed in place.
/// Appends never double the pool, so it stays near its live size.
template <class T>
class FlatLists {
 public:
  /// Largest number of owners.
  static constexpr std::uint32_t MAX_ITEMS = 0xfffffffeu;

  FlatLists() = default;
  /// Lists for capacities.size() owners, owner i with room for capacities[i] entries.
  explicit FlatLists(const std::vector<std::uint32_t>& capacities) { allocate(capacities); }

  /// First entry of owner i's list.
  const T* begin(std::uint32_t i) const { return pool_.data() + begin_[i]; }
  /// First entry of owner i's list.
  T* begin(std::uint32_t i) { return pool_.data() + begin_[i]; }
  /// One past the last entry of owner i's list.
  const T* end(std::uint32_t i) const { return pool_.data() + begin_[i] + size_[i]; }
  /// One past the last entry of owner i's list.
  T* end(std::uint32_t i) { return pool_.data() + begin_[i] + size_[i]; }
  /// Number of entries in owner i's list.
  std::uint32_t size(std::uint32_t i) const { return size_[i]; }
  /// Number of owners.
  std::size_t item_count() const { return size_.size(); }

  /// Appends `value` to owner i's list.
  void append(std::uint32_t i, const T& value) {
    if (size_[i] == capacity_[i]) grow(i);
    pool_[begin_[i] + size_[i]++] = value;
  }
  /// Removes entry k of owner i's list, moving the last entry into its place.
  void remove_at(std::uint32_t i, std::uint32_t k) {
    T* first = pool_.data() + begin_[i];
    first[k] = first[size_[i] - 1];
    --size_[i];
  }
  /// Empties owner i's list (its slots stay reserved).
  void clear(std::uint32_t i) { size_[i] = 0; }
  /// Replaces owner i's list by the `count` entries at `values` (which must not lie in the pool).
  void assign(std::uint32_t i, const T* values, std::uint32_t count) {
    size_[i] = 0;
    if (count > capacity_[i]) grow(i, count);
    std::copy_n(values, count, pool_.data() + begin_[i]);
    size_[i] = count;
  }

  /// Bytes held by the pool and the per-owner bookkeeping.
  std::size_t memory_bytes() const {
    return pool_.capacity() * sizeof(T) +
           (begin_.capacity() + size_.capacity() + capacity_.capacity()) * sizeof(std::uint32_t);
  }
  /// Total entries over all lists.
  std::size_t total_entries() const {
    std::size_t total = 0;
    for (std::uint32_t s : size_) total += s;
    return total;
  }

 private:
  static constexpr std::size_t MAX_SLOTS = 0xffffffffu;

  void allocate(const std::vector<std::uint32_t>& capacities) {
    const std::size_t n = capacities.size();
    if (n > MAX_ITEMS) {
      throw std::invalid_argument("FlatLists: at most " + std::to_string(MAX_ITEMS) +
                                  " lists (got " + std::to_string(n) + ")");
    }
    begin_.resize(n);
    size_.assign(n, 0);
    capacity_.resize(n);
    live_slots_ = 0;
    for (std::size_t i = 0; i < n; ++i) {
      begin_[i] = static_cast<std::uint32_t>(live_slots_);
      capacity_[i] = std::max<std::uint32_t>(capacities[i], 1);
      live_slots_ += capacity_[i];
      if (live_slots_ >= MAX_SLOTS) {
        throw std::length_error("FlatLists: " + std::to_string(n) +
                                " lists need more than 2^32 entries");
      }
    }
    pool_.reserve(live_slots_ + live_slots_ / 8);
    pool_.resize(live_slots_);
  }

  /// Moves owner i's list to new room for at least `at_least` entries and half as many again
  /// as it had room for.
  void grow(std::uint32_t i, std::uint32_t at_least = 0) {
    const std::uint32_t old_capacity = capacity_[i];
    const std::uint32_t new_capacity = std::max(old_capacity + old_capacity / 2 + 4, at_least);
    if (pool_.size() + new_capacity > pool_.capacity()) {
      // Out of room: reclaim abandoned slots in place if there are enough of them; otherwise
      // add an eighth (a geometric step, so appends stay amortised O(1)). Either way the pool
      // is never copied whole while another copy exists, except in that rare reallocation.
      if (16 * (pool_.size() - live_slots_) >= pool_.size() &&
          pool_.size() - live_slots_ >= new_capacity) {
        compact();
      } else {
        pool_.reserve(pool_.size() + std::max<std::size_t>(new_capacity, pool_.size() / 8));
      }
    }
    if (pool_.size() + new_capacity >= MAX_SLOTS) {
      throw std::length_error("FlatLists: pool exceeds 2^32 entries");
    }
    const std::size_t at = pool_.size();
    pool_.resize(at + new_capacity);
    std::copy_n(pool_.begin() + begin_[i], size_[i],
                pool_.begin() + static_cast<std::ptrdiff_t>(at));
    begin_[i] = static_cast<std::uint32_t>(at);
    capacity_[i] = new_capacity;
    live_slots_ += new_capacity - old_capacity;
  }

  /// Packs the lists to the bottom of the pool in place, in the order they lie in it, and trims
  /// each list's room to its entries and an eighth more (a list keeps no room it once needed).
  void compact() {
    std::vector<std::uint32_t> order(begin_.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::uint32_t a, std::uint32_t b) { return begin_[a] < begin_[b]; });
    std::size_t at = 0;
    for (const std::uint32_t i : order) {
      // at <= begin_[i] always, so a forward copy never overwrites what it still has to read.
      std::copy_n(pool_.begin() + begin_[i], size_[i],
                  pool_.begin() + static_cast<std::ptrdiff_t>(at));
      begin_[i] = static_cast<std::uint32_t>(at);
      const std::uint32_t trimmed = std::max<std::uint32_t>(size_[i] + size_[i] / 8 + 2, 1);
      if (trimmed < capacity_[i]) {
        live_slots_ -= capacity_[i] - trimmed;
        capacity_[i] = trimmed;
      }
      at += capacity_[i];
    }
    pool_.resize(at);
  }

  std::vector<T> pool_;
  std::vector<std::uint32_t> begin_;
  std::vector<std::uint32_t> size_;
  std::vector<std::uint32_t> capacity_;
  std::size_t live_slots_ = 0;
};

}  // namespace pebblepack::grid
