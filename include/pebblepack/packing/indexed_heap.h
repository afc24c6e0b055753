#pragma once

#include <cassert>
#include <cstdint>
#include <vector>

namespace pebblepack::packing {

/// A 4-ary min-heap over the items 0 .. N-1, each with a key that may move both ways in
/// O(log N) (docs/design.md §5). Nodes hold a copy of the key beside the item so a sift reads
/// one cache line per level.
class IndexedHeap {
 public:
  /// A heap holding item i with key keys[i] for every i, built in O(N).
  explicit IndexedHeap(const std::vector<double>& keys = {});

  /// Number of items.
  std::size_t size() const { return nodes_.size(); }
  /// Item with the smallest key (ties: whichever the heap holds on top). Requires size() > 0.
  std::uint32_t top() const { return nodes_[0].item; }
  /// The smallest key. Requires size() > 0.
  double top_key() const { return nodes_[0].key; }
  /// Current key of `item`.
  double key(std::uint32_t item) const { return nodes_[position_[item]].key; }

  /// Sets the key of `item` to `key`, restoring heap order.
  void update(std::uint32_t item, double key) {
    std::uint32_t at = position_[item];
    const double old = nodes_[at].key;
    nodes_[at].key = key;
    if (key < old) {
      sift_up(at);
    } else if (key > old) {
      sift_down(at);
    }
  }

  /// Whether every parent key is <= its children's and the position index is consistent
  /// (a test and debug check, O(N)).
  bool is_valid() const;

 private:
  struct Node {
    double key;
    std::uint32_t item;
  };
  static constexpr std::uint32_t ARITY = 4;

  void place(std::uint32_t at, const Node& node) {
    nodes_[at] = node;
    position_[node.item] = at;
  }
  void sift_up(std::uint32_t at) {
    const Node moving = nodes_[at];
    while (at > 0) {
      const std::uint32_t parent = (at - 1) / ARITY;
      if (!(moving.key < nodes_[parent].key)) break;
      place(at, nodes_[parent]);
      at = parent;
    }
    place(at, moving);
  }
  void sift_down(std::uint32_t at) {
    const Node moving = nodes_[at];
    const auto n = static_cast<std::uint32_t>(nodes_.size());
    for (;;) {
      const std::uint32_t first = at * ARITY + 1;
      if (first >= n) break;
      std::uint32_t best;
      if (first + ARITY <= n) {
        // Full family: a branch-free tournament over the four children.
        const Node* c = &nodes_[first];
        const std::uint32_t b01 = c[1].key < c[0].key ? 1u : 0u;
        const std::uint32_t b23 = c[3].key < c[2].key ? 3u : 2u;
        best = first + (c[b23].key < c[b01].key ? b23 : b01);
      } else {
        best = first;
        for (std::uint32_t c = first + 1; c < n; ++c) {
          if (nodes_[c].key < nodes_[best].key) best = c;
        }
      }
      if (!(nodes_[best].key < moving.key)) break;
      place(at, nodes_[best]);
      at = best;
    }
    place(at, moving);
  }

  std::vector<Node> nodes_;
  std::vector<std::uint32_t> position_;
};

}  // namespace pebblepack::packing
