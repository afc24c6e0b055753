#pragma once

// Checks shared by the container tests (test_containers.cpp, test_conical_cylinder.cpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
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

/// Wall points on grids fine enough that every wall point lies within `spacing` of one of them,
/// so the true distance d satisfies d <= min |p - q| <= d + spacing: the brute-force oracle of
/// signed_distance.
struct WallSamples {
  std::vector<core::Vec3> points;
  double spacing = 0.0;  // largest distance from any wall point to the nearest sample
};

/// The curved surface rho = r, z0 <= z <= z1 (flat when unrolled: grid distance bound exact).
inline void add_tube(WallSamples& w, double r, double z0, double z1, int n_angle, int n_z) {
  for (int i = 0; i < n_angle; ++i) {
    const double t = 2.0 * std::numbers::pi * i / n_angle;
    for (int j = 0; j <= n_z; ++j) {
      w.points.push_back({r * std::cos(t), r * std::sin(t), z0 + (z1 - z0) * j / n_z});
    }
  }
  w.spacing = std::max(w.spacing, 0.5 * std::hypot(2.0 * std::numbers::pi * r / n_angle, (z1 - z0) / n_z));
}

/// The flat ring r0 <= rho <= r1 at height z, as rings of n_angle points (a point at the
/// centre for r0 = 0): within half a ring step radially plus half an angle step along the arc.
inline void add_ring(WallSamples& w, double r0, double r1, double z, int n_angle, int n_r) {
  for (int i = 0; i <= n_r; ++i) {
    const double r = r0 + (r1 - r0) * i / n_r;
    for (int k = 0; k < (r > 0.0 ? n_angle : 1); ++k) {
      const double t = 2.0 * std::numbers::pi * k / n_angle;
      w.points.push_back({r * std::cos(t), r * std::sin(t), z});
    }
  }
  w.spacing = std::max(w.spacing, 0.5 * (r1 - r0) / n_r + std::numbers::pi * r1 / n_angle);
}

/// The sphere |x| = r on a latitude-longitude grid: half a latitude step along a meridian plus
inline double distance_to_samples(const WallSamples& w, const core::Vec3& p) {
  double best2 = std::numeric_limits<double>::infinity();
  for (const core::Vec3& q : w.points) best2 = std::min(best2, core::norm2(q - p));
  return std::sqrt(best2);
}

/// For random points around the container: |signed_distance| agrees with the sampled walls
/// within their spacing, its sign with `inside`, and the foot point p - d n lies on a wall.
inline void check_against_oracle(const geometry::Container& c, const WallSamples& walls,
                          const std::function<bool(const core::Vec3&)>& inside,
                                 const core::Aabb& query,
                          int count, std::uint64_t seed) {
  SCOPED_TRACE(c.shape());
  core::RandomEngine engine = core::make_random_engine(seed);
  int inside_count = 0;
  for (int k = 0; k < count; ++k) {
    core::Vec3 p;
    for (int a = 0; a < 3; ++a) {
      p[a] = query.lower[a] + core::uniform01(engine) * (query.upper[a] - query.lower[a]);
    }
    core::Vec3 n;
    const double d = c.signed_distance(p, &n);
    const double oracle = distance_to_samples(walls, p);
    SCOPED_TRACE(testing::Message() << "point (" << p.x << ", " << p.y << ", " << p.z << ")");
    EXPECT_EQ(d >= 0.0, inside(p));
    inside_count += inside(p) ? 1 : 0;
    EXPECT_LE(std::abs(d), oracle + 1e-12);
    EXPECT_GE(std::abs(d), oracle - walls.spacing - 1e-12);
    EXPECT_NEAR(core::norm(n), 1.0, 1e-12);
    const core::Vec3 foot = p - n * d;
    EXPECT_LE(distance_to_samples(walls, foot), walls.spacing + 1e-12);
    EXPECT_NEAR(c.signed_distance(foot, nullptr), 0.0, 1e-12);
  }
  // The query region must exercise both signs.
  EXPECT_GT(inside_count, count / 10);
  EXPECT_LT(inside_count, count - count / 10);
}

}  // namespace pebblepack::testing_support
