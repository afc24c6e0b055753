// Tests of the ConicalCylinder container (a cylinder on a conical discharge funnel): volume
// against the closed form, a body-of-revolution quadrature and a Monte Carlo estimate; signed
// distances and normals at hand-computed points and against a brute-force oracle (the minimum
// distance to densely sampled wall points); the inradius against its closed form and against
// sampling; push_inside (clearance exact in floating point, bit-for-bit identity when already
// clear, the move along the normal, the inset corners, nearest admissible point); uniform
// sampling with clearance (statistical checks at a fixed seed, reproducibility); scaling,
// cloning and rejection of bad parameters.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "pebblepack/core/random.h"
#include "pebblepack/geometry/conical_cylinder.h"
#include "pebblepack/geometry/container.h"

#include "container_checks.h"

namespace {

using pebblepack::core::Aabb;
using pebblepack::core::make_random_engine;
using pebblepack::core::norm;
using pebblepack::core::norm2;
using pebblepack::core::RandomEngine;
using pebblepack::core::uniform01;
using pebblepack::core::Vec3;
using pebblepack::geometry::ConicalCylinder;
using pebblepack::geometry::Container;

constexpr double PI = std::numbers::pi;
constexpr double INF = std::numeric_limits<double>::infinity();
constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

/// The angle whose sine is 3/5 and cosine 4/5 (to rounding): the cone of the hand-computed
/// points, where tan(alpha) = 3/4.
const double ALPHA_34 = std::atan2(3.0, 4.0);

// ---------------------------------------------------------------------------------------------
// Helpers

using namespace pebblepack::testing_support;

/// The hand-computed vessel: R = 2, H = 3, tan(alpha) = 3/4, r_o = 0.5, so h_c = 2, T = 5; the
/// cone's surface is the line rho = 0.5 + 0.75 z, at distance 0.6 z + 0.4 - 0.8 rho inside it.
ConicalCylinder reference_vessel() { return ConicalCylinder(2.0, 3.0, ALPHA_34, 0.5); }

/// The vessels the property tests run over, one for each wall that can bound the inradius.
std::vector<ConicalCylinder> all_vessels() {
  return {
      reference_vessel(),                        // the side binds: inradius R = 2
      ConicalCylinder(2.0, 1.0, ALPHA_34, 0.0),  // cone and lid bind; the cone has a tip
      ConicalCylinder(2.0, 1.0, 1.4, 1.9),       // a nearly flat funnel: lid and plate bind
      ConicalCylinder(0.5, 0.6, 0.3, 0.05),      // a steep, narrow funnel
      ConicalCylinder(1.0, 0.2, 0.6, 0.1),       // a short cylinder on a long funnel: cone, lid
  };
}

/// Closed form of the inradius: min(R, T / 2, (R cos(alpha) + H sin(alpha)) / (1 + sin(alpha))).
double closed_form_inradius(const ConicalCylinder& c) {
  const double s = std::sin(c.cone_half_angle());
  const double k = std::cos(c.cone_half_angle());
  return std::min(
      {c.radius(), 0.5 * c.total_height(), (c.radius() * k + c.height() * s) / (1.0 + s)});
}

/// The points of the vessel at least `clearance` from every wall: the body of revolution of
/// rho_c(z) = min(R - c, r_o + z tan(alpha) - c / cos(alpha)), z_start <= z <= T - c.
/// Its volume, its part below `z_split`, and its first moment in z, by Simpson's rule on the
/// pieces where rho_c is linear (exact there: pi rho^2 z is a cubic).
struct Moments {
  double volume = 0.0;
  double volume_below = 0.0;
  double z_moment = 0.0;
};

Moments admissible_moments(const ConicalCylinder& c, double clearance, double z_split) {
  const double tan_alpha = std::tan(c.cone_half_angle());
  const double cos_alpha = std::cos(c.cone_half_angle());
  const double shift = c.outlet_radius() - clearance / cos_alpha;
  auto rho = [&](double z) { return std::min(c.radius() - clearance, shift + z * tan_alpha); };
  const double z_start = std::max(clearance, -shift / tan_alpha);
  const double z_end = c.total_height() - clearance;
  const double z_knee = (c.radius() - clearance - shift) / tan_alpha;
  std::vector<double> knots{z_start, z_end};
  for (const double z : {z_knee, z_split}) {
    if (z > z_start && z < z_end) knots.push_back(z);
  }
  std::sort(knots.begin(), knots.end());
  Moments m;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    const double a = knots[i];
    const double b = knots[i + 1];
    const double mid = 0.5 * (a + b);
    auto area = [&](double z) { return PI * rho(z) * rho(z); };
    const double v = (b - a) / 6.0 * (area(a) + 4.0 * area(mid) + area(b));
    m.volume += v;
    if (b <= z_split) m.volume_below += v;
    m.z_moment += (b - a) / 6.0 * (area(a) * a + 4.0 * area(mid) * mid + area(b) * b);
  }
  return m;
}

// ---------------------------------------------------------------------------------------------
// Brute-force oracle: wall points on grids fine enough that every wall point lies within
// `spacing` of one of them, so the true distance d satisfies d <= min |p - q| <= d + spacing.

/// The cone's surface from radius r0 at z = 0 to r1 at z = h, parametrised by the angle and
/// the height (n_z + 1 circles of n_angle points): any surface point is within half a step
/// along its generatrix of a circle, and on that circle within half an angle step (an arc of at
/// most pi r1 / n_angle) of a sample.
void add_cone(WallSamples& w, double r0, double r1, double h, int n_angle, int n_z) {
  for (int j = 0; j <= n_z; ++j) {
    const double z = h * j / n_z;
    const double r = r0 + (r1 - r0) * j / n_z;
    for (int k = 0; k < (r > 0.0 ? n_angle : 1); ++k) {
      const double t = 2.0 * PI * k / n_angle;
      w.points.push_back({r * std::cos(t), r * std::sin(t), z});
    }
  }
  w.spacing = std::max(w.spacing, 0.5 * std::hypot(r1 - r0, h) / n_z + PI * r1 / n_angle);
}


/// The four walls of `c`, sampled.
WallSamples sample_walls(const ConicalCylinder& c, int n_angle, int n_z) {
  WallSamples walls;
  const double r = c.radius();
  const double ro = c.outlet_radius();
  add_cone(walls, ro, r, c.cone_height(), n_angle, n_z);
  add_tube(walls, r, c.cone_height(), c.total_height(), n_angle, n_z);
  if (ro > 0.0) add_ring(walls, 0.0, ro, 0.0, n_angle, std::max(1, int(n_z * ro / r)));
  add_ring(walls, 0.0, r, c.total_height(), n_angle, n_z);
  return walls;
}

/// Inside the vessel, written from its definition: rho <= R, 0 <= z <= T, and rho no more
/// than the cone's radius r_o + (R - r_o) z / h_c.
bool inside_vessel(const ConicalCylinder& c, const Vec3& p) {
  const double rho = std::hypot(p.x, p.y);
  return p.z >= 0.0 && p.z <= c.total_height() && rho <= c.radius() &&
         rho <= c.outlet_radius() + (c.radius() - c.outlet_radius()) * p.z / c.cone_height();
}

/// check_against_oracle over the vessel's bounding box grown by `margin`.
void check_against_oracle(const ConicalCylinder& c, const WallSamples& walls, double margin,
                          int count, std::uint64_t seed) {
  Aabb query = c.bounding_box();
  for (int a = 0; a < 3; ++a) {
    query.lower[a] -= margin;
    query.upper[a] += margin;
  }
  pebblepack::testing_support::check_against_oracle(
      c, walls, [&](const Vec3& p) { return inside_vessel(c, p); }, query, count, seed);
}

// ---------------------------------------------------------------------------------------------
// Shape, volume, bounding box

TEST(ConicalCylinderContainer, AccessorsShapeAndBoundingBox) {
  const ConicalCylinder c = reference_vessel();
  EXPECT_EQ(c.shape(), "conical_cylinder");
  EXPECT_EQ(c.periodic_axes(), (std::array{false, false, false}));
  EXPECT_FALSE(c.scales_with_packing());
  EXPECT_EQ(c.radius(), 2.0);
  EXPECT_EQ(c.height(), 3.0);
  EXPECT_EQ(c.cone_half_angle(), ALPHA_34);
  EXPECT_EQ(c.outlet_radius(), 0.5);
  EXPECT_NEAR(c.cone_height(), 2.0, 1e-15);  // (2 - 0.5) / (3 / 4)
  EXPECT_NEAR(c.total_height(), 5.0, 1e-15);
  EXPECT_EQ(c.bounding_box().lower, (Vec3{-2.0, -2.0, 0.0}));
  EXPECT_EQ(c.bounding_box().upper, (Vec3{2.0, 2.0, c.total_height()}));
  const ConicalCylinder steep(1.0, 2.0, PI / 6.0, 0.0);  // tan 30 degrees = 1 / sqrt(3)
  EXPECT_NEAR(steep.cone_height(), std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(steep.total_height(), 2.0 + std::sqrt(3.0), 1e-15);
}

TEST(ConicalCylinderContainer, VolumeMatchesTheClosedForm) {
  // pi R^2 H + pi h_c (R^2 + R r_o + r_o^2) / 3 = pi (12 + 2 * 5.25 / 3) = 15.5 pi.
  EXPECT_NEAR(reference_vessel().volume(), 15.5 * PI, 1e-13);
  // A cone with a tip, R = 1, h_c = sqrt(3): pi / sqrt(3) + pi * 2.
  EXPECT_NEAR(ConicalCylinder(1.0, 2.0, PI / 6.0, 0.0).volume(), PI / std::sqrt(3.0) + 2.0 * PI,
              1e-13);
  // Against the quadrature of the profile, which knows nothing of frusta.
  for (const ConicalCylinder& c : all_vessels()) {
    EXPECT_NEAR(c.volume(), admissible_moments(c, 0.0, 0.0).volume, 1e-12 * c.volume());
  }
}

TEST(ConicalCylinderContainer, VolumeMatchesAMonteCarloEstimate) {
  // 10^6 points uniform in the bounding box, counted inside by signed_distance >= 0. The
  // estimate V_box * hits / N has standard deviation V_box sqrt(p (1 - p) / N); within 5 of them.
  constexpr int COUNT = 1000000;
  for (const ConicalCylinder& c : {reference_vessel(), ConicalCylinder(2.0, 1.0, ALPHA_34, 0.0)}) {
    RandomEngine engine = make_random_engine(101);
    const Aabb box = c.bounding_box();
    const Vec3 e = box.extent();
    const double box_volume = e.x * e.y * e.z;
    int hits = 0;
    for (int k = 0; k < COUNT; ++k) {
      hits += c.signed_distance(random_point_in(box, engine, 0.0), nullptr) >= 0.0 ? 1 : 0;
    }
    const double p = double(hits) / COUNT;
    const double sigma = box_volume * std::sqrt(p * (1.0 - p) / COUNT);
    EXPECT_NEAR(box_volume * p, c.volume(), 5.0 * sigma);
    EXPECT_LT(sigma, 0.002 * c.volume());  // a meaningful test: better than 1% at 5 sigma
  }
}

// ---------------------------------------------------------------------------------------------
// Signed distance

TEST(ConicalCylinderContainer, SignedDistanceAtHandComputedPoints) {
  const ConicalCylinder c = reference_vessel();
  // Inside, in the cylindrical part: the side (rho = 1), and on the axis (side 2, cone 2.08,
  // lid 2.2, plate 2.8): the side, normal +x by convention.
  expect_distance(c, {0.6, 0.8, 3.0}, 1.0, {-0.6, -0.8, 0.0});
  expect_distance(c, {0.0, 0.0, 2.8}, 2.0, {1.0, 0.0, 0.0});
  // The lid nearest.
  expect_distance(c, {0.3, -0.4, 4.7}, 0.3, {0.0, 0.0, -1.0});
  // Near the cone: the surface point (rho, z) = (1.25, 1) moved 0.1 along the inward normal
  // (-0.8, 0.6) of the half-plane, at the azimuth (0.6, 0.8); and 0.2 outwards.
  const Vec3 cone_normal{-0.48, -0.64, 0.6};
  expect_distance(c, {1.17 * 0.6, 1.17 * 0.8, 1.06}, 0.1, cone_normal);
  expect_distance(c, {1.41 * 0.6, 1.41 * 0.8, 0.88}, -0.2, cone_normal);
  // On the axis low in the cone the plate (0.5) is nearer than the cone (0.6 * 0.5 + 0.4); and
  // just above the plate, off the axis.
  expect_distance(c, {0.0, 0.0, 0.5}, 0.5, {0.0, 0.0, 1.0});
  expect_distance(c, {0.1, 0.2, 0.05}, 0.05, {0.0, 0.0, 1.0});
  // Below the outlet plate, off and on the axis.
  expect_distance(c, {0.3, 0.0, -0.4}, -0.4, {0.0, 0.0, 1.0});
  expect_distance(c, {0.0, 0.0, -0.25}, -0.25, {0.0, 0.0, 1.0});
  // Below and outside the outlet's edge (0.5, 0): nearest that edge, 0.5 away along (0.6, -0.8).
  expect_distance(c, {0.8, 0.0, -0.4}, -0.5, {-0.6, 0.0, 0.8});
  // Beside the side wall, above the rim and far out.
  expect_distance(c, {2.3, 0.0, 2.2}, -0.3, {-1.0, 0.0, 0.0});
  expect_distance(c, {3.0, 4.0, 3.5}, -3.0, {-0.6, -0.8, 0.0});
  // Outside near the rim (R, h_c) = (2, 2): 0.25 along (0.96, -0.28), between the outward
  // normals (0.8, -0.6) of the cone and (1, 0) of the side, at the azimuth (0, 1).
  expect_distance(c, {0.0, 2.24, 1.93}, -0.25, {0.0, -0.96, 0.28});
  // On the cone itself.
  expect_distance(c, {1.25, 0.0, 1.0}, 0.0, {-0.8, 0.0, 0.6});
  // Above the lid, and above its rim (rho = 2.3).
  expect_distance(c, {0.3, 0.4, 5.5}, -0.5, {0.0, 0.0, -1.0});
  expect_distance(c, {-1.38, 1.84, 5.4}, -0.5, {0.36, -0.48, -0.8});

  // A cone with a tip at the origin (r_o = 0): inside near the tip the cone is nearest,
  // 0.6 z on the axis, normal (cos(alpha), 0, sin(alpha)) from the -x side by convention; below
  // the tip, the tip itself.
  const ConicalCylinder tip(2.0, 1.0, ALPHA_34, 0.0);
  expect_distance(tip, {0.0, 0.0, 0.5}, 0.3, {0.8, 0.0, 0.6});
  expect_distance(tip, {0.0, 0.0, -0.5}, -0.5, {0.0, 0.0, 1.0});
  // Below the tip and to the side, inside the tip's normal cone: (0.6, -0.8) * 0.5 from it.
  expect_distance(tip, {0.0, -0.3, -0.4}, -0.5, {0.0, 0.6, 0.8});
  // Outside the cone beside the tip: the foot on the generatrix. (1, 0.5): 0.3 - 0.8 = -0.5.
  expect_distance(tip, {1.0, 0.0, 0.5}, -0.5, {-0.8, 0.0, 0.6});
}

TEST(ConicalCylinderContainer, SignedDistanceMatchesSampledWalls) {
  // R = 0.5, H = 0.6, tan(alpha) = 3/4, r_o = 0.2: h_c = 0.4, T = 1.
  const ConicalCylinder c(0.5, 0.6, ALPHA_34, 0.2);
  check_against_oracle(c, sample_walls(c, 400, 120), 0.25, 300, 31);
  // A steep cone with a tip, and a flat funnel with a wide outlet.
  const ConicalCylinder tip(0.4, 0.3, 0.35, 0.0);
  check_against_oracle(tip, sample_walls(tip, 400, 160), 0.2, 250, 32);
  const ConicalCylinder flat(0.6, 0.3, 1.2, 0.3);
  check_against_oracle(flat, sample_walls(flat, 400, 120), 0.2, 250, 33);
}

TEST(ConicalCylinderContainer, SignedDistanceOnTheEdgesIsZeroWithAUnitNormal) {
  // On the three edge circles (the outlet's, the rim (R, h_c) between cone and side, the lid's)
  // the rounded wall tests can disagree by an ulp: for about one vessel in thirty the cone's
  // rounded line misses the rim (R, h_c), which is then "outside" at distance zero. The distance
  // must still be about zero, the normal a unit vector, and push_inside must clear.
  RandomEngine engine = make_random_engine(34);
  for (int k = 0; k < 3000; ++k) {
    const double r = 0.5 + 2.5 * uniform01(engine);
    const ConicalCylinder c(r, 0.2 + 3.0 * uniform01(engine), 0.05 + 1.45 * uniform01(engine),
                            0.9 * r * uniform01(engine));
    const double scale = c.radius() + c.total_height();
    const double t = 2.0 * PI * uniform01(engine);
    for (const Vec3& p : {Vec3{c.radius(), 0.0, c.cone_height()}, Vec3{c.outlet_radius(), 0.0, 0.0},
                          Vec3{c.radius(), 0.0, c.total_height()},
                          Vec3{c.radius() * std::cos(t), c.radius() * std::sin(t), c.cone_height()},
                          Vec3{0.0, -c.radius(), c.cone_height()}}) {
      Vec3 n;
      const double d = c.signed_distance(p, &n);
      ASSERT_LE(std::abs(d), 1e-14 * scale);
      ASSERT_NEAR(norm(n), 1.0, 1e-12);
      ASSERT_GE(c.signed_distance(c.push_inside(p, 0.0), nullptr), 0.0);
      const double radius = 0.5 * c.inradius();
      ASSERT_GE(c.signed_distance(c.push_inside(p, radius), nullptr), radius);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Inradius

TEST(ConicalCylinderContainer, InradiusIsTheLargestBallThatFits) {
  EXPECT_NEAR(reference_vessel().inradius(), 2.0, 1e-15);                          // the side
  EXPECT_NEAR(ConicalCylinder(2.0, 1.0, ALPHA_34, 0.0).inradius(), 1.375, 1e-15);  // cone, lid
  RandomEngine engine = make_random_engine(41);
  for (const ConicalCylinder& c : all_vessels()) {
    SCOPED_TRACE(testing::Message() << "R " << c.radius() << " H " << c.height() << " alpha "
                                    << c.cone_half_angle() << " r_o " << c.outlet_radius());
    const double inradius = c.inradius();
    EXPECT_NEAR(inradius, closed_form_inradius(c), 1e-14 * inradius);
    // The ball fits: its centre, on the axis at max(T / 2, (T - r_o cos) / (1 + sin)).
    const double s = std::sin(c.cone_half_angle());
    const double k = std::cos(c.cone_half_angle());
    const double z_centre =
        std::max(0.5 * c.total_height(), (c.total_height() - c.outlet_radius() * k) / (1.0 + s));
    EXPECT_GE(c.signed_distance({0.0, 0.0, z_centre}, nullptr), inradius - 1e-14);
    // ... and exactly, at the centres push_inside and sample_interior give for that radius.
    for (int j = 0; j < 100; ++j) {
      const Vec3 q = c.push_inside(random_point_in(c.bounding_box(), engine, 0.5), inradius);
      EXPECT_GE(c.signed_distance(q, nullptr), inradius);
      EXPECT_GE(c.signed_distance(c.sample_interior(engine, inradius), nullptr), inradius);
    }
    // No bigger ball: along the axis (where the best centre is), a fine scan; a step dz changes
    // the distance by at most dz, so the scan's maximum is within dz of the inradius.
    constexpr int STEPS = 100000;
    double best = -INF;
    for (int j = 0; j <= STEPS; ++j) {
      const double z = c.total_height() * j / STEPS;
      best = std::max(best, c.signed_distance({0.0, 0.0, z}, nullptr));
    }
    EXPECT_LE(best, inradius + 1e-14);
    EXPECT_GE(best, inradius - c.total_height() / STEPS);
    // And anywhere: random points in the box.
    for (int j = 0; j < 100000; ++j) {
      ASSERT_LE(c.signed_distance(random_point_in(c.bounding_box(), engine, 0.0), nullptr),
                inradius + 1e-14);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// push_inside

TEST(ConicalCylinderContainer, PushInsideMovesAlongTheNormalOfTheOneWallCrossed) {
  const ConicalCylinder c = reference_vessel();
  // From inside and from outside each of the four walls, away from the others: along the
  // normal by radius - distance.
  const std::vector<Vec3> points{
      {1.21 * 0.6, 1.21 * 0.8, 1.03},  // the cone, 0.05 inside ...
      {1.41 * 0.6, 1.41 * 0.8, 0.88},  // ... and 0.2 outside
      {1.9 * 0.6, 1.9 * 0.8, 3.5},     // the side
      {2.5, 0.0, 3.5},
      {0.1, -0.1, 0.05},  // the outlet plate
      {0.1, -0.1, -0.3},
      {0.3, 0.4, 4.9},  // the lid
      {0.3, 0.4, 5.6},
  };
  for (const Vec3& p : points) {
    SCOPED_TRACE(testing::Message() << "point (" << p.x << ", " << p.y << ", " << p.z << ")");
    Vec3 n;
    const double d = c.signed_distance(p, &n);
    const Vec3 q = c.push_inside(p, 0.3);
    expect_vec_near(q, p + n * (0.3 - d), 1e-14);
    EXPECT_GE(c.signed_distance(q, nullptr), 0.3);
    if (n.x == 0.0 && n.y == 0.0) {  // a flat wall: x and y kept bit for bit
      EXPECT_TRUE(same_bits(q.x, p.x));
      EXPECT_TRUE(same_bits(q.y, p.y));
    }
  }
}

TEST(ConicalCylinderContainer, PushInsideOntoTheInsetCorners) {
  const ConicalCylinder c = reference_vessel();
  // For radius 0.2 the inset cone line is 0.6 z + 0.4 - 0.8 rho = 0.2. It meets z = 0.2 at
  // rho = 0.4 and rho = 1.8 at z = 1.24 / 0.6. Points beyond those corners, inside their normal
  // cones, go to the corners.
  const Vec3 low = c.push_inside({1.0, 0.0, -0.6}, 0.2);  // (0.4, 0.2) + (0.6, -0.8)
  expect_vec_near(low, {0.4, 0.0, 0.2}, 1e-14);
  EXPECT_GE(c.signed_distance(low, nullptr), 0.2);
  const double z_rim = 1.24 / 0.6;
  const Vec3 rim = c.push_inside({0.0, -2.28, z_rim - 0.14}, 0.2);  // + 0.5 (0.96, -0.28)
  expect_vec_near(rim, {0.0, -1.8, z_rim}, 1e-14);
  EXPECT_GE(c.signed_distance(rim, nullptr), 0.2);
  // Outside the lid's rim: radially onto R - r and down onto T - r.
  const Vec3 top = c.push_inside({3.0, 4.0, 6.0}, 0.5);
  expect_vec_near(top, {0.9, 1.2, 4.5}, 1e-14);
  // From the axis below the outlet: straight up, on the axis.
  const Vec3 up = c.push_inside({0.0, 0.0, -1.0}, 0.3);
  expect_vec_near(up, {0.0, 0.0, 0.3}, 1e-15);
  EXPECT_EQ(up.x, 0.0);
  EXPECT_EQ(up.y, 0.0);
  // The tip vessel, from the axis below the tip: up the axis to where the cone clears 0.3
  // (0.6 z = 0.3).
  const ConicalCylinder tip(2.0, 1.0, ALPHA_34, 0.0);
  const Vec3 above_tip = tip.push_inside({0.0, 0.0, -1.0}, 0.3);
  expect_vec_near(above_tip, {0.0, 0.0, 0.5}, 1e-14);
  EXPECT_GE(tip.signed_distance(above_tip, nullptr), 0.3);
}

TEST(ConicalCylinderContainer, PushInsideClearsExactlyAndKeepsClearCentres) {
  RandomEngine engine = make_random_engine(51);
  for (const ConicalCylinder& c : all_vessels()) {
    SCOPED_TRACE(testing::Message() << "R " << c.radius() << " H " << c.height() << " alpha "
                                    << c.cone_half_angle() << " r_o " << c.outlet_radius());
    const double inradius = c.inradius();
    int kept = 0;
    for (int k = 0; k < 20000; ++k) {
      const Vec3 p = random_point_in(c.bounding_box(), engine, 0.3 * inradius);
      // Radii over the whole admissible range, the ends included.
      double r = uniform01(engine) * inradius;
      if (k % 50 == 0) r = 0.0;
      if (k % 50 == 1) r = inradius;
      const Vec3 q = c.push_inside(p, r);
      ASSERT_GE(c.signed_distance(q, nullptr), r)
          << "point (" << p.x << ", " << p.y << ", " << p.z << "), radius " << r;
      if (c.signed_distance(p, nullptr) >= r) {
        EXPECT_TRUE(same_bits(q, p));
        ++kept;
      }
    }
    EXPECT_GT(kept, 1000);
    // Points a hair closer than r to a wall, where the rounding of the pushed point matters.
    for (int k = 0; k < 5000; ++k) {
      const double r = (0.05 + 0.9 * uniform01(engine)) * inradius;
      const Vec3 inner = c.sample_interior(engine, 0.0);
      Vec3 n;
      const double d = c.signed_distance(inner, &n);
      const Vec3 p = inner - n * (d - r * (1.0 - 1e-15 * uniform01(engine)));
      ASSERT_GE(c.signed_distance(c.push_inside(p, r), nullptr), r);
    }
  }
}

TEST(ConicalCylinderContainer, PushInsideGivesTheNearestAdmissiblePoint) {
  // Oracle: no admissible point (sampled uniformly) is nearer to the original centre.
  RandomEngine engine = make_random_engine(52);
  for (const ConicalCylinder& c : all_vessels()) {
    const double inradius = c.inradius();
    for (int k = 0; k < 12; ++k) {
      const double r = (0.1 + 0.6 * uniform01(engine)) * inradius;
      const Vec3 p = random_point_in(c.bounding_box(), engine, 0.3 * inradius);
      const double moved = norm(c.push_inside(p, r) - p);
      for (int j = 0; j < 3000; ++j) {
        ASSERT_GE(norm(c.sample_interior(engine, r) - p), moved - 1e-12);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// sample_interior

TEST(ConicalCylinderContainer, SampleInteriorRespectsTheClearance) {
  RandomEngine engine = make_random_engine(53);
  for (const ConicalCylinder& c : all_vessels()) {
    const double inradius = c.inradius();
    const Aabb box = c.bounding_box();
    for (const double f : {0.0, 0.01, 0.5, 0.999, 1.0}) {
      const double clearance = f * inradius;
      for (int k = 0; k < 4000; ++k) {
        const Vec3 p = c.sample_interior(engine, clearance);
        ASSERT_GE(c.signed_distance(p, nullptr), clearance) << "clearance " << clearance;
        for (int a = 0; a < 3; ++a) {
          EXPECT_GE(p[a], box.lower[a]);
          EXPECT_LE(p[a], box.upper[a]);
        }
      }
    }
  }
}

TEST(ConicalCylinderContainer, SampleInteriorIsUniformOverTheAdmissibleRegion) {
  // The share of samples below z = h_c (the funnel) and the mean z against the admissible
  // region's volumes and moment (quadrature above; at clearance 0 the frustum's and the
  // cylinder's closed forms), within 5 standard deviations: binomial for the share, the sample
  // standard deviation of z over sqrt(N) for the mean.
  constexpr int COUNT = 200000;
  struct Case {
    ConicalCylinder vessel;
    double clearance;
  };
  const std::vector<Case> cases{
      {reference_vessel(), 0.0},
      {reference_vessel(), 0.3},
      {ConicalCylinder(2.0, 1.0, ALPHA_34, 0.0), 0.0},
      {ConicalCylinder(2.0, 1.0, ALPHA_34, 0.0), 0.5},  // the inset funnel comes to a tip
      {ConicalCylinder(0.5, 0.6, 0.3, 0.05), 0.1},
  };
  // The closed forms at clearance 0 for the reference vessel: frustum 3.5 pi of 15.5 pi;
  // first moment pi h_c^2 (r_o^2 / 2 + 2 r_o (R - r_o) / 3 + (R - r_o)^2 / 4) = 4.75 pi for the
  // frustum and pi R^2 H (h_c + H / 2) = 42 pi for the cylinder.
  const Moments reference = admissible_moments(reference_vessel(), 0.0, 2.0);
  EXPECT_NEAR(reference.volume_below, 3.5 * PI, 1e-12);
  EXPECT_NEAR(reference.z_moment, (4.75 + 42.0) * PI, 1e-12);
  for (const auto& [c, clearance] : cases) {
    SCOPED_TRACE(testing::Message()
                 << "R " << c.radius() << " H " << c.height() << " alpha " << c.cone_half_angle()
                 << " r_o " << c.outlet_radius() << " clearance " << clearance);
    const Moments m = admissible_moments(c, clearance, c.cone_height());
    const double share = m.volume_below / m.volume;
    const double mean_z = m.z_moment / m.volume;
    RandomEngine engine = make_random_engine(57);
    int below = 0;
    double sum = 0.0;
    double sum2 = 0.0;
    int inner_half = 0;
    int in_tube = 0;
    const double knee = c.cone_height() + clearance * (1.0 - std::cos(c.cone_half_angle())) /
                                              std::sin(c.cone_half_angle());
    const double tube_radius = c.radius() - clearance;
    for (int k = 0; k < COUNT; ++k) {
      const Vec3 p = c.sample_interior(engine, clearance);
      below += p.z < c.cone_height() ? 1 : 0;
      sum += p.z;
      sum2 += p.z * p.z;
      if (p.z > knee) {  // in the inset cylinder: half the area within R_c / sqrt 2
        ++in_tube;
        inner_half += p.x * p.x + p.y * p.y < 0.5 * tube_radius * tube_radius ? 1 : 0;
      }
    }
    const double sigma_share = std::sqrt(share * (1.0 - share) / COUNT);
    EXPECT_NEAR(double(below) / COUNT, share, 5.0 * sigma_share);
    const double mean = sum / COUNT;
    const double sd = std::sqrt(sum2 / COUNT - mean * mean);
    EXPECT_NEAR(mean, mean_z, 5.0 * sd / std::sqrt(double(COUNT)));
    ASSERT_GT(in_tube, 1000);
    EXPECT_NEAR(double(inner_half) / in_tube, 0.5, 5.0 * std::sqrt(0.25 / in_tube));
  }
}

TEST(ConicalCylinderContainer, SampleInteriorIsReproducibleFromTheSeed) {
  for (const ConicalCylinder& c : all_vessels()) {
    const double clearance = 0.3 * c.inradius();
    RandomEngine first = make_random_engine(54, 3);
    RandomEngine second = make_random_engine(54, 3);
    RandomEngine other = make_random_engine(55, 3);
    int differing = 0;
    for (int k = 0; k < 500; ++k) {
      const Vec3 a = c.sample_interior(first, clearance);
      EXPECT_TRUE(same_bits(a, c.sample_interior(second, clearance)));
      differing += same_bits(a, c.sample_interior(other, clearance)) ? 0 : 1;
    }
    EXPECT_EQ(differing, 500);
  }
}

TEST(ConicalCylinderContainer, BadClearanceIsRejected) {
  RandomEngine engine = make_random_engine(56);
  const ConicalCylinder c = reference_vessel();
  const std::string name = "ConicalCylinder";
  expect_invalid([&] { c.sample_interior(engine, -0.5); }, {name, "clearance", "-0.5"});
  expect_invalid([&] { c.sample_interior(engine, 7.5); }, {name, "clearance", "7.5"});
  expect_invalid([&] { c.sample_interior(engine, NaN); }, {name, "clearance", "nan"});
  for (const ConicalCylinder& v : all_vessels()) {
    expect_invalid([&] { v.sample_interior(engine, std::nextafter(v.inradius(), INF)); },
                   {name, "clearance"});
    EXPECT_NO_THROW(v.sample_interior(engine, v.inradius()));
  }
}

// ---------------------------------------------------------------------------------------------
// scaled, clone, parameters

TEST(ConicalCylinderContainer, ScaledAndCloneKeepTheShape) {
  for (const ConicalCylinder& c : all_vessels()) {
    for (const double f : {1.5, 0.25}) {
      const auto s = c.scaled(f);
      const auto& scaled = dynamic_cast<const ConicalCylinder&>(*s);
      EXPECT_EQ(s->shape(), "conical_cylinder");
      EXPECT_EQ(scaled.radius(), c.radius() * f);
      EXPECT_EQ(scaled.height(), c.height() * f);
      EXPECT_EQ(scaled.outlet_radius(), c.outlet_radius() * f);
      EXPECT_EQ(scaled.cone_half_angle(), c.cone_half_angle());
      // R - r_o cancels for the flat funnel (2 - 1.9): a few ulps of R relative to h_c.
      EXPECT_NEAR(scaled.cone_height(), c.cone_height() * f, 1e-13 * c.cone_height() * f);
      EXPECT_NEAR(s->volume(), c.volume() * f * f * f, 1e-13 * c.volume() * f * f * f);
      EXPECT_NEAR(s->inradius(), c.inradius() * f, 4e-15 * c.inradius() * f);
      expect_vec_near(s->bounding_box().upper, c.bounding_box().upper * f, 1e-14);
      const Vec3 p = c.bounding_box().upper * 0.4 + c.bounding_box().lower * 0.3;
      EXPECT_NEAR(s->signed_distance(p * f, nullptr), c.signed_distance(p, nullptr) * f, 1e-14);
    }
    const auto copy = c.clone();
    EXPECT_NE(copy.get(), static_cast<const Container*>(&c));
    EXPECT_EQ(copy->shape(), c.shape());
    EXPECT_EQ(copy->volume(), c.volume());
    EXPECT_EQ(copy->inradius(), c.inradius());
    const Vec3 p{0.1, -0.2, 0.7};
    EXPECT_EQ(copy->signed_distance(p, nullptr), c.signed_distance(p, nullptr));
    expect_invalid([&] { c.scaled(0.0); }, {"ConicalCylinder", "scale factor", "0"});
    expect_invalid([&] { c.scaled(-2.0); }, {"ConicalCylinder", "scale factor", "-2"});
  }
}

TEST(ConicalCylinderContainer, BadParametersAreRejectedWithTheirNames) {
  const double a = ALPHA_34;
  expect_invalid([&] { ConicalCylinder(-1.5, 2.0, a, 0.5); },
                 {"ConicalCylinder: radius must be a finite number > 0 (got -1.5)"});
  expect_invalid([&] { ConicalCylinder(0.0, 2.0, a, 0.0); }, {"ConicalCylinder", "radius", "0"});
  expect_invalid([&] { ConicalCylinder(NaN, 2.0, a, 0.5); }, {"ConicalCylinder", "radius", "nan"});
  expect_invalid([&] { ConicalCylinder(INF, 2.0, a, 0.5); }, {"ConicalCylinder", "radius", "inf"});
  expect_invalid([&] { ConicalCylinder(1.0, 0.0, a, 0.5); },
                 {"ConicalCylinder: height must be a finite number > 0 (got 0)"});
  expect_invalid([&] { ConicalCylinder(1.0, -3.0, a, 0.5); }, {"ConicalCylinder", "height", "-3"});
  expect_invalid([&] { ConicalCylinder(1.0, INF, a, 0.5); }, {"ConicalCylinder", "height", "inf"});
  expect_invalid([&] { ConicalCylinder(1.0, 2.0, 0.0, 0.5); },
                 {"ConicalCylinder: cone_half_angle must be a finite number in (0, pi/2) "
                  "radians (got 0)"});
  const std::vector<std::pair<double, std::string>> bad_angles{
      {-0.1, "-0.1"}, {PI / 2.0, "1.5707963267948966"}, {2.0, "2"}, {NaN, "nan"}, {INF, "inf"}};
  for (const auto& [bad, text] : bad_angles) {
    expect_invalid([&] { ConicalCylinder(1.0, 2.0, bad, 0.5); },
                   {"ConicalCylinder", "cone_half_angle", "(got " + text + ")"});
  }
  expect_invalid([&] { ConicalCylinder(1.0, 2.0, a, -0.25); },
                 {"ConicalCylinder: outlet_radius must be a finite number >= 0 (got -0.25)"});
  expect_invalid([&] { ConicalCylinder(1.0, 2.0, a, NaN); },
                 {"ConicalCylinder", "outlet_radius", "nan"});
  expect_invalid([&] { ConicalCylinder(1.0, 2.0, a, INF); },
                 {"ConicalCylinder", "outlet_radius", "inf"});
  expect_invalid([&] { ConicalCylinder(1.0, 2.0, a, 1.0); },
                 {"ConicalCylinder: outlet_radius must be < radius (got 1 and 1)"});
  expect_invalid([&] { ConicalCylinder(1.0, 2.0, a, 1.5); },
                 {"ConicalCylinder", "outlet_radius", "radius", "1.5"});
  // The extremes that are allowed.
  EXPECT_NO_THROW(ConicalCylinder(1.0, 2.0, a, 0.0));
  EXPECT_NO_THROW(ConicalCylinder(1.0, 2.0, std::nextafter(PI / 2.0, 0.0), 0.5));
  EXPECT_NO_THROW(ConicalCylinder(1.0, 2.0, 1e-3, std::nextafter(1.0, 0.0)));
}

}  // namespace
