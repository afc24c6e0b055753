// Tests of the particle size distributions (psd/size_distribution.h): equal spheres, binary
// mixtures whose large-sphere volume share is the closest whole spheres allow (checked by brute
// force over the neighbouring counts), the volume-share helper and input validation.

#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pebblepack/psd/size_distribution.h"

namespace {

using pebblepack::psd::binary_diameters;
using pebblepack::psd::equal_diameters;
using pebblepack::psd::validate_diameters;
using pebblepack::psd::volume_fraction_at_least;

constexpr double NaN = std::numeric_limits<double>::quiet_NaN();
constexpr double INF = std::numeric_limits<double>::infinity();

/// Volume share of `large` large spheres among `count` spheres, computed directly.
double large_share(std::size_t large, std::size_t count, double d_large, double d_small) {
  const double vl = static_cast<double>(large) * d_large * d_large * d_large;
  const double vs = static_cast<double>(count - large) * d_small * d_small * d_small;
  return vl / (vl + vs);
}

std::size_t count_of(const std::vector<double>& diameters, double d) {
  std::size_t n = 0;
  for (double x : diameters) n += x == d ? 1 : 0;
  return n;
}

TEST(EqualDiameters, GivesCountCopiesOfTheDiameter) {
  const auto d = equal_diameters(17, 2.3e-3);
  ASSERT_EQ(d.size(), 17u);
  for (double x : d) EXPECT_EQ(x, 2.3e-3);
  EXPECT_EQ(equal_diameters(1, 5.0), std::vector<double>{5.0});
}

TEST(EqualDiameters, RejectsInvalidInput) {
  EXPECT_THROW(equal_diameters(0, 1.0), std::invalid_argument);
  for (const double bad : {0.0, -1.0, NaN, INF, -INF}) {
    EXPECT_THROW(equal_diameters(10, bad), std::invalid_argument) << bad;
  }
}

TEST(BinaryDiameters, LargeSpheresFirstThenSmall) {
  const auto d = binary_diameters(100, 3.0, 1.0, 0.7);
  ASSERT_EQ(d.size(), 100u);
  const std::size_t large = count_of(d, 3.0);
  EXPECT_EQ(large + count_of(d, 1.0), 100u);
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_EQ(d[i], i < large ? 3.0 : 1.0) << i;
}

TEST(BinaryDiameters, PaperMixtureAtPhiL07) {
  // Ratio 3, phi_L = 0.7, N = 2000: N_L / N = 0.7 / (0.3 * 27 + 0.7) = 0.0795..., so 159 large
  // spheres (share 0.69944) rather than 158 (0.69761) or 160 (0.70118).
  const auto d = binary_diameters(2000, 3.0, 1.0, 0.7);
  EXPECT_EQ(count_of(d, 3.0), 159u);
  EXPECT_NEAR(volume_fraction_at_least(d, 3.0), large_share(159, 2000, 3.0, 1.0), 1e-15);
}

TEST(BinaryDiameters, EndpointsOfTheVolumeShare) {
  EXPECT_EQ(count_of(binary_diameters(50, 3.0, 1.0, 0.0), 3.0), 0u);
  EXPECT_EQ(count_of(binary_diameters(50, 3.0, 1.0, 1.0), 3.0), 50u);
  // Equal sizes: the share is the number fraction.
  EXPECT_EQ(count_of(binary_diameters(40, 1.0, 1.0, 0.25), 1.0), 40u);
  EXPECT_EQ(binary_diameters(40, 2.0, 2.0, 0.25).size(), 40u);
}

/// For every case, the realised share must be at least as close to phi_L as the share of one
/// large sphere more or one fewer (whole spheres: the header's promise).
void expect_closest_share(std::size_t count, double d_large, double d_small, double phi) {
  const auto d = binary_diameters(count, d_large, d_small, phi);
  ASSERT_EQ(d.size(), count);
  const std::size_t large = count_of(d, d_large);
  ASSERT_EQ(large + count_of(d, d_small), count);
  const double realised = large_share(large, count, d_large, d_small);
  EXPECT_NEAR(volume_fraction_at_least(d, d_large), realised, 1e-14);
  const double error = std::abs(realised - phi);
  for (const long delta : {-1L, 1L}) {
    const long other = static_cast<long>(large) + delta;
    if (other < 0 || other > static_cast<long>(count)) continue;
    const double other_error =
        std::abs(large_share(static_cast<std::size_t>(other), count, d_large, d_small) - phi);
    EXPECT_LE(error, other_error + 1e-15)
        << "N = " << count << ", d_L = " << d_large << ", d_S = " << d_small << ", phi_L = " << phi
        << ": N_L = " << large << " gives share " << realised << " but N_L = " << other << " gives "
        << large_share(static_cast<std::size_t>(other), count, d_large, d_small);
  }
}

TEST(BinaryDiameters, ShareIsTheClosestWholeSpheresAllowAtThePapersRatios) {
  // The paper's ratios 5/3, 3 and 7 at phi_L = 0.7, and a few other shares, over many counts.
  for (const double ratio : {5.0 / 3.0, 3.0, 7.0}) {
    for (const double phi : {0.3, 0.5, 0.7, 0.8}) {
      for (std::size_t count = 500; count <= 3000; count += 1) {
        expect_closest_share(count, ratio, 1.0, phi);
        if (::testing::Test::HasFailure()) return;  // one counter-example is enough
      }
    }
  }
}

TEST(BinaryDiameters, ShareIsTheClosestWholeSpheresAllowInSpecificCases) {
  // N = 1012, ratio 3, phi_L = 0.7: exact N_L = 7 N / 88 = 80.5; 80 large spheres give share
  // 0.698577 (off by 1.42e-3), 81 give 0.701411 (off by 1.41e-3), so 81 is the closest.
  expect_closest_share(1012, 3.0, 1.0, 0.7);
  // N = 110, ratio 3, phi_L = 0.1: exact N_L = 0.45; no large sphere gives share 0 (off by 0.1),
  // one gives 0.1985 (off by 0.0985).
  expect_closest_share(110, 3.0, 1.0, 0.1);
}

TEST(BinaryDiameters, RejectsInvalidInput) {
  EXPECT_THROW(binary_diameters(0, 3.0, 1.0, 0.5), std::invalid_argument);
  for (const double bad : {0.0, -3.0, NaN, INF}) {
    EXPECT_THROW(binary_diameters(10, bad, 1.0, 0.5), std::invalid_argument) << bad;
    EXPECT_THROW(binary_diameters(10, 3.0, bad, 0.5), std::invalid_argument) << bad;
  }
  for (const double bad : {-0.01, 1.01, NaN, INF, -INF}) {
    try {
      binary_diameters(10, 3.0, 1.0, bad);
      ADD_FAILURE() << "no exception for phi_L = " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("volume fraction"), std::string::npos) << e.what();
    }
  }
}

TEST(VolumeFractionAtLeast, MatchesDirectSums) {
  const std::vector<double> d{1.0, 2.0, 3.0, 2.0, 0.5};
  const double total = 1.0 + 8.0 + 27.0 + 8.0 + 0.125;
  EXPECT_NEAR(volume_fraction_at_least(d, 2.0), (8.0 + 27.0 + 8.0) / total, 1e-15);
  EXPECT_NEAR(volume_fraction_at_least(d, 3.0), 27.0 / total, 1e-15);
  EXPECT_NEAR(volume_fraction_at_least(d, 0.1), 1.0, 1e-15);
  EXPECT_EQ(volume_fraction_at_least(d, 4.0), 0.0);
  EXPECT_EQ(volume_fraction_at_least({}, 1.0), 0.0);
}

TEST(ValidateDiameters, AcceptsPositiveFiniteLists) {
  EXPECT_NO_THROW(validate_diameters({1.0}, "test"));
  EXPECT_NO_THROW(validate_diameters({1e-9, 3.0, 1e9}, "test"));
}

TEST(ValidateDiameters, RejectsEmptyAndBadEntriesNamingSourceAndPosition) {
  try {
    validate_diameters({}, "sizes.csv");
    ADD_FAILURE() << "no exception for an empty list";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sizes.csv"), std::string::npos) << e.what();
  }
  for (const double bad : {0.0, -2.0, NaN, INF}) {
    try {
      validate_diameters({1.0, 1.0, bad, 1.0}, "sizes.csv");
      ADD_FAILURE() << "no exception for " << bad;
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("sizes.csv"), std::string::npos) << message;
      EXPECT_NE(message.find("diameter 3"), std::string::npos) << message;  // 1-based position
    }
  }
}

}  // namespace
