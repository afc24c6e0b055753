// Tests of psd::DiscreteDistribution: whole-sphere quotas for number and volume fractions
// (hand-computed cases and brute force over single moves), the binary mixture by size ratio,
// mean volumes and input validation.

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pebblepack/psd/discrete_distribution.h"
#include "pebblepack/psd/size_distribution.h"

namespace pebblepack::psd {
namespace {

using ::testing::HasSubstr;
using Counts = std::vector<std::size_t>;

constexpr double PI = 3.14159265358979323846;

/// Sum of squared errors of the realised volume fractions of `n` spheres of `d` against `phi`.
double volume_error(const Counts& n, const std::vector<double>& d, const std::vector<double>& phi) {
  double total = 0.0;
  for (std::size_t k = 0; k < n.size(); ++k) total += static_cast<double>(n[k]) * std::pow(d[k], 3);
  double e = 0.0;
  for (std::size_t k = 0; k < n.size(); ++k) {
    const double x = static_cast<double>(n[k]) * std::pow(d[k], 3) / total - phi[k];
    e += x * x;
  }
  return e;
}

std::string error_of(const std::vector<double>& d, const std::vector<double>& f,
                     FractionBasis basis = FractionBasis::volume) {
  try {
    DiscreteDistribution x(d, f, basis);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception";
  return "";
}

TEST(DiscreteDistribution, SortsClassesLargestFirstWithTheirFractions) {
  const DiscreteDistribution x({1.0, 3.0, 2.0}, {0.2, 0.5, 0.3}, FractionBasis::number);
  EXPECT_EQ(x.diameters(), (std::vector<double>{3.0, 2.0, 1.0}));
  EXPECT_EQ(x.fractions(), (std::vector<double>{0.5, 0.3, 0.2}));
  EXPECT_EQ(x.basis(), FractionBasis::number);
}

TEST(DiscreteDistribution, NumberQuotasByLargestRemainder) {
  // N = 7: exact quotas 3.5, 2.1, 1.4; floors 3, 2, 1 leave one sphere for the largest
  // remainder (0.5, the 3.0 class).
  const DiscreteDistribution x({3.0, 2.0, 1.0}, {0.5, 0.3, 0.2}, FractionBasis::number);
  EXPECT_EQ(x.counts(7), (Counts{4, 2, 1}));
  EXPECT_EQ(x.counts(10), (Counts{5, 3, 2}));
  // N = 4: exact 2, 1.2, 0.8: floors 2, 1, 0 and the remaining sphere to 0.8.
  EXPECT_EQ(x.counts(4), (Counts{2, 1, 1}));
  // A tie (1.5 and 1.5) goes to the larger diameter.
  EXPECT_EQ(DiscreteDistribution({1.0, 2.0}, {0.5, 0.5}, FractionBasis::number).counts(3),
            (Counts{2, 1}));
  EXPECT_EQ(x.sample(7), (std::vector<double>{3, 3, 3, 3, 2, 2, 1}));
}

TEST(DiscreteDistribution, TwoVolumeClassesAreTheBinaryMixture) {
  const DiscreteDistribution x({1.0, 3.0}, {0.3, 0.7}, FractionBasis::volume);
  // N_L = 0.7 N / (0.3 * 27 + 0.7): 80 of 1000 (share 0.70130), as binary_diameters.
  EXPECT_EQ(x.counts(1000), (Counts{80, 920}));
  for (std::size_t n = 2; n < 400; ++n) {
    EXPECT_EQ(x.counts(n)[0], binary_large_count(n, 3.0, 1.0, 0.7)) << n;
  }
  EXPECT_EQ(x.sample(1000), binary_diameters(1000, 3.0, 1.0, 0.7));
}

TEST(DiscreteDistribution, VolumeQuotasThatAreExact) {
  // d = 2, 1, 0.5 (volumes 8, 1, 1/8) holding 1/2, 1/4, 1/4 of the volume: numbers in the ratio
  // 1/16 : 1/4 : 2, so 37 spheres split exactly 1, 4, 32 (volumes 8, 4, 4).
  const DiscreteDistribution x({2.0, 1.0, 0.5}, {0.5, 0.25, 0.25}, FractionBasis::volume);
  EXPECT_EQ(x.counts(37), (Counts{1, 4, 32}));
  EXPECT_EQ(x.counts(74), (Counts{2, 8, 64}));
}

TEST(DiscreteDistribution, VolumeQuotasMinimiseTheVolumeFractionError) {
  // The same classes, N = 20 (by hand): largest remainder on the number quotas 0.54, 2.16,
  // 17.30 gives 1, 2, 17 (volume shares 0.660, 0.165, 0.175; squared error 0.0384); moving
  // small spheres to the middle class gives 1, 3, 16 (0.0229), then 1, 4, 15 (shares 0.577,
  // 0.288, 0.135; 0.0205), and 1, 5, 14 would be worse (0.0270): 1, 4, 15 it is, also the
  // best of all splits of 20.
  const std::vector<double> d{2.0, 1.0, 0.5};
  const std::vector<double> phi{0.5, 0.25, 0.25};
  const DiscreteDistribution x(d, phi, FractionBasis::volume);
  EXPECT_EQ(x.counts(20), (Counts{1, 4, 15}));
  double best = 1e300;
  for (std::size_t a = 0; a <= 20; ++a) {
    for (std::size_t b = 0; a + b <= 20; ++b) {
      if (a + b == 0) continue;
      best = std::min(best, volume_error({a, b, 20 - a - b}, d, phi));
    }
  }
  EXPECT_NEAR(volume_error(x.counts(20), d, phi), best, 1e-15);
}

TEST(DiscreteDistribution, NoSingleMoveImprovesTheVolumeQuotas) {
  const std::vector<double> d{4.0, 2.5, 1.5, 1.0};
  const std::vector<double> phi{0.4, 0.3, 0.2, 0.1};
  const DiscreteDistribution x(d, phi, FractionBasis::volume);
  for (std::size_t n = 4; n <= 300; n += 7) {
    const Counts c = x.counts(n);
    std::size_t sum = 0;
    for (std::size_t k : c) sum += k;
    ASSERT_EQ(sum, n);
    const double e = volume_error(c, d, phi);
    for (std::size_t from = 0; from < 4; ++from) {
      for (std::size_t to = 0; to < 4; ++to) {
        if (from == to || c[from] == 0) continue;
        Counts moved = c;
        --moved[from];
        ++moved[to];
        EXPECT_GE(volume_error(moved, d, phi), e * (1 - 1e-9)) << "N = " << n;
      }
    }
  }
}

TEST(DiscreteDistribution, ClassesOfFractionZeroGetNoSpheres) {
  const DiscreteDistribution v({3.0, 2.0, 1.0}, {0.6, 0.0, 0.4}, FractionBasis::volume);
  const DiscreteDistribution n({3.0, 2.0, 1.0}, {0.6, 0.0, 0.4}, FractionBasis::number);
  for (std::size_t count : {2u, 3u, 17u, 1000u}) {
    EXPECT_EQ(v.counts(count)[1], 0u) << count;
    EXPECT_EQ(n.counts(count)[1], 0u) << count;
  }
}

TEST(DiscreteDistribution, FractionsOfTheOtherBasisAndMeanVolume) {
  // Number fractions 1/2, 1/2 of d = 2, 1: volume shares 8/9, 1/9, mean volume pi/6 * 4.5.
  const DiscreteDistribution n({2.0, 1.0}, {0.5, 0.5}, FractionBasis::number);
  EXPECT_NEAR(n.volume_fractions()[0], 8.0 / 9.0, 1e-15);
  EXPECT_NEAR(n.volume_fractions()[1], 1.0 / 9.0, 1e-15);
  EXPECT_NEAR(n.mean_volume(), PI / 6 * 4.5, 1e-14);
  // The same mixture by volume gives the same numbers and the same mean volume.
  const DiscreteDistribution v({2.0, 1.0}, {8.0 / 9.0, 1.0 / 9.0}, FractionBasis::volume);
  EXPECT_NEAR(v.number_fractions()[0], 0.5, 1e-15);
  EXPECT_NEAR(v.mean_volume(), PI / 6 * 4.5, 1e-14);
}

TEST(BinaryBySizeRatio, IsTheBinaryMixtureOfThePaper) {
  const DiscreteDistribution x = binary_by_size_ratio(3e-3, 3.0, 0.7);
  EXPECT_EQ(x.diameters(), (std::vector<double>{3e-3, 1e-3}));
  EXPECT_NEAR(x.fractions()[0], 0.7, 1e-15);
  EXPECT_EQ(x.counts(2000), (Counts{159, 1841}));
  EXPECT_THAT([] { binary_by_size_ratio(3e-3, 1.0, 0.7); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("size ratio r_L / r_S must be a finite number > 1 (got 1)")));
  EXPECT_THROW(binary_by_size_ratio(-1.0, 3.0, 0.7), std::invalid_argument);
  EXPECT_THROW(binary_by_size_ratio(1.0, 3.0, 1.5), std::invalid_argument);
}

TEST(LargestRemainder, SumsToTheCount) {
  EXPECT_EQ(largest_remainder(10, {1.0 / 3, 1.0 / 3, 1.0 / 3}), (Counts{4, 3, 3}));
  EXPECT_EQ(largest_remainder(1, {0.2, 0.8}), (Counts{0, 1}));
}

TEST(DiscreteDistribution, RejectsBadInputNamingTheRule) {
  EXPECT_THAT(error_of({}, {}), HasSubstr("diameters must not be empty"));
  EXPECT_THAT(error_of({1.0, 2.0}, {1.0}), HasSubstr("fractions must have one entry per diameter"));
  EXPECT_THAT(error_of({1.0, -2.0}, {0.5, 0.5}),
              HasSubstr("diameters must be finite numbers > 0 (got [1, -2])"));
  EXPECT_THAT(error_of({1.0, 2.0}, {0.5, 0.4}), HasSubstr("fractions must sum to 1"));
  EXPECT_THAT(error_of({1.0, 2.0}, {1.2, -0.2}), HasSubstr("fractions must each lie in [0, 1]"));
  EXPECT_THAT(error_of({1.0, 2.0, 1.0}, {0.2, 0.4, 0.4}),
              HasSubstr("diameters must be distinct (got 1 twice"));
  EXPECT_THROW(DiscreteDistribution({1.0}, {1.0}, FractionBasis::number).counts(0),
               std::invalid_argument);
}

}  // namespace
}  // namespace pebblepack::psd
