// Atom types / size classes of a packing's spheres.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "pebblepack/grid/size_class.h"
#include "pebblepack/io/formats/sphere_types.h"

namespace pebblepack::io {
namespace {

TEST(SphereTypes, OnePerDistinctDiameterLargestFirst) {
  const SphereTypes t = sphere_types({0.5, 1.0, 0.5, 0.25, 1.0});
  EXPECT_TRUE(t.by_diameter);
  ASSERT_EQ(t.count(), 3);
  EXPECT_EQ(t.diameters, (std::vector<double>{2.0, 1.0, 0.5}));
  EXPECT_EQ(t.types, (std::vector<int>{2, 1, 2, 3, 1}));
  EXPECT_EQ(sphere_types({0.3, 0.3}).count(), 1);
}

TEST(SphereTypes, ManyDiametersMakeSizeClasses) {
  // 200 diameters spread over a factor 10: the classes of grid::size_class, numbered from 1 for
  // the largest, consecutive over the occupied classes.
  std::vector<double> radii;
  for (int i = 0; i < 200; ++i) radii.push_back(0.1 * std::pow(10.0, i / 199.0));
  const SphereTypes t = sphere_types(radii);
  EXPECT_FALSE(t.by_diameter);
  const double largest = radii.back();
  ASSERT_EQ(t.count(), 4);  // classes 0..3: (0.5, 1], (0.25, 0.5], (0.125, 0.25], (0.0625, 0.125]
  for (std::size_t i = 0; i < radii.size(); ++i) {
    EXPECT_EQ(t.types[i], grid::size_class(radii[i], largest) + 1) << i;
    EXPECT_LE(2.0 * radii[i], t.diameters[t.types[i] - 1]);
    EXPECT_GT(2.0 * radii[i], 0.5 * t.diameters[t.types[i] - 1] * (1.0 - 1e-12));
  }
}

TEST(SphereTypes, RejectsNonPositiveRadii) {
  EXPECT_THROW(sphere_types({1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(sphere_types({NAN}), std::invalid_argument);
}

}  // namespace
}  // namespace pebblepack::io
