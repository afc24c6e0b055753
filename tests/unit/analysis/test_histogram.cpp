#include "pebblepack/analysis/histogram.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace pebblepack::analysis {
namespace {

TEST(Histogram, CountsEveryMaskedValueOnceAndItsDensityIntegratesToOne) {
  const std::vector<double> values = {0.05, 0.15, 0.15, 0.95, 0.5, 0.55};
  const std::vector<std::uint8_t> mask = {1, 1, 1, 1, 0, 1};
  const Histogram h = histogram(values, mask, 0.0, 1.0, 0.1);
  ASSERT_EQ(h.lower.size(), 10u);
  EXPECT_EQ(h.count[0], 1u);
  EXPECT_EQ(h.count[1], 2u);
  EXPECT_EQ(h.count[5], 1u);  // 0.55; the masked 0.5 is left out
  EXPECT_EQ(h.count[9], 1u);
  double integral = 0.0;
  std::size_t total = 0;
  for (std::size_t b = 0; b < h.lower.size(); ++b) {
    integral += h.probability_density[b] * (h.upper[b] - h.lower[b]);
    total += h.count[b];
  }
  EXPECT_EQ(total, 5u);
  EXPECT_NEAR(integral, 1.0, 1e-12);
}

TEST(Histogram, GrowsToHoldTheLargestValueAndClampsSmallOnes) {
  const Histogram h = histogram({-1.0, 2.25}, {}, 0.0, 1.0, 0.5);
  ASSERT_EQ(h.lower.size(), 5u);  // up to 2.5
  EXPECT_EQ(h.count.front(), 1u);
  EXPECT_EQ(h.count.back(), 1u);
  EXPECT_DOUBLE_EQ(h.upper.back(), 2.5);
}

TEST(Histogram, RejectsBadBins) {
  EXPECT_THROW(histogram({}, {}, 0.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(histogram({}, {}, 1.0, 1.0, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace pebblepack::analysis
