#include "pebblepack/packing/block_minimum.h"

#include <algorithm>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
#if defined(__SSE2__)
  static_assert(BLOCK == 16, "the SSE2 scan below is written for blocks of 16 keys");
  if (last - first == BLOCK) {
    // Branch-free: the minimum by a tree of minpd, then the lowest item holding it from one
    // equality mask (keys are never NaN, so minpd is an exact minimum). Same item as the
    // scalar scan below; about half its instructions and none of its mispredicted branches.
    const double* k = keys_.data() + first;
    __m128d v[8];
    for (int p = 0; p < 8; ++p) v[p] = _mm_loadu_pd(k + 2 * p);
    __m128d m = _mm_min_pd(_mm_min_pd(_mm_min_pd(v[0], v[1]), _mm_min_pd(v[2], v[3])),
                           _mm_min_pd(_mm_min_pd(v[4], v[5]), _mm_min_pd(v[6], v[7])));
    m = _mm_min_pd(m, _mm_unpackhi_pd(m, m));
    m = _mm_unpacklo_pd(m, m);
    unsigned mask = 0;
    for (int p = 0; p < 8; ++p) {
      mask |= static_cast<unsigned>(_mm_movemask_pd(_mm_cmpeq_pd(v[p], m))) << (2 * p);
    }
    best = first + static_cast<std::uint32_t>(__builtin_ctz(mask));
    block_argmin_[b] = best;
    heap_.update(b, keys_[best]);
    return;
  }
#endif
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
