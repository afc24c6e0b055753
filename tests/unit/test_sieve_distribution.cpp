// Tests of psd::SieveDistribution: the closed-form number CDF and its inverse on hand-computed
// tables, samples whose volume-weighted distribution follows the table's linear interpolation,
// the mean volume, and validation of the table.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pebblepack/core/random.h"
#include "pebblepack/psd/sieve_distribution.h"
#include "pebblepack/psd/size_distribution.h"

namespace pebblepack::psd {
namespace {

using ::testing::HasSubstr;

constexpr double PI = 3.14159265358979323846;

/// Share of the sphere volume of `d` in spheres of diameter < `x`: the sample's mass passing.
double passing(const std::vector<double>& d, double x) {
  return 1.0 - volume_fraction_at_least(d, x);
}

TEST(SieveDistribution, TwoPointTableByHand) {
  // Mass uniform in d on [1, 2]: number density ~ 1 / d^3, number CDF (4/3)(1 - d^-2), inverse
  // d = (1 - 3p/4)^(-1/2); E[d^3] = 1 / integral(d^-3) = 8/3.
  const SieveDistribution x({1.0, 2.0}, {0.0, 1.0});
  EXPECT_NEAR(x.cdf(1.5), 4.0 / 3.0 * (1 - 1 / 2.25), 1e-15);
  EXPECT_NEAR(x.quantile(0.5), 1 / std::sqrt(0.625), 1e-15);
  EXPECT_NEAR(x.quantile(0.0), 1.0, 1e-15);
  EXPECT_NEAR(x.quantile(1.0), 2.0, 1e-15);
  EXPECT_NEAR(x.mean_volume(), PI / 6 * 8.0 / 3.0, 1e-14);
  EXPECT_NEAR(x.mass_passing(1.25), 0.25, 1e-15);
  EXPECT_EQ(x.mass_passing(0.5), 0.0);
  EXPECT_EQ(x.mass_passing(3.0), 1.0);
}

TEST(SieveDistribution, SamplesFollowTheTableByVolume) {
  // Points (1, 0), (2, 0.5), (3, 1): the mass passing at 1.5, 2, 2.5 is 0.25, 0.5, 0.75.
  // Number weights 0.5 * 3/8 and 0.5 * 5/72, so E[d^3] = 1 / (3/16 + 5/144) = 4.5; a stratified
  // sample misplaces at most about one sphere per point, a volume share of 27 / (N * 4.5).
  const SieveDistribution x({1.0, 2.0, 3.0}, {0.0, 0.5, 1.0});
  EXPECT_NEAR(x.mean_volume(), PI / 6 * 4.5, 1e-14);
  const std::size_t n = 100000;
  auto engine = core::make_random_engine(2);
  const auto d = x.sample(n, engine);
  ASSERT_EQ(d.size(), n);
  EXPECT_GE(*std::min_element(d.begin(), d.end()), 1.0);
  EXPECT_LE(*std::max_element(d.begin(), d.end()), 3.0);
  const double tolerance = 3 * 27 / (4.5 * static_cast<double>(n));
  for (double at : {1.2, 1.5, 2.0, 2.5, 2.9}) {
    EXPECT_NEAR(passing(d, at), x.mass_passing(at), tolerance) << at;
  }
  EXPECT_NEAR(passing(d, 1.5), 0.25, tolerance);
  EXPECT_NEAR(passing(d, 2.0), 0.5, tolerance);
  EXPECT_NEAR(passing(d, 2.5), 0.75, tolerance);
  double mean_cube = 0.0;
  for (double v : d) mean_cube += v * v * v;
  EXPECT_NEAR(mean_cube / static_cast<double>(n), 4.5, 1e-3 * 4.5);
}

TEST(SieveDistribution, FlatSegmentsHoldNoSpheres) {
  // Nothing between the sieves 2 and 3, nor above 4 (the table reaches 1 early).
  const SieveDistribution x({1.0, 2.0, 3.0, 4.0, 5.0}, {0.0, 0.5, 0.5, 1.0, 1.0});
  auto engine = core::make_random_engine(4);
  const auto d = x.sample(20000, engine);
  for (double v : d) {
    ASSERT_FALSE(v > 2.0 && v < 3.0) << v;
    ASSERT_LE(v, 4.0);
  }
  EXPECT_NEAR(passing(d, 2.5), 0.5, 1e-3);
  EXPECT_EQ(x.quantile(1.0), 4.0);
}

TEST(SieveDistribution, QuantileInvertsTheCdf) {
  const SieveDistribution x({0.25e-3, 0.355e-3, 0.5e-3, 0.63e-3}, {0.0, 0.1, 0.6, 1.0});
  for (double p = 0.0; p <= 1.0; p += 0.0125) {
    EXPECT_NEAR(x.cdf(x.quantile(p)), p, 1e-13) << p;
  }
}

TEST(SieveDistribution, SameSeedSameDiameters) {
  const SieveDistribution x({1.0, 2.0}, {0.0, 1.0});
  auto a = core::make_random_engine(8, 1);
  auto b = core::make_random_engine(8, 1);
  auto c = core::make_random_engine(9, 1);
  const auto first = x.sample(500, a);
  EXPECT_EQ(first, x.sample(500, b));
  EXPECT_NE(first, x.sample(500, c));
}

std::string error_of(const std::vector<double>& d, const std::vector<double>& f) {
  try {
    SieveDistribution x(d, f);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception";
  return "";
}

TEST(SieveDistribution, RejectsBadTables) {
  EXPECT_THAT(error_of({1.0}, {1.0}), HasSubstr("the table needs at least 2 points (got 1)"));
  EXPECT_THAT(error_of({1.0, 2.0}, {0.0}), HasSubstr("one entry per diameter"));
  EXPECT_THAT(error_of({1.0, 1.0}, {0.0, 1.0}),
              HasSubstr("point 2: diameters must increase strictly (got 1 after 1)"));
  EXPECT_THAT(error_of({0.0, 1.0}, {0.0, 1.0}),
              HasSubstr("point 1: diameter must be a finite number > 0 (got 0)"));
  EXPECT_THAT(error_of({1.0, 2.0, 3.0}, {0.0, 0.6, 0.5}),
              HasSubstr("point 3: fraction passing must not decrease (got 0.5 after 0.6)"));
  EXPECT_THAT(error_of({1.0, 2.0}, {0.0, 0.9}),
              HasSubstr("point 2: fraction passing must reach 1 at the last (largest) diameter"));
  EXPECT_THAT(error_of({1.0, 2.0}, {0.1, 1.0}),
              HasSubstr("point 1: fraction passing must be 0 at the first"));
  EXPECT_THAT(error_of({1.0, 2.0}, {0.0, 100.0}),
              HasSubstr("point 2: fraction passing must lie in [0, 1] (got 100)"));
  EXPECT_NO_THROW(SieveDistribution({1.0, 2.0}, {1e-12, 1.0 - 1e-12}));
}

}  // namespace
}  // namespace pebblepack::psd
