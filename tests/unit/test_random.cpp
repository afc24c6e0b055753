// Tests of the project's random engine helpers (core/random.h): ranges, simple moments and
// frequency bounds, reproducibility by seed and independence by stream.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "pebblepack/core/random.h"

namespace {

using pebblepack::core::make_random_engine;
using pebblepack::core::RandomEngine;
using pebblepack::core::uniform01;
using pebblepack::core::uniform_index;

TEST(Uniform01, StaysInHalfOpenUnitIntervalWithMeanAndVarianceOfUniform) {
  RandomEngine engine = make_random_engine(12345);
  constexpr int SAMPLES = 1'000'000;
  double sum = 0.0;
  double sum2 = 0.0;
  double lowest = 1.0;
  double highest = 0.0;
  int below_tenth = 0;
  for (int k = 0; k < SAMPLES; ++k) {
    const double u = uniform01(engine);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
    lowest = std::min(lowest, u);
    highest = std::max(highest, u);
    if (u < 0.1) ++below_tenth;
  }
  const double mean = sum / SAMPLES;
  const double variance = sum2 / SAMPLES - mean * mean;
  // Standard error of the mean is sqrt(1/12 / 1e6) ~ 2.9e-4; 2e-3 is ~7 sigma.
  EXPECT_NEAR(mean, 0.5, 2e-3);
  EXPECT_NEAR(variance, 1.0 / 12.0, 2e-3);
  // The sample covers the interval: extremes within 1e-4 of its ends.
  EXPECT_LT(lowest, 1e-4);
  EXPECT_GT(highest, 1.0 - 1e-4);
  // P(u < 0.1) = 0.1; binomial sigma = 300 counts.
  EXPECT_NEAR(below_tenth, 100'000, 2'000);
}

TEST(Uniform01, UsesTheTop53BitsOfOneEngineOutput) {
  // Oracle: the definition in the header's comment, applied to a copy of the engine.
  RandomEngine engine = make_random_engine(99);
  RandomEngine copy = engine;
  for (int k = 0; k < 1000; ++k) {
    const std::uint64_t raw = copy();
    const double expected = static_cast<double>(raw >> 11) / 9007199254740992.0;  // 2^53
    ASSERT_EQ(uniform01(engine), expected);
  }
}

TEST(UniformIndex, InRangeAndEveryValueEquallyFrequent) {
  RandomEngine engine = make_random_engine(2024);
  for (const std::uint64_t n : {std::uint64_t{2}, std::uint64_t{7}, std::uint64_t{10}}) {
    const int samples = 100'000 * static_cast<int>(n);
    std::vector<int> counts(n, 0);
    for (int k = 0; k < samples; ++k) {
      const std::uint64_t v = uniform_index(engine, n);
      ASSERT_LT(v, n);
      ++counts[v];
    }
    // Each count is binomial with mean 1e5 and sigma < 316; 2000 is > 6 sigma.
    for (std::uint64_t v = 0; v < n; ++v) {
      EXPECT_NEAR(counts[v], 100'000, 2'000) << "n = " << n << ", value " << v;
    }
  }
}

TEST(UniformIndex, SizeOneAlwaysGivesZero) {
  RandomEngine engine = make_random_engine(5);
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(uniform_index(engine, 1), 0u);
}

TEST(UniformIndex, UnbiasedForALargeRangeWhereModuloWouldBeBiased) {
  // n = 3 * 2^62: a plain `engine() % n` would give values below 2^62 with probability 1/2,
  // an unbiased draw with probability exactly 1/3.
  const std::uint64_t n = std::uint64_t{3} << 62;
  const std::uint64_t third = std::uint64_t{1} << 62;
  RandomEngine engine = make_random_engine(77);
  constexpr int SAMPLES = 300'000;
  int low = 0;
  for (int k = 0; k < SAMPLES; ++k) {
    const std::uint64_t v = uniform_index(engine, n);
    ASSERT_LT(v, n);
    if (v < third) ++low;
  }
  // Binomial sigma = sqrt(3e5 * 2/9) ~ 258 counts.
  EXPECT_NEAR(low, SAMPLES / 3, 2'000);
}

TEST(UniformIndex, LargestRangeStaysInRange) {
  const std::uint64_t n = std::numeric_limits<std::uint64_t>::max();
  RandomEngine engine = make_random_engine(8);
  for (int k = 0; k < 10'000; ++k) ASSERT_LT(uniform_index(engine, n), n);
}

TEST(RandomEngine, SameSeedAndStreamGiveTheSameSequence) {
  RandomEngine a = make_random_engine(42, 3);
  RandomEngine b = make_random_engine(42, 3);
  for (int k = 0; k < 10'000; ++k) ASSERT_EQ(a(), b());
  RandomEngine c = make_random_engine(42);
  RandomEngine d = make_random_engine(42);
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(uniform01(c), uniform01(d));
    ASSERT_EQ(uniform_index(c, 1000), uniform_index(d, 1000));
  }
}

TEST(RandomEngine, DifferentStreamOrSeedGivesADifferentSequence) {
  RandomEngine base = make_random_engine(42, 0);
  RandomEngine other_stream = make_random_engine(42, 1);
  RandomEngine other_seed = make_random_engine(43, 0);
  int same_stream_matches = 0;
  int same_seed_matches = 0;
  for (int k = 0; k < 1000; ++k) {
    const std::uint64_t v = base();
    if (v == other_stream()) ++same_stream_matches;
    if (v == other_seed()) ++same_seed_matches;
  }
  // Two independent 64-bit sequences agree at a position with probability 2^-64.
  EXPECT_EQ(same_stream_matches, 0);
  EXPECT_EQ(same_seed_matches, 0);
}

TEST(RandomEngine, DefaultStreamIsStreamZero) {
  RandomEngine a = make_random_engine(11);
  RandomEngine b = make_random_engine(11, 0);
  for (int k = 0; k < 100; ++k) ASSERT_EQ(a(), b());
}

}  // namespace
