#pragma once

// Checks shared by the container tests (test_containers.cpp, test_conical_cylinder.cpp).

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pebblepack/core/aabb.h"
#include "pebblepack/core/random.h"
#include "pebblepack/core/vec3.h"
#include "pebblepack/geometry/container.h"

namespace pebblepack::testing_support {

/// Whether a and b are the same double, bit for bit.
inline bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
inline bool same_bits(const core::Vec3& a, const core::Vec3& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

inline void expect_vec_near(const core::Vec3& actual, const core::Vec3& expected,
                            double tolerance) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

/// Checks the signed distance and the inward normal at one point.
inline void expect_distance(const geometry::Container& c, const core::Vec3& p, double distance,
                            const core::Vec3& normal) {
  SCOPED_TRACE(testing::Message() << c.shape() << " at (" << p.x << ", " << p.y << ", " << p.z
                                  << ")");
  core::Vec3 n;
  EXPECT_NEAR(c.signed_distance(p, &n), distance, 1e-14);
  expect_vec_near(n, normal, 1e-14);
  EXPECT_NEAR(c.signed_distance(p, nullptr), distance, 1e-14);
}

/// Calls `f`, expects std::invalid_argument whose message contains every one of `parts`.
inline void expect_invalid(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << parts.front() << "'";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    }
  }
}

/// A point uniform in `box` grown by `margin` on every side.
inline core::Vec3 random_point_in(const core::Aabb& box, core::RandomEngine& engine,
                                  double margin) {
  core::Vec3 p;
  for (int a = 0; a < 3; ++a) {
    const double lo = box.lower[a] - margin;
    const double hi = box.upper[a] + margin;
    p[a] = lo + core::uniform01(engine) * (hi - lo);
  }
  return p;
}

}  // namespace pebblepack::testing_support
