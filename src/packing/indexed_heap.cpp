#include "pebblepack/packing/indexed_heap.h"

#include <stdexcept>

namespace pebblepack::packing {

IndexedHeap::IndexedHeap(const std::vector<double>& keys) {
  if (keys.size() >= 0xffffffffu) {
    throw std::invalid_argument("IndexedHeap: at most 2^32 - 2 items");
  }
  const auto n = static_cast<std::uint32_t>(keys.size());
  nodes_.resize(n);
  position_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) place(i, Node{keys[i], i});
  // Floyd's bottom-up construction.
  if (n > 1) {
    for (std::uint32_t at = (n - 2) / ARITY + 1; at-- > 0;) sift_down(at);
  }
}

bool IndexedHeap::is_valid() const {
  const auto n = static_cast<std::uint32_t>(nodes_.size());
  for (std::uint32_t at = 0; at < n; ++at) {
    if (position_[nodes_[at].item] != at) return false;
    if (at > 0 && nodes_[at].key < nodes_[(at - 1) / ARITY].key) return false;
  }
  return true;
}

}  // namespace pebblepack::packing
