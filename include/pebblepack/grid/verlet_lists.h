#pragma once

#include <cstdint>
#include <vector>

namespace pebblepack::grid {

/// Per-item neighbour lists in one flat pool (DESIGN.md section 4): item i owns the slots
/// [begin(i), begin(i) + size(i)) of the pool, each holding a neighbour's index. A list that
/// outgrows its slots moves to the end of the pool with half as much room again; abandoned
/// slots are reclaimed when they are a quarter of the pool and the pool is full.
class VerletLists {
 public:
  /// Largest number of items.
  static constexpr std::uint32_t MAX_ITEMS = 0xfffffffeu;

  /// Lists for `item_count` items, each with room for `initial_capacity` entries.
  VerletLists(std::size_t item_count, std::uint32_t initial_capacity);
  /// Lists for capacities.size() items, item i with room for capacities[i] entries.
  explicit VerletLists(const std::vector<std::uint32_t>& capacities);

  /// First entry of item i's list.
  const std::uint32_t* begin(std::uint32_t i) const { return pool_.data() + begin_[i]; }
  /// One past the last entry of item i's list.
  const std::uint32_t* end(std::uint32_t i) const { return pool_.data() + begin_[i] + size_[i]; }
  /// Number of entries in item i's list.
  std::uint32_t size(std::uint32_t i) const { return size_[i]; }
  /// Number of items.
  std::size_t item_count() const { return size_.size(); }

  /// Appends neighbour `j` to item i's list.
  void append(std::uint32_t i, std::uint32_t j) {
    if (size_[i] == capacity_[i]) grow(i);
    pool_[begin_[i] + size_[i]++] = j;
  }
  /// Removes neighbour `j` from item i's list (order not kept); does nothing if it is absent.
  void remove(std::uint32_t i, std::uint32_t j) {
    std::uint32_t* first = pool_.data() + begin_[i];
    const std::uint32_t n = size_[i];
    for (std::uint32_t k = 0; k < n; ++k) {
      if (first[k] == j) {
        first[k] = first[n - 1];
        --size_[i];
        return;
      }
    }
  }
  /// Empties item i's list (its slots stay reserved).
  void clear(std::uint32_t i) { size_[i] = 0; }

  /// Bytes held by the pool and the per-item bookkeeping.
  std::size_t memory_bytes() const;
  /// Total entries over all lists.
  std::size_t total_entries() const;

 private:
  void allocate(const std::vector<std::uint32_t>& capacities);
  void grow(std::uint32_t i);
  void compact();

  std::vector<std::uint32_t> pool_;
  std::vector<std::uint32_t> begin_;
  std::vector<std::uint32_t> size_;
  std::vector<std::uint32_t> capacity_;
  std::size_t live_slots_ = 0;
};

}  // namespace pebblepack::grid
