// Tests of the overlap verification (packing/overlap_check.h) against an O(N^2) brute force with
// minimum-image distances, on random sphere sets with planted overlaps (some only through the
// periodic boundary), and of boxes with walled axes.

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pebblepack/core/random.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/packing/overlap_check.h"

namespace {

using pebblepack::core::make_random_engine;
using pebblepack::core::RandomEngine;
using pebblepack::core::uniform01;
using pebblepack::core::Vec3;
using pebblepack::geometry::Box;
using pebblepack::geometry::PeriodicBox;
using pebblepack::packing::max_relative_overlap;
using pebblepack::packing::verify_no_overlap;

/// max over pairs of (r_I + r_J - d) / (r_I + r_J), 0 if none is positive; d by minimum image
/// over the 27 shifts along the periodic axes (centres inside the box).
double brute_force_overlap(const std::vector<Vec3>& c, const std::vector<double>& r,
                           const Vec3& edges, std::array<bool, 3> periodic) {
  double worst = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (std::size_t j = i + 1; j < c.size(); ++j) {
      double best2 = INFINITY;
      for (int kx = -1; kx <= 1; ++kx) {
        for (int ky = -1; ky <= 1; ++ky) {
          for (int kz = -1; kz <= 1; ++kz) {
            if ((kx != 0 && !periodic[0]) || (ky != 0 && !periodic[1]) ||
                (kz != 0 && !periodic[2])) {
              continue;
            }
            const Vec3 d{c[j].x - c[i].x + kx * edges.x, c[j].y - c[i].y + ky * edges.y,
                         c[j].z - c[i].z + kz * edges.z};
            best2 = std::min(best2, pebblepack::core::norm2(d));
          }
        }
      }
      const double contact = r[i] + r[j];
      worst = std::max(worst, (contact - std::sqrt(best2)) / contact);
    }
  }
  return worst;
}

/// Random non-overlapping spheres (random sequential addition, minimum image), radii in
/// [r_min, r_max].
void add_random_spheres(RandomEngine& engine, const Vec3& edges, std::size_t count, double r_min,
                        double r_max, std::vector<Vec3>& c, std::vector<double>& r) {
  const PeriodicBox box(edges);
  while (c.size() < count) {
    const Vec3 p{uniform01(engine) * edges.x, uniform01(engine) * edges.y,
                 uniform01(engine) * edges.z};
    const double radius = r_min + (r_max - r_min) * uniform01(engine);
    bool free = true;
    for (std::size_t k = 0; k < c.size() && free; ++k) {
      free = pebblepack::core::norm(box.minimum_image(c[k], p)) > radius + r[k];
    }
    if (free) {
      c.push_back(p);
      r.push_back(radius);
    }
  }
}

TEST(OverlapCheck, RandomOverlappingSetsMatchBruteForce) {
  // Free random placement: many overlaps of all sizes, periodic boxes cubic and not.
  RandomEngine engine = make_random_engine(31);
  for (const Vec3& edges : {Vec3{1.0, 1.0, 1.0}, Vec3{1.0, 1.3, 0.7}}) {
    const Box walled(edges, {false, false, false});
    const Box mixed(edges, {true, false, true});
    const PeriodicBox periodic(edges);
    for (int trial = 0; trial < 10; ++trial) {
      std::vector<Vec3> c;
      std::vector<double> r;
      for (int k = 0; k < 400; ++k) {
        c.push_back({uniform01(engine) * edges.x, uniform01(engine) * edges.y,
                     uniform01(engine) * edges.z});
        r.push_back(0.005 + 0.04 * uniform01(engine));
      }
      EXPECT_NEAR(max_relative_overlap(c, r, periodic),
                  brute_force_overlap(c, r, edges, {true, true, true}), 1e-12);
      EXPECT_NEAR(max_relative_overlap(c, r, mixed),
                  brute_force_overlap(c, r, edges, {true, false, true}), 1e-12);
      EXPECT_NEAR(max_relative_overlap(c, r, walled),
                  brute_force_overlap(c, r, edges, {false, false, false}), 1e-12);
    }
  }
}

TEST(OverlapCheck, PlantedOverlapsOfKnownSizeAreFoundExactly) {
  RandomEngine engine = make_random_engine(32);
  const Vec3 edges{1.0, 1.2, 0.8};
  const PeriodicBox box(edges);
  std::vector<Vec3> c;
  std::vector<double> r;
  add_random_spheres(engine, edges, 300, 0.01, 0.03, c, r);
  ASSERT_EQ(max_relative_overlap(c, r, box), 0.0);
  EXPECT_EQ(brute_force_overlap(c, r, edges, {true, true, true}), 0.0);

  // A planted pair far from the others, overlapping by 3 % of the contact distance inside the
  // box. Clear a space first.
  auto clear_around = [&](const Vec3& p, double reach) {
    for (std::size_t k = c.size(); k-- > 0;) {
      if (pebblepack::core::norm(box.minimum_image(c[k], p)) < reach) {
        c.erase(c.begin() + static_cast<long>(k));
        r.erase(r.begin() + static_cast<long>(k));
      }
    }
  };
  clear_around({0.5, 0.6, 0.4}, 0.2);
  c.push_back({0.45, 0.6, 0.4});
  r.push_back(0.04);
  c.push_back({0.45 + 0.97 * 0.07, 0.6, 0.4});
  r.push_back(0.03);
  EXPECT_NEAR(max_relative_overlap(c, r, box), 0.03, 1e-12);
  EXPECT_NEAR(brute_force_overlap(c, r, edges, {true, true, true}), 0.03, 1e-12);
}

/// Removes the spheres within 0.1 of `a` (minimum image) and adds spheres of radius 0.01 at a
/// and b, so that the planted pair is the only overlap near them.
void plant_pair(std::vector<Vec3>& c, std::vector<double>& r, const PeriodicBox& box, const Vec3& a,
                const Vec3& b) {
  for (std::size_t k = c.size(); k-- > 0;) {
    if (pebblepack::core::norm(box.minimum_image(c[k], a)) < 0.1) {
      c.erase(c.begin() + static_cast<long>(k));
      r.erase(r.begin() + static_cast<long>(k));
    }
  }
  c.push_back(a);
  r.push_back(0.01);
  c.push_back(b);
  r.push_back(0.01);
}

TEST(OverlapCheck, OverlapOnlyThroughThePeriodicBoundaryIsFound) {
  RandomEngine engine = make_random_engine(33);
  const Vec3 edges{1.0, 1.2, 0.8};
  const PeriodicBox box(edges);
  const Box walled(edges, {false, false, false});
  const Box only_y_periodic(edges, {false, true, false});
  std::vector<Vec3> c;
  std::vector<double> r;
  add_random_spheres(engine, edges, 200, 0.01, 0.02, c, r);
  // Remove spheres near the planted ones, then plant a pair across the y faces: centres at
  // y = 0.004 and y = 1.2 - 0.006, radii 0.01 each: separation 0.01 through the boundary,
  // relative overlap (0.02 - 0.01) / 0.02 = 0.5; inside the box they are 1.19 apart.
  const Vec3 a{0.3, 0.004, 0.3};
  const Vec3 b{0.3, 1.2 - 0.006, 0.3};
  plant_pair(c, r, box, a, b);
  EXPECT_NEAR(max_relative_overlap(c, r, box), 0.5, 1e-12);
  EXPECT_NEAR(max_relative_overlap(c, r, only_y_periodic), 0.5, 1e-12);
  EXPECT_EQ(max_relative_overlap(c, r, walled), 0.0);
  // A corner pair, overlapping only through all three boundaries at once: separation
  // sqrt(3) * 0.01 = 0.01732 against a contact distance of 0.02.
  const Vec3 lo{0.005, 0.005, 0.005};
  const Vec3 hi{1.0 - 0.005, 1.2 - 0.005, 0.8 - 0.005};
  plant_pair(c, r, box, lo, hi);
  const double corner = (0.02 - std::sqrt(3.0) * 0.01) / 0.02;
  EXPECT_NEAR(max_relative_overlap(c, r, box), std::max(0.5, corner), 1e-12);
  EXPECT_NEAR(brute_force_overlap(c, r, edges, {true, true, true}), 0.5, 1e-12);
  EXPECT_EQ(max_relative_overlap(c, r, walled), 0.0);
  // Without the y pair, the corner pair is the worst.
  c.erase(c.end() - 4, c.end() - 2);
  r.erase(r.end() - 4, r.end() - 2);
  EXPECT_NEAR(max_relative_overlap(c, r, box), corner, 1e-12);
  EXPECT_EQ(max_relative_overlap(c, r, only_y_periodic), 0.0);
}

TEST(OverlapCheck, TouchingSpheresDoNotOverlap) {
  const PeriodicBox box({1.0, 1.0, 1.0});
  const std::vector<Vec3> c{{0.25, 0.5, 0.5}, {0.75, 0.5, 0.5}};  // 0.5 apart both ways round
  EXPECT_EQ(max_relative_overlap(c, {0.1, 0.15}, box), 0.0);
  const std::vector<Vec3> touching{{0.25, 0.5, 0.5}, {0.5, 0.5, 0.5}};  // dyadic, so exact
  EXPECT_EQ(max_relative_overlap(touching, {0.1875, 0.0625}, box), 0.0);
}

TEST(OverlapCheck, FewerThanTwoSpheresAndMismatchedSizes) {
  const PeriodicBox box({1.0, 1.0, 1.0});
  EXPECT_EQ(max_relative_overlap({}, {}, box), 0.0);
  EXPECT_EQ(max_relative_overlap({{0.5, 0.5, 0.5}}, {0.2}, box), 0.0);
  EXPECT_THROW(max_relative_overlap({{0.5, 0.5, 0.5}, {0.1, 0.1, 0.1}}, {0.2}, box),
               std::invalid_argument);
}

TEST(VerifyNoOverlap, ReturnsTheOverlapAtOrBelowToleranceAndThrowsAbove) {
  const PeriodicBox box({1.0, 1.0, 1.0});
  // Two spheres of radius 0.05 whose separation through the x boundary falls short of contact by
  // a relative `excess`.
  auto pair_with_overlap = [](double excess) {
    const double d = 0.1 * (1.0 - excess);
    return std::vector<Vec3>{{0.5 * d, 0.5, 0.5}, {1.0 - 0.5 * d, 0.5, 0.5}};
  };
  const std::vector<double> radii{0.05, 0.05};

  const auto small = pair_with_overlap(3e-10);
  EXPECT_NEAR(verify_no_overlap(small, radii, box), 3e-10, 1e-14);
  EXPECT_NEAR(max_relative_overlap(small, radii, box), 3e-10, 1e-14);

  const auto large = pair_with_overlap(4e-9);
  try {
    verify_no_overlap(large, radii, box);
    ADD_FAILURE() << "no exception for an overlap of 4e-9 at the default tolerance 1e-9";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos) << e.what();
  }
  // An explicit tolerance.
  EXPECT_NEAR(verify_no_overlap(large, radii, box, 1e-8), 4e-9, 1e-14);
  const auto big = pair_with_overlap(0.2);
  EXPECT_THROW(verify_no_overlap(big, radii, box, 0.1), std::runtime_error);
  EXPECT_NEAR(verify_no_overlap(big, radii, box, 0.25), 0.2, 1e-12);
}

TEST(VerifyNoOverlap, RandomNonOverlappingSetsPass) {
  RandomEngine engine = make_random_engine(34);
  const Vec3 edges{1.0, 0.9, 1.1};
  const PeriodicBox box(edges);
  std::vector<Vec3> c;
  std::vector<double> r;
  add_random_spheres(engine, edges, 500, 0.005, 0.04, c, r);
  EXPECT_EQ(verify_no_overlap(c, r, box), 0.0);
  // Grow one sphere until it overlaps its nearest neighbour by 1 %: the check must fail.
  double nearest_gap = INFINITY;
  std::size_t nearest = 0;
  for (std::size_t k = 1; k < c.size(); ++k) {
    const double gap = pebblepack::core::norm(box.minimum_image(c[0], c[k])) - r[0] - r[k];
    if (gap < nearest_gap) {
      nearest_gap = gap;
      nearest = k;
    }
  }
  const double d = pebblepack::core::norm(box.minimum_image(c[0], c[nearest]));
  r[0] = d / 0.99 - r[nearest];  // contact = d / 0.99: relative overlap 0.01
  ASSERT_LT(r[0], 0.2);          // the check needs twice the largest radius < half an edge
  EXPECT_NEAR(max_relative_overlap(c, r, box), brute_force_overlap(c, r, edges, {true, true, true}),
              1e-12);
  EXPECT_GE(max_relative_overlap(c, r, box), 0.01 - 1e-12);
  EXPECT_THROW(verify_no_overlap(c, r, box), std::runtime_error);
}

}  // namespace
