#include "pebblepack/analysis/sections.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "pebblepack/core/random.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/geometry/periodic_box.h"

namespace pebblepack::analysis {
namespace {

using core::Vec3;

TEST(CrossSection, CircleRadiiFollowTheClosedForm) {
  const geometry::Box box(Vec3{10.0, 10.0, 10.0});
  const Spheres s{{Vec3{1.0, 2.0, 5.0}, Vec3{3.0, 4.0, 5.3}, Vec3{6.0, 6.0, 4.2}},
                  {0.5, 1.0, 0.9}};
  const std::vector<SectionCircle> c = cross_section(s, box, 5.0);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].sphere, 0u);
  EXPECT_DOUBLE_EQ(c[0].radius, 0.5);
  EXPECT_DOUBLE_EQ(c[0].x, 1.0);
  EXPECT_DOUBLE_EQ(c[0].y, 2.0);
  EXPECT_NEAR(c[1].radius, std::sqrt(1.0 - 0.09), 1e-15);
  EXPECT_NEAR(c[2].radius, std::sqrt(0.81 - 0.64), 1e-14);
}

TEST(CrossSection, TangentSphereIsLeftOut) {
  const geometry::Box box(Vec3{4.0, 4.0, 4.0});
  // z - height = +-r exactly in binary floating point.
  const Spheres s{{Vec3{1.0, 1.0, 2.5}, Vec3{2.0, 2.0, 1.5}, Vec3{3.0, 3.0, 2.25}},
                  {0.5, 0.5, 0.5}};
  const std::vector<SectionCircle> c = cross_section(s, box, 2.0);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].sphere, 2u);
}

TEST(CrossSection, MembershipMatchesBruteForce) {
  core::RandomEngine engine(7);
  const geometry::Cylinder cylinder(3.0, 5.0);
  Spheres s;
  for (int i = 0; i < 2000; ++i) {
    s.centres.push_back(cylinder.sample_interior(engine, 0.0));
    s.radii.push_back(0.05 + 0.3 * core::uniform01(engine));
  }
  for (double h : {0.0, 1.3, 2.5, 4.99}) {
    const std::vector<SectionCircle> c = cross_section(s, cylinder, h);
    std::vector<std::uint32_t> expected;
    for (std::uint32_t i = 0; i < s.centres.size(); ++i) {
      if (std::abs(s.centres[i].z - h) < s.radii[i]) expected.push_back(i);
    }
    ASSERT_EQ(c.size(), expected.size());
    for (std::size_t k = 0; k < c.size(); ++k) {
      EXPECT_EQ(c[k].sphere, expected[k]);
      const double dz = s.centres[c[k].sphere].z - h;
      const double r = s.radii[c[k].sphere];
      EXPECT_NEAR(c[k].radius * c[k].radius + dz * dz, r * r, 1e-12);
      EXPECT_EQ(c[k].x, s.centres[c[k].sphere].x);
    }
  }
}

TEST(CrossSection, PeriodicZTakesEveryImage) {
  const geometry::PeriodicBox box(Vec3{2.0, 2.0, 1.0});
  // A sphere near the top cuts a plane near the bottom through its image; a sphere larger than
  // half the period cuts the plane twice; centres beyond one period are wrapped.
  const Spheres s{{Vec3{0.5, 0.5, 0.95}, Vec3{1.5, 1.5, 0.5}, Vec3{2.5, -0.5, 3.95}},
                  {0.1, 0.7, 0.1}};
  const std::vector<SectionCircle> c = cross_section(s, box, 0.02);
  // Brute force over images k = -3..3.
  std::vector<std::pair<std::uint32_t, double>> expected;
  for (std::uint32_t i = 0; i < 3; ++i) {
    const double z = s.centres[i].z - std::floor(s.centres[i].z);
    for (int k = -3; k <= 3; ++k) {
      const double dz = z + k - 0.02;
      if (std::abs(dz) < s.radii[i]) {
        expected.emplace_back(i, std::sqrt(s.radii[i] * s.radii[i] - dz * dz));
      }
    }
  }
  ASSERT_EQ(expected.size(), 4u);  // sphere 0 once, sphere 1 twice, sphere 2 once
  ASSERT_EQ(c.size(), expected.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    EXPECT_EQ(c[k].sphere, expected[k].first);
    EXPECT_NEAR(c[k].radius, expected[k].second, 1e-12);
  }
  EXPECT_NEAR(c[3].x, 0.5, 1e-15);  // 2.5 wrapped into [0, 2)
  EXPECT_NEAR(c[3].y, 1.5, 1e-15);  // -0.5 wrapped
}

TEST(CrossSection, RejectsBadInput) {
  const geometry::Box box(Vec3{1.0, 1.0, 1.0});
  EXPECT_THROW(cross_section(Spheres{{Vec3{0.5, 0.5, 0.5}}, {}}, box, 0.5),
               std::invalid_argument);
  EXPECT_THROW(cross_section(Spheres{}, box, std::nan("")), std::invalid_argument);
  EXPECT_THROW(cross_section(Spheres{{Vec3{0.5, 0.5, 0.5}}, {-0.1}}, box, 0.5),
               std::invalid_argument);
}

}  // namespace
}  // namespace pebblepack::analysis
