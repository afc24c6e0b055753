#pragma once

#include <cstdint>
#include <vector>

#include "pebblepack/packing/indexed_heap.h"

namespace pebblepack::packing {

/// The smallest of N keys and its item, kept as the minima of blocks of BLOCK consecutive items
/// in an IndexedHeap over the blocks. Items that are near in space are near in number (the
/// engine renumbers them along a Morton curve), so the keys one Jodrey-Tory iteration changes
/// fall in a few blocks; each change costs at most a scan of BLOCK contiguous keys and an update
/// of a heap of N / BLOCK entries, small enough to stay in cache at N = 10^6 (a heap over all N
/// items misses the cache on every level below the top few).
class BlockMinimum {
 public:
  /// Items per block.
  static constexpr std::uint32_t BLOCK = 16;

  /// Item i with key keys[i], for every i.
  explicit BlockMinimum(std::vector<double> keys = {});

  /// Number of items.
  std::size_t size() const { return keys_.size(); }
  /// An item with the smallest key (the lowest-numbered such item of its block). Requires
  /// size() > 0 and no change since the last refresh().
  std::uint32_t top() const { return block_argmin_[heap_.top()]; }
  /// The smallest key. Same requirements as top().
  double top_key() const { return heap_.top_key(); }
  /// Current key of item i.
  double key(std::uint32_t i) const { return keys_[i]; }

  /// Sets the key of item i. A key that falls below its block's minimum takes effect at once;
  /// any other change is settled by the next refresh().
  void set(std::uint32_t i, double key) {
    const double old = keys_[i];
    keys_[i] = key;
    const std::uint32_t b = i / BLOCK;
    if (key < heap_.key(b)) {
      block_argmin_[b] = i;
      heap_.update(b, key);
    } else if (block_argmin_[b] == i && key > old) {
      if (!dirty_[b]) {
        dirty_[b] = 1;
        dirty_blocks_.push_back(b);
      }
    }
  }
  /// Recomputes the minima of the blocks whose minimum item's key rose.
  void refresh() {
    for (const std::uint32_t b : dirty_blocks_) {
      rescan_block(b);
      dirty_[b] = 0;
    }
    dirty_blocks_.clear();
  }

  /// Whether every block's minimum and the heap are consistent with the keys (test check, O(N)).
  bool is_valid() const;

 private:
  void rescan_block(std::uint32_t b);

  std::vector<double> keys_;
  std::vector<std::uint32_t> block_argmin_;
  std::vector<std::uint8_t> dirty_;
  std::vector<std::uint32_t> dirty_blocks_;
  IndexedHeap heap_;
};

}  // namespace pebblepack::packing
