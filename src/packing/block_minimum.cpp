#include "pebblepack/packing/block_minimum.h"

#include <algorithm>
#include <limits>

namespace pebblepack::packing {

BlockMinimum::BlockMinimum(std::vector<double> keys) : keys_(std::move(keys)) {
  const std::size_t blocks = (keys_.size() + BLOCK - 1) / BLOCK;
  block_argmin_.assign(blocks, 0);
  dirty_.assign(blocks, 0);
  std::vector<double> minima(blocks, std::numeric_limits<double>::infinity());
  for (std::uint32_t b = 0; b < blocks; ++b) {
    const std::uint32_t first = b * BLOCK;
    const auto last =
        static_cast<std::uint32_t>(std::min<std::size_t>(first + BLOCK, keys_.size()));
    block_argmin_[b] = first;
    for (std::uint32_t i = first; i < last; ++i) {
      if (keys_[i] < keys_[block_argmin_[b]]) block_argmin_[b] = i;
    }
    minima[b] = keys_[block_argmin_[b]];
  }
  heap_ = IndexedHeap(minima);
  dirty_blocks_.reserve(64);
}

void BlockMinimum::rescan_block(std::uint32_t b) {
  const std::uint32_t first = b * BLOCK;
  const auto last = static_cast<std::uint32_t>(std::min<std::size_t>(first + BLOCK, keys_.size()));
  std::uint32_t best = first;
  for (std::uint32_t i = first + 1; i < last; ++i) {
    if (keys_[i] < keys_[best]) best = i;
  }
  block_argmin_[b] = best;
  heap_.update(b, keys_[best]);
}

bool BlockMinimum::is_valid() const {
  if (!heap_.is_valid()) return false;
  for (std::uint32_t b = 0; b < block_argmin_.size(); ++b) {
    const std::uint32_t first = b * BLOCK;
    const auto last =
        static_cast<std::uint32_t>(std::min<std::size_t>(first + BLOCK, keys_.size()));
    const double minimum = *std::min_element(keys_.begin() + first, keys_.begin() + last);
    if (heap_.key(b) != minimum || keys_[block_argmin_[b]] != minimum) return false;
  }
  return true;
}

}  // namespace pebblepack::packing
