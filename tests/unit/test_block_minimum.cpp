// Tests of BlockMinimum against a brute-force minimum under random key changes both ways,
// including ties, infinities and partial last blocks.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "pebblepack/core/random.h"
#include "pebblepack/packing/block_minimum.h"

namespace {

using pebblepack::core::make_random_engine;
using pebblepack::core::RandomEngine;
using pebblepack::core::uniform01;
using pebblepack::core::uniform_index;
using pebblepack::packing::BlockMinimum;

void expect_matches(const BlockMinimum& minimum, const std::vector<double>& keys) {
  const auto smallest = std::min_element(keys.begin(), keys.end());
  ASSERT_EQ(minimum.top_key(), *smallest);
  ASSERT_EQ(keys[minimum.top()], *smallest);
  ASSERT_TRUE(minimum.is_valid());
}

TEST(BlockMinimum, TracksTheSmallestKeyUnderRandomChanges) {
  for (const std::size_t n : {1u, 31u, 32u, 33u, 100u, 1000u}) {
    RandomEngine engine = make_random_engine(11, n);
    std::vector<double> keys(n);
    for (double& k : keys) k = uniform01(engine);
    BlockMinimum minimum(keys);
    expect_matches(minimum, keys);
    for (int round = 0; round < 3000; ++round) {
      // A batch of changes as one iteration makes them: a few items, near in number.
      const std::uint64_t centre = uniform_index(engine, n);
      const std::uint64_t changes = 1 + uniform_index(engine, 6);
      for (std::uint64_t c = 0; c < changes; ++c) {
        const auto i = static_cast<std::uint32_t>(
            std::min<std::uint64_t>(n - 1, centre + uniform_index(engine, 40)));
        const double r = uniform01(engine);
        double key = r < 0.05   ? std::numeric_limits<double>::infinity()
                     : r < 0.15 ? keys[minimum.top()]  // a tie with the minimum
                     : r < 0.5  ? keys[i] * (0.5 + uniform01(engine))
                                : uniform01(engine);
        if (r > 0.9) key = keys[i] + 1.0;  // the minimum's item moving up, often
        keys[i] = key;
        minimum.set(i, key);
      }
      minimum.refresh();
      expect_matches(minimum, keys);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

TEST(BlockMinimum, RaisingTheMinimumHandsTheTopToTheNextItem) {
  BlockMinimum minimum({5.0, 1.0, 3.0, 2.0, 4.0});
  EXPECT_EQ(minimum.top(), 1u);
  minimum.set(1, 10.0);
  minimum.refresh();
  EXPECT_EQ(minimum.top(), 3u);
  EXPECT_EQ(minimum.top_key(), 2.0);
  minimum.set(4, 0.5);  // a new minimum takes effect without refresh
  EXPECT_EQ(minimum.top(), 4u);
  EXPECT_EQ(minimum.key(4), 0.5);
}

}  // namespace
