// Tests of IndexedHeap against a sorted reference (std::multiset of (key, item)) under thousands
// of random key changes both ways, with ties and infinite keys.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "pebblepack/core/random.h"
#include "pebblepack/packing/indexed_heap.h"

namespace {

using pebblepack::core::make_random_engine;
using pebblepack::core::RandomEngine;
using pebblepack::core::uniform01;
using pebblepack::core::uniform_index;
using pebblepack::packing::IndexedHeap;

constexpr double INF = std::numeric_limits<double>::infinity();

/// A key drawn so that ties and infinities are common: a few fixed values, +-infinity, or a
/// continuous value.
double random_key(RandomEngine& engine) {
  const double u = uniform01(engine);
  if (u < 0.05) return INF;
  if (u < 0.08) return -INF;
  if (u < 0.40) return static_cast<double>(uniform_index(engine, 8)) * 0.25;  // ties
  return 4.0 * uniform01(engine) - 1.0;
}

/// The reference: keys by item and the multiset of (key, item).
struct Reference {
  std::vector<double> keys;
  std::multiset<std::pair<double, std::uint32_t>> sorted;

  explicit Reference(const std::vector<double>& k) : keys(k) {
    for (std::uint32_t i = 0; i < k.size(); ++i) sorted.insert({k[i], i});
  }
  void update(std::uint32_t item, double key) {
    sorted.erase(sorted.find({keys[item], item}));
    keys[item] = key;
    sorted.insert({key, item});
  }
  double min_key() const { return sorted.begin()->first; }
};

void expect_agrees(const IndexedHeap& heap, const Reference& ref, bool check_all_keys) {
  ASSERT_EQ(heap.size(), ref.keys.size());
  ASSERT_TRUE(heap.is_valid());
  ASSERT_EQ(heap.top_key(), ref.min_key());
  // The top item may be any of the items tied at the minimum, but its key is the minimum.
  ASSERT_EQ(ref.keys[heap.top()], ref.min_key()) << "top item " << heap.top();
  ASSERT_EQ(heap.key(heap.top()), heap.top_key());
  if (check_all_keys) {
    for (std::uint32_t i = 0; i < ref.keys.size(); ++i) ASSERT_EQ(heap.key(i), ref.keys[i]) << i;
  }
}

TEST(IndexedHeap, EmptyAndSingleItem) {
  const IndexedHeap empty;
  EXPECT_EQ(empty.size(), 0u);
  EXPECT_TRUE(empty.is_valid());

  IndexedHeap one({3.5});
  EXPECT_EQ(one.size(), 1u);
  EXPECT_EQ(one.top(), 0u);
  EXPECT_EQ(one.top_key(), 3.5);
  one.update(0, -INF);
  EXPECT_EQ(one.top_key(), -INF);
  one.update(0, INF);
  EXPECT_EQ(one.key(0), INF);
  EXPECT_TRUE(one.is_valid());
}

TEST(IndexedHeap, BuildFromKeysGivesTheMinimum) {
  RandomEngine engine = make_random_engine(1);
  for (const std::size_t n : {2u, 3u, 4u, 5u, 6u, 16u, 17u, 21u, 100u, 1001u}) {
    std::vector<double> keys(n);
    for (double& k : keys) k = random_key(engine);
    const IndexedHeap heap(keys);
    const Reference ref(keys);
    expect_agrees(heap, ref, true);
  }
}

TEST(IndexedHeap, AllEqualKeys) {
  IndexedHeap heap(std::vector<double>(50, 1.0));
  EXPECT_TRUE(heap.is_valid());
  EXPECT_EQ(heap.top_key(), 1.0);
  heap.update(37, 1.0);  // unchanged key
  EXPECT_TRUE(heap.is_valid());
  heap.update(37, 0.5);
  EXPECT_EQ(heap.top(), 37u);
  heap.update(37, 1.0);
  EXPECT_EQ(heap.top_key(), 1.0);
  EXPECT_TRUE(heap.is_valid());
}

TEST(IndexedHeap, RandomUpdatesBothWaysMatchTheSortedReference) {
  RandomEngine engine = make_random_engine(2);
  for (const std::size_t n : {7u, 64u, 1000u}) {
    std::vector<double> keys(n);
    for (double& k : keys) k = random_key(engine);
    IndexedHeap heap(keys);
    Reference ref(keys);
    int increases = 0;
    int decreases = 0;
    for (int op = 0; op < 10'000; ++op) {
      std::uint32_t item;
      double key;
      const double u = uniform01(engine);
      if (u < 0.3) {
        // The top item, as the engine does most: usually moves down.
        item = heap.top();
        key = random_key(engine);
      } else if (u < 0.4) {
        // Tie with the current minimum.
        item = static_cast<std::uint32_t>(uniform_index(engine, n));
        key = heap.top_key();
      } else {
        item = static_cast<std::uint32_t>(uniform_index(engine, n));
        key = uniform01(engine) < 0.5 ? ref.keys[item] * 0.5 - 0.1 : random_key(engine);
      }
      if (key > ref.keys[item]) ++increases;
      if (key < ref.keys[item]) ++decreases;
      heap.update(item, key);
      ref.update(item, key);
      ASSERT_EQ(heap.key(item), key);
      expect_agrees(heap, ref, op % 1000 == 0);
      if (::testing::Test::HasFatalFailure()) return;
    }
    expect_agrees(heap, ref, true);
    EXPECT_GT(increases, 1000);
    EXPECT_GT(decreases, 1000);
  }
}

TEST(IndexedHeap, PoppingByRaisingTheTopToInfinityYieldsTheSortedKeys) {
  // Heap sort through the public interface: repeatedly read the top and raise it to +infinity.
  RandomEngine engine = make_random_engine(3);
  constexpr std::size_t N = 777;
  std::vector<double> keys(N);
  for (double& k : keys) {
    k = random_key(engine);
    if (k == INF) k = 1e300;  // keep +infinity for "popped"
  }
  IndexedHeap heap(keys);
  std::vector<double> popped;
  std::vector<int> seen(N, 0);
  for (std::size_t k = 0; k < N; ++k) {
    const std::uint32_t item = heap.top();
    ++seen[item];
    popped.push_back(heap.top_key());
    heap.update(item, INF);
    ASSERT_TRUE(heap.is_valid());
  }
  std::vector<double> sorted = keys;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(popped, sorted);
  for (std::size_t i = 0; i < N; ++i) EXPECT_EQ(seen[i], 1) << "item " << i;
  EXPECT_EQ(heap.top_key(), INF);
}

}  // namespace
