// Tests of psd::summarise, volume_quantile and class_volume_fractions on small lists computed by
// hand.

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "pebblepack/psd/distribution_summary.h"

namespace pebblepack::psd {
namespace {

TEST(VolumeQuantile, EqualSpheresGiveTheirDiameter) {
  for (double x : {0.0, 0.1, 0.5, 0.9, 1.0}) {
    EXPECT_EQ(volume_quantile({2.0, 2.0, 2.0}, x), 2.0);
  }
}

TEST(VolumeQuantile, TwoSpheresByHand) {
  // Volumes 1 and 8 (V = 9): mass passing P_1 = 0.5/9 at d = 1, P_2 = (1 + 4)/9 at d = 2.
  // d10 = 1 + (0.1 - 1/18) / (1/2) = 1 + 0.8/9; d50 = 1 + (0.5 - 1/18) * 2 = 1 + 8/9; d90 = 2.
  const std::vector<double> d{2.0, 1.0};
  EXPECT_NEAR(volume_quantile(d, 0.1), 1.0 + 0.8 / 9.0, 1e-15);
  EXPECT_NEAR(volume_quantile(d, 0.5), 1.0 + 8.0 / 9.0, 1e-15);
  EXPECT_EQ(volume_quantile(d, 0.9), 2.0);
  EXPECT_EQ(volume_quantile(d, 0.01), 1.0);
}

TEST(Summarise, EightSmallAndOneLargeByHand) {
  // Eight spheres of 1 (volume 1 each) and one of 2 (volume 8), V = 16: P_i = (i - 1/2)/16 for
  // the small ones, P_9 = (8 + 4)/16 = 0.75 for the large one.
  // d10: between P_2 = 1.5/16 and P_3 = 2.5/16, both at d = 1, so 1.
  // d50: between P_8 = 7.5/16 (d = 1) and P_9 = 0.75 (d = 2): 1 + (0.5 - 0.46875) / 0.28125.
  // d90 >= P_9: 2. Mean (8 + 2) / 9.
  std::vector<double> d(8, 1.0);
  d.insert(d.begin() + 3, 2.0);
  const DistributionSummary s = summarise(d);
  EXPECT_EQ(s.count, 9u);
  EXPECT_EQ(s.min_diameter, 1.0);
  EXPECT_EQ(s.max_diameter, 2.0);
  EXPECT_NEAR(s.mean_diameter, 10.0 / 9.0, 1e-15);
  EXPECT_EQ(s.d10, 1.0);
  EXPECT_NEAR(s.d50, 1.0 + 0.03125 / 0.28125, 1e-15);
  EXPECT_EQ(s.d90, 2.0);
}

TEST(Summarise, ContinuousSpreadOfEqualVolumes) {
  // Many spheres at d = 1, 2, 3, 4 with equal total volume per diameter: d50 lies between 2 and 3.
  std::vector<double> d;
  for (int i = 0; i < 64 * 27; ++i) d.push_back(1.0);  // volume 1728
  for (int i = 0; i < 8 * 27; ++i) d.push_back(2.0);   // 1728
  for (int i = 0; i < 64; ++i) d.push_back(3.0);       // 1728
  for (int i = 0; i < 27; ++i) d.push_back(4.0);       // 1728
  const DistributionSummary s = summarise(d);
  EXPECT_EQ(s.d10, 1.0);
  // P at the last 2 is (1728 + 1720)/6912 = 0.4988..., at the first 3 (3456 + 13.5)/6912.
  EXPECT_GT(s.d50, 2.0);
  EXPECT_LT(s.d50, 3.0);
  EXPECT_EQ(s.d90, 4.0);
}

TEST(ClassVolumeFractions, AssignsEachDiameterToTheNearestClass) {
  EXPECT_EQ(class_volume_fractions({1.0, 1.0, 2.0}, {2.0, 1.0}), (std::vector<double>{0.8, 0.2}));
  // Slightly scaled diameters still find their classes.
  const auto f = class_volume_fractions({1.001, 1.001, 2.002}, {2.0, 1.0});
  EXPECT_NEAR(f[0], 0.8, 1e-12);
  EXPECT_NEAR(f[1], 0.2, 1e-12);
  EXPECT_EQ(class_volume_fractions({1.0}, {3.0, 2.0}), (std::vector<double>{0.0, 1.0}));
}

TEST(Summarise, RejectsEmptyOrBadLists) {
  EXPECT_THROW(summarise({}), std::invalid_argument);
  EXPECT_THROW(summarise({1.0, -1.0}), std::invalid_argument);
  EXPECT_THROW(volume_quantile({1.0}, 1.5), std::invalid_argument);
}

}  // namespace
}  // namespace pebblepack::psd
