// Tests of PeriodicBox: volume, wrapping into [0, L), minimum image against a brute-force search
// over periodic images, and rejection of invalid edges.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "pebblepack/core/random.h"
#include "pebblepack/geometry/periodic_box.h"

namespace {

using pebblepack::core::make_random_engine;
using pebblepack::core::RandomEngine;
using pebblepack::core::uniform01;
using pebblepack::core::Vec3;
using pebblepack::geometry::PeriodicBox;

constexpr double NaN = std::numeric_limits<double>::quiet_NaN();
constexpr double INF = std::numeric_limits<double>::infinity();

/// Checks that `wrapped` lies in [0, L) and differs from `point` by a whole number of periods
/// along every axis (to the rounding of |point|).
void expect_wrapped_image(const PeriodicBox& box, const Vec3& point, const Vec3& wrapped) {
  for (int a = 0; a < 3; ++a) {
    const double length = box.edges()[a];
    EXPECT_GE(wrapped[a], 0.0) << "axis " << a << ", point " << point[a];
    EXPECT_LT(wrapped[a], length) << "axis " << a << ", point " << point[a];
    const double periods = (point[a] - wrapped[a]) / length;
    const double tolerance = 1e-15 * std::max(1.0, std::abs(point[a]) / length) + 1e-15;
    EXPECT_NEAR(periods, std::round(periods), tolerance) << "axis " << a << ", point " << point[a];
  }
}

TEST(PeriodicBox, VolumeBoundingBoxAndShape) {
  const PeriodicBox box({2.0, 3.0, 0.5});
  EXPECT_DOUBLE_EQ(box.volume(), 3.0);
  EXPECT_EQ(box.shape(), "periodic_box");
  EXPECT_EQ(box.bounding_box().lower, (Vec3{0.0, 0.0, 0.0}));
  EXPECT_EQ(box.bounding_box().upper, (Vec3{2.0, 3.0, 0.5}));
  const auto axes = box.periodic_axes();
  EXPECT_TRUE(axes[0] && axes[1] && axes[2]);
  EXPECT_DOUBLE_EQ(PeriodicBox().volume(), 1.0);
  EXPECT_NEAR(PeriodicBox({0.1, 0.7, 13.0}).volume(), 0.91, 1e-15);
}

TEST(PeriodicBox, ScaledAndCloneKeepTheShape) {
  const PeriodicBox box({2.0, 3.0, 0.5});
  const auto scaled = box.scaled(1.5);
  EXPECT_NEAR(scaled->volume(), 3.0 * 1.5 * 1.5 * 1.5, 1e-14);
  EXPECT_EQ(scaled->bounding_box().upper, (Vec3{3.0, 4.5, 0.75}));
  const auto copy = box.clone();
  EXPECT_EQ(copy->shape(), "periodic_box");
  EXPECT_EQ(copy->bounding_box().upper, box.edges());
}

TEST(PeriodicBox, NoWalls) {
  const PeriodicBox box({2.0, 3.0, 0.5});
  Vec3 normal{1.0, 1.0, 1.0};
  EXPECT_EQ(box.signed_distance({0.1, 0.2, 0.3}, &normal), INF);
  EXPECT_EQ(box.signed_distance({-5.0, 9.0, 0.3}, nullptr), INF);
  const Vec3 centre{1.99, 0.01, 0.25};
  EXPECT_EQ(box.push_inside(centre, 0.4), centre);
}

TEST(PeriodicBox, SampleInteriorStaysInsideAndCoversTheBox) {
  const PeriodicBox box({2.0, 3.0, 0.5});
  RandomEngine engine = make_random_engine(3);
  Vec3 sum;
  constexpr int SAMPLES = 100'000;
  for (int k = 0; k < SAMPLES; ++k) {
    const Vec3 p = box.sample_interior(engine, 0.2);
    for (int a = 0; a < 3; ++a) {
      ASSERT_GE(p[a], 0.0);
      ASSERT_LT(p[a], box.edges()[a]);
    }
    sum += p;
  }
  // Mean of a uniform coordinate is L/2, standard error L / sqrt(12 * 1e5) ~ 9e-4 L.
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(sum[a] / SAMPLES, 0.5 * box.edges()[a], 5e-3 * box.edges()[a]);
}

TEST(PeriodicBox, WrapLeavesInteriorPointsUnchanged) {
  const PeriodicBox box({1.0, 2.5, 0.3});
  RandomEngine engine = make_random_engine(4);
  for (int k = 0; k < 1000; ++k) {
    const Vec3 p{uniform01(engine) * 1.0, uniform01(engine) * 2.5, uniform01(engine) * 0.3};
    ASSERT_EQ(box.wrap(p), p);
  }
  EXPECT_EQ(box.wrap({0.0, 0.0, 0.0}), (Vec3{0.0, 0.0, 0.0}));
  const Vec3 just_below{std::nextafter(1.0, 0.0), std::nextafter(2.5, 0.0),
                        std::nextafter(0.3, 0.0)};
  EXPECT_EQ(box.wrap(just_below), just_below);
}

TEST(PeriodicBox, WrapMapsRandomFarAndNegativePointsIntoTheBox) {
  const PeriodicBox box({1.0, 2.5, 0.3});
  RandomEngine engine = make_random_engine(5);
  for (int k = 0; k < 20'000; ++k) {
    // Points up to a thousand periods away on either side.
    const double reach = k < 10'000 ? 3.0 : 1000.0;
    const Vec3 p{(2.0 * uniform01(engine) - 1.0) * reach * 1.0,
                 (2.0 * uniform01(engine) - 1.0) * reach * 2.5,
                 (2.0 * uniform01(engine) - 1.0) * reach * 0.3};
    expect_wrapped_image(box, p, box.wrap(p));
  }
  for (const Vec3& p : {Vec3{1e9, -1e9, 7e8}, Vec3{-123456.789, 98765.4321, -0.3}}) {
    expect_wrapped_image(box, p, box.wrap(p));
  }
}

TEST(PeriodicBox, WrapEdgeCases) {
  const PeriodicBox box({1.0, 2.5, 0.3});
  // Exactly L maps to 0, as do whole multiples of L either side.
  EXPECT_EQ(box.wrap({1.0, 2.5, 0.3}), (Vec3{0.0, 0.0, 0.0}));
  EXPECT_EQ(box.wrap({-1.0, -2.5, 3.0}), (Vec3{0.0, 0.0, 0.0}));
  EXPECT_EQ(box.wrap({5.0, 5.0, 0.0}), (Vec3{0.0, 0.0, 0.0}));
  // Tiny negative coordinates: floor gives -1 and L - tiny rounds to L, which must not be kept.
  for (const double tiny : {-1e-20, -1e-17, -std::numeric_limits<double>::denorm_min(), -0.0}) {
    const Vec3 p{tiny, tiny, tiny};
    expect_wrapped_image(box, p, box.wrap(p));
  }
  // Just above L and just below 0.
  const Vec3 above{std::nextafter(1.0, 2.0), std::nextafter(2.5, 3.0), std::nextafter(0.3, 1.0)};
  expect_wrapped_image(box, above, box.wrap(above));
  const Vec3 below{-1e-12, -2.5e-12, -0.3e-12};
  const Vec3 w = box.wrap(below);
  expect_wrapped_image(box, below, w);
  EXPECT_NEAR(w.x, 1.0 - 1e-12, 1e-15);
  EXPECT_NEAR(w.y, 2.5 - 2.5e-12, 1e-15);
  EXPECT_NEAR(w.z, 0.3 - 0.3e-12, 1e-15);
  // An edge that is not a binary fraction.
  const PeriodicBox tenth({0.1, 0.1, 0.1});
  for (const double v : {0.3, 0.7, -0.3, 1e3 + 0.05, 0.1, -0.1}) {
    const Vec3 p{v, v, v};
    expect_wrapped_image(tenth, p, tenth.wrap(p));
  }
}

/// The image of b - a of smallest length, by trying the 27 shifts k in {-1, 0, 1}^3 (enough
/// for a and b inside the box).
Vec3 brute_force_minimum_image(const PeriodicBox& box, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  Vec3 best = d;
  double best2 = pebblepack::core::norm2(d);
  for (int kx = -1; kx <= 1; ++kx) {
    for (int ky = -1; ky <= 1; ++ky) {
      for (int kz = -1; kz <= 1; ++kz) {
        const Vec3 c{d.x + kx * box.edges().x, d.y + ky * box.edges().y, d.z + kz * box.edges().z};
        const double c2 = pebblepack::core::norm2(c);
        if (c2 < best2) {
          best2 = c2;
          best = c;
        }
      }
    }
  }
  return best;
}

TEST(PeriodicBox, MinimumImageMatchesBruteForceOverTheTwentySevenImages) {
  for (const Vec3& edges : {Vec3{1.0, 1.0, 1.0}, Vec3{1.0, 2.5, 0.3}, Vec3{7.0, 0.2, 3.3}}) {
    const PeriodicBox box(edges);
    RandomEngine engine = make_random_engine(6);
    for (int k = 0; k < 20'000; ++k) {
      const Vec3 a{uniform01(engine) * edges.x, uniform01(engine) * edges.y,
                   uniform01(engine) * edges.z};
      const Vec3 b{uniform01(engine) * edges.x, uniform01(engine) * edges.y,
                   uniform01(engine) * edges.z};
      const Vec3 got = box.minimum_image(a, b);
      const Vec3 expected = brute_force_minimum_image(box, a, b);
      for (int ax = 0; ax < 3; ++ax) {
        ASSERT_NEAR(got[ax], expected[ax], 1e-14 * edges[ax]) << "axis " << ax;
        ASSERT_LE(std::abs(got[ax]), 0.5 * edges[ax] * (1.0 + 1e-15));
      }
    }
  }
}

TEST(PeriodicBox, MinimumImageOfUnwrappedPointsIsAWholePeriodShiftOfTheDifference) {
  // Points several periods outside the box: per axis, the nearest image minimises |d + k L| over
  // integers k, searched here by brute force over a wide range.
  const PeriodicBox box({1.0, 2.5, 0.3});
  RandomEngine engine = make_random_engine(7);
  for (int k = 0; k < 5'000; ++k) {
    Vec3 a;
    Vec3 b;
    for (int ax = 0; ax < 3; ++ax) {
      a[ax] = (uniform01(engine) * 10.0 - 5.0) * box.edges()[ax];
      b[ax] = (uniform01(engine) * 10.0 - 5.0) * box.edges()[ax];
    }
    const Vec3 got = box.minimum_image(a, b);
    for (int ax = 0; ax < 3; ++ax) {
      const double length = box.edges()[ax];
      const double d = b[ax] - a[ax];
      double best = d;
      for (int s = -12; s <= 12; ++s) {
        if (std::abs(d + s * length) < std::abs(best)) best = d + s * length;
      }
      ASSERT_NEAR(got[ax], best, 1e-13 * length) << "axis " << ax;
    }
  }
}

TEST(PeriodicBox, MinimumImageIsAntisymmetric) {
  const PeriodicBox box({1.0, 2.5, 0.3});
  RandomEngine engine = make_random_engine(8);
  for (int k = 0; k < 1'000; ++k) {
    const Vec3 a{uniform01(engine), 2.5 * uniform01(engine), 0.3 * uniform01(engine)};
    const Vec3 b{uniform01(engine), 2.5 * uniform01(engine), 0.3 * uniform01(engine)};
    const Vec3 ab = box.minimum_image(a, b);
    const Vec3 ba = box.minimum_image(b, a);
    for (int ax = 0; ax < 3; ++ax) ASSERT_NEAR(ab[ax], -ba[ax], 1e-15 * box.edges()[ax]);
  }
}

/// The number after "got " in an exception message.
double value_in_message(const std::string& message) {
  const auto at = message.find("got ");
  if (at == std::string::npos) return NaN;
  return std::strtod(message.c_str() + at + 4, nullptr);
}

TEST(PeriodicBox, InvalidEdgesThrowNamingTheAxisAndTheValue) {
  struct Case {
    Vec3 edges;
    const char* axis;
    const char* value_text;
  };
  const Case cases[] = {
      {{0.0, 1.0, 1.0}, "Lx", "0"},   {{1.0, -2.5, 1.0}, "Ly", "-2.5"},
      {{1.0, 1.0, -7.0}, "Lz", "-7"}, {{NaN, 1.0, 1.0}, "Lx", "nan"},
      {{1.0, INF, 1.0}, "Ly", "inf"}, {{1.0, 1.0, -INF}, "Lz", "inf"},
  };
  for (const Case& c : cases) {
    try {
      const PeriodicBox box(c.edges);
      ADD_FAILURE() << "no exception for axis " << c.axis;
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("PeriodicBox"), std::string::npos) << message;
      EXPECT_NE(message.find(c.axis), std::string::npos) << message;
      EXPECT_NE(message.find(c.value_text), std::string::npos) << message;
    }
  }
}

TEST(PeriodicBox, InvalidEdgeMessageRecoversTheValue) {
  // The message must name the offending value, so reading the number after "got " gives it back.
  for (const double bad : {-2.5, -1e6, -3.25e-7, -1e-12}) {
    try {
      const PeriodicBox box({1.0, bad, 1.0});
      ADD_FAILURE() << "no exception for Ly = " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NEAR(value_in_message(e.what()), bad, 1e-6 * std::abs(bad))
          << "value " << bad << ", message: " << e.what();
    }
  }
}

}  // namespace
