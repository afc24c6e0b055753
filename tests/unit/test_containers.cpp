// Tests of the walled containers Box, Cylinder, Annulus and SphericalContainer: volumes, bounding boxes and
// inradii against closed forms; signed distances and normals at hand-computed points and against
// a brute-force oracle (the minimum distance to densely sampled wall points); push_inside
// (clearance exact in floating point, bit-for-bit identity when already clear, the move along
// the normal, corners, nearest admissible point, periodic coordinates untouched); uniform
// sampling with clearance (statistical checks at a fixed seed, reproducibility); and rejection
// of bad parameters.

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
#include <vector>

#include <gtest/gtest.h>

#include "pebblepack/core/random.h"
#include "pebblepack/geometry/annulus.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/container.h"
#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/geometry/spherical_container.h"

#include "container_checks.h"

namespace {

using pebblepack::core::Aabb;
using pebblepack::core::make_random_engine;
using pebblepack::core::norm;
using pebblepack::core::RandomEngine;
using pebblepack::core::uniform01;
using pebblepack::core::Vec3;
using pebblepack::geometry::Annulus;
using pebblepack::geometry::Box;
using pebblepack::geometry::Container;
using pebblepack::geometry::Cylinder;
using pebblepack::geometry::SphericalContainer;

constexpr double PI = std::numbers::pi;
constexpr double INF = std::numeric_limits<double>::infinity();
constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// Helpers

using namespace pebblepack::testing_support;

/// The shapes the property tests run over, periodic variants included.
std::vector<std::unique_ptr<Container>> all_shapes() {
  std::vector<std::unique_ptr<Container>> shapes;
  shapes.push_back(std::make_unique<Box>(Vec3{1.0, 0.6, 0.8}));
  shapes.push_back(std::make_unique<Box>(Vec3{1.0, 0.6, 0.8}, std::array{true, false, true}));
  shapes.push_back(std::make_unique<Box>(Vec3{0.7, 1.1, 0.3}, std::array{false, true, false}));
  shapes.push_back(std::make_unique<Cylinder>(2.0, 5.0));
  shapes.push_back(std::make_unique<Cylinder>(0.7, 1.0));
  shapes.push_back(std::make_unique<Cylinder>(2.0, 3.0, true));
  shapes.push_back(std::make_unique<Annulus>(1.0, 3.0, 4.0));
  shapes.push_back(std::make_unique<Annulus>(0.3, 0.7, 0.5));
  shapes.push_back(std::make_unique<Annulus>(1.0, 1.3, 2.0, true));
  shapes.push_back(std::make_unique<SphericalContainer>(2.0));
  shapes.push_back(std::make_unique<SphericalContainer>(0.3));
  return shapes;
}

// ---------------------------------------------------------------------------------------------
// Brute-force oracle: wall points on grids fine enough that every wall point lies within
// `spacing` of one of them, so the true distance d satisfies d <= min |p - q| <= d + spacing.

/// The rectangle o + s u + t v, s, t in [0, 1], on an (nu + 1) x (nv + 1) grid.
void add_rectangle(WallSamples& w, const Vec3& o, const Vec3& u, const Vec3& v, int nu, int nv) {
  for (int i = 0; i <= nu; ++i) {
    for (int j = 0; j <= nv; ++j) {
      w.points.push_back(o + u * (double(i) / nu) + v * (double(j) / nv));
    }
  }
  w.spacing = std::max(w.spacing, 0.5 * std::hypot(norm(u) / nu, norm(v) / nv));
}

/// half a longitude step along a parallel.
void add_sphere_surface(WallSamples& w, double r, int n_polar, int n_azimuth) {
  for (int i = 0; i <= n_polar; ++i) {
    const double polar = PI * i / n_polar;
    for (int k = 0; k < n_azimuth; ++k) {
      const double azimuth = 2.0 * PI * k / n_azimuth;
      w.points.push_back({r * std::sin(polar) * std::cos(azimuth),
                          r * std::sin(polar) * std::sin(azimuth), r * std::cos(polar)});
    }
  }
  w.spacing = std::max(w.spacing, r * (0.5 * PI / n_polar + PI / n_azimuth));
}


// ---------------------------------------------------------------------------------------------
// Box

TEST(BoxContainer, VolumeBoundingBoxInradiusAndShape) {
  const Box box({1.0, 0.6, 0.8});
  EXPECT_EQ(box.shape(), "box");
  EXPECT_NEAR(box.volume(), 0.48, 1e-15);
  EXPECT_EQ(box.bounding_box().lower, (Vec3{0.0, 0.0, 0.0}));
  EXPECT_EQ(box.bounding_box().upper, (Vec3{1.0, 0.6, 0.8}));
  EXPECT_EQ(box.periodic_axes(), (std::array{false, false, false}));
  EXPECT_FALSE(box.scales_with_packing());
  EXPECT_DOUBLE_EQ(box.inradius(), 0.3);
  // Only walled axes bound the inradius.
  EXPECT_DOUBLE_EQ(Box({1.0, 0.6, 0.8}, {false, true, false}).inradius(), 0.4);
  EXPECT_DOUBLE_EQ(Box({1.0, 0.6, 0.8}, {true, true, false}).inradius(), 0.4);
  EXPECT_DOUBLE_EQ(Box({1.0, 0.6, 0.8}, {false, true, true}).inradius(), 0.5);
  const Box slab({2.0, 3.0, 0.5}, {true, true, false});
  EXPECT_EQ(slab.periodic_axes(), (std::array{true, true, false}));
  EXPECT_EQ(slab.bounding_box().upper, (Vec3{2.0, 3.0, 0.5}));
  EXPECT_DOUBLE_EQ(slab.volume(), 3.0);
  EXPECT_EQ(Box({1.0, 1.0, 1.0}, {true, true, true}).inradius(), INF);
}

TEST(BoxContainer, SignedDistanceAtHandComputedPoints) {
  const Box box({1.0, 0.6, 0.8});
  expect_distance(box, {0.5, 0.3, 0.1}, 0.1, {0, 0, 1});     // nearest: bottom
  expect_distance(box, {0.5, 0.55, 0.4}, 0.05, {0, -1, 0});  // y = Ly
  expect_distance(box, {0.02, 0.3, 0.4}, 0.02, {1, 0, 0});   // x = 0
  expect_distance(box, {0.5, 0.3, 0.4}, 0.3, {0, 1, 0});     // centre: y walls tie, lower first
  expect_distance(box, {0.0, 0.3, 0.4}, 0.0, {1, 0, 0});     // on a face
  // Outside a face, an edge and a corner: minus the distance to the nearest box point.
  expect_distance(box, {1.25, 0.3, 0.4}, -0.25, {-1, 0, 0});
  expect_distance(box, {-0.3, -0.4, 0.4}, -0.5, {0.6, 0.8, 0});
  expect_distance(box, {1.2, 0.9, -0.6}, -0.7, {-0.2 / 0.7, -0.3 / 0.7, 0.6 / 0.7});
  // A periodic axis contributes no wall, whatever the coordinate along it.
  const Box x_periodic({1.0, 0.6, 0.8}, {true, false, false});
  expect_distance(x_periodic, {5.0, 0.3, 0.1}, 0.1, {0, 0, 1});
  expect_distance(x_periodic, {0.001, 0.3, 0.4}, 0.3, {0, 1, 0});
  expect_distance(x_periodic, {-3.0, -0.4, 0.4}, -0.4, {0, 1, 0});
  expect_distance(x_periodic, {-3.0, -0.3, 1.2}, -0.5, {0, 0.6, -0.8});
  // No walls at all.
  const Box all_periodic({1.0, 1.0, 1.0}, {true, true, true});
  Vec3 n{7, 7, 7};
  EXPECT_EQ(all_periodic.signed_distance({-4.0, 0.5, 9.0}, &n), INF);
  EXPECT_EQ(n, (Vec3{0, 0, 0}));
}

TEST(BoxContainer, SignedDistanceMatchesSampledWalls) {
  const Box box({1.0, 0.6, 0.8});
  WallSamples walls;
  const Vec3 o{0, 0, 0}, ex{1.0, 0, 0}, ey{0, 0.6, 0}, ez{0, 0, 0.8};
  add_rectangle(walls, o, ey, ez, 72, 96);
  add_rectangle(walls, ex, ey, ez, 72, 96);
  add_rectangle(walls, o, ex, ez, 120, 96);
  add_rectangle(walls, ey, ex, ez, 120, 96);
  add_rectangle(walls, o, ex, ey, 120, 72);
  add_rectangle(walls, ez, ex, ey, 120, 72);
  auto inside = [](const Vec3& p) {
    return p.x >= 0 && p.x <= 1.0 && p.y >= 0 && p.y <= 0.6 && p.z >= 0 && p.z <= 0.8;
  };
  check_against_oracle(box, walls, inside, {{-0.3, -0.3, -0.3}, {1.3, 0.9, 1.1}}, 300, 11);

  // y periodic: the walls x = 0, 1 and z = 0, 0.8 are infinite along y; sampled over a window
  // of y that contains every query point's nearest wall point.
  const Box y_periodic({1.0, 0.6, 0.8}, {false, true, false});
  WallSamples planes;
  const Vec3 below{0, -0.6, 0}, wide_y{0, 1.8, 0};
  add_rectangle(planes, below, wide_y, ez, 216, 96);
  add_rectangle(planes, below + ex, wide_y, ez, 216, 96);
  add_rectangle(planes, below, ex, wide_y, 120, 216);
  add_rectangle(planes, below + ez, ex, wide_y, 120, 216);
  auto between_plates = [](const Vec3& p) {
    return p.x >= 0 && p.x <= 1.0 && p.z >= 0 && p.z <= 0.8;
  };
  check_against_oracle(y_periodic, planes, between_plates, {{-0.3, -0.2, -0.3}, {1.3, 0.8, 1.1}},
                       200, 12);
}

TEST(BoxContainer, PushInsideClampsEachWalledAxis) {
  const Box box({1.0, 0.6, 0.8});
  // One wall crossed: moved along its inward normal by radius - distance.
  const Vec3 p{0.02, 0.3, 0.4};
  Vec3 n;
  const double d = box.signed_distance(p, &n);
  const Vec3 q = box.push_inside(p, 0.1);
  expect_vec_near(q, p + n * (0.1 - d), 1e-15);
  EXPECT_EQ(q.y, p.y);
  EXPECT_EQ(q.z, p.z);
  EXPECT_GE(box.signed_distance(q, nullptr), 0.1);
  // Outside a corner: every walled coordinate clamped into [r, L - r].
  const Vec3 corner = box.push_inside({-1.0, 2.0, 3.0}, 0.1);
  expect_vec_near(corner, {0.1, 0.5, 0.7}, 1e-15);
  EXPECT_GE(box.signed_distance(corner, nullptr), 0.1);
  // 1 - 0.1 rounds up to 0.9000000000000000222, leaving 1 - 0.9 = 0.0999999999999999778 < 0.1:
  // the clamp must step below it.
  const Vec3 upper = box.push_inside({0.95, 0.3, 0.4}, 0.1);
  EXPECT_GE(1.0 - upper.x, 0.1);
  EXPECT_GE(box.signed_distance(upper, nullptr), 0.1);
  EXPECT_NEAR(upper.x, 0.9, 1e-15);
  // Already clear: the very same bits.
  const Vec3 clear{0.31234567, 0.2987654, 0.4111};
  EXPECT_TRUE(same_bits(box.push_inside(clear, 0.29), clear));
  // Periodic axes are never changed, even far outside one period.
  const Box xz_periodic({1.0, 0.6, 0.8}, {true, false, true});
  const Vec3 far{-3.7, -1.0, 12.3};
  const Vec3 pushed = xz_periodic.push_inside(far, 0.2);
  EXPECT_TRUE(same_bits(pushed.x, far.x));
  EXPECT_TRUE(same_bits(pushed.z, far.z));
  EXPECT_EQ(pushed.y, 0.2);
  const Box all_periodic({1.0, 1.0, 1.0}, {true, true, true});
  EXPECT_TRUE(same_bits(all_periodic.push_inside(far, 0.4), far));
}

// ---------------------------------------------------------------------------------------------
// Cylinder

TEST(CylinderContainer, VolumeBoundingBoxInradiusAndShape) {
  const Cylinder c(2.0, 5.0);
  EXPECT_EQ(c.shape(), "cylinder");
  EXPECT_NEAR(c.volume(), 20.0 * PI, 1e-13);
  EXPECT_EQ(c.bounding_box().lower, (Vec3{-2.0, -2.0, 0.0}));
  EXPECT_EQ(c.bounding_box().upper, (Vec3{2.0, 2.0, 5.0}));
  EXPECT_EQ(c.periodic_axes(), (std::array{false, false, false}));
  EXPECT_EQ(c.radius(), 2.0);
  EXPECT_EQ(c.height(), 5.0);
  EXPECT_DOUBLE_EQ(c.inradius(), 2.0);
  EXPECT_DOUBLE_EQ(Cylinder(2.0, 3.0).inradius(), 1.5);
  const Cylinder tube(2.0, 3.0, true);
  EXPECT_DOUBLE_EQ(tube.inradius(), 2.0);
  EXPECT_EQ(tube.periodic_axes(), (std::array{false, false, true}));
  EXPECT_EQ(tube.bounding_box().upper, (Vec3{2.0, 2.0, 3.0}));
  EXPECT_NEAR(tube.volume(), 12.0 * PI, 1e-13);
}

TEST(CylinderContainer, SignedDistanceAtHandComputedPoints) {
  const Cylinder c(2.0, 5.0);
  expect_distance(c, {0.6, 0.8, 2.5}, 1.0, {-0.6, -0.8, 0});  // rho = 1
  expect_distance(c, {0.0, 0.0, 0.5}, 0.5, {0, 0, 1});
  expect_distance(c, {0.6, -0.8, 4.7}, 0.3, {0, 0, -1});
  expect_distance(c, {0.0, 0.0, 2.5}, 2.0, {1, 0, 0});  // on the axis: +x by convention
  // Outside the curved wall, an edge (below the rim) and an end plate.
  expect_distance(c, {3.0, 4.0, 2.0}, -3.0, {-0.6, -0.8, 0});
  expect_distance(c, {0.0, 2.3, -0.4}, -0.5, {0, -0.6, 0.8});
  expect_distance(c, {-1.38, 1.84, 5.4}, -0.5, {0.36, -0.48, -0.8});  // rho = 2.3, above the top
  expect_distance(c, {0.0, 0.0, 6.0}, -1.0, {0, 0, -1});
  expect_distance(c, {2.0, 0.0, 1.0}, 0.0, {-1, 0, 0});
  // Periodic ends: only the curved wall.
  const Cylinder tube(2.0, 3.0, true);
  expect_distance(tube, {0.0, 1.5, -100.0}, 0.5, {0, -1, 0});
  expect_distance(tube, {0.0, -2.5, 7.0}, -0.5, {0, 1, 0});
  expect_distance(tube, {0.0, 0.0, 1e-9}, 2.0, {1, 0, 0});
}

TEST(CylinderContainer, SignedDistanceMatchesSampledWalls) {
  const Cylinder c(0.5, 1.2);
  WallSamples walls;
  add_tube(walls, 0.5, 0.0, 1.2, 400, 240);
  add_ring(walls, 0.0, 0.5, 0.0, 400, 100);
  add_ring(walls, 0.0, 0.5, 1.2, 400, 100);
  auto inside = [](const Vec3& p) {
    return p.x * p.x + p.y * p.y <= 0.25 && p.z >= 0.0 && p.z <= 1.2;
  };
  check_against_oracle(c, walls, inside, {{-0.8, -0.8, -0.3}, {0.8, 0.8, 1.5}}, 250, 21);

  const Cylinder tube(0.5, 1.2, true);
  WallSamples side;
  add_tube(side, 0.5, -0.6, 1.8, 400, 480);
  auto within = [](const Vec3& p) { return p.x * p.x + p.y * p.y <= 0.25; };
  check_against_oracle(tube, side, within, {{-0.8, -0.8, -0.2}, {0.8, 0.8, 1.4}}, 200, 22);
}

TEST(CylinderContainer, PushInsideMovesRadiallyAndAlongTheAxis) {
  const Cylinder c(2.0, 5.0);
  // One wall crossed, from inside and from outside: along the normal by radius - distance.
  for (const Vec3& p : {Vec3{1.9 * 0.6, 1.9 * 0.8, 2.5}, Vec3{2.5, 0.0, 2.5}, Vec3{0.3, -0.2, 0.1},
                        Vec3{0.3, -0.2, 5.7}}) {
    Vec3 n;
    const double d = c.signed_distance(p, &n);
    const Vec3 q = c.push_inside(p, 0.3);
    expect_vec_near(q, p + n * (0.3 - d), 1e-14);
    EXPECT_GE(c.signed_distance(q, nullptr), 0.3);
  }
  // Outside a rim: radially onto R - r and axially onto r.
  const Vec3 rim = c.push_inside({3.0, 4.0, -1.0}, 0.5);
  expect_vec_near(rim, {0.9, 1.2, 0.5}, 1e-14);
  EXPECT_GE(c.signed_distance(rim, nullptr), 0.5);
  // Already clear: the very same bits; on the axis included.
  for (const Vec3& p : {Vec3{0.123, -1.234, 2.345}, Vec3{0.0, 0.0, 2.5}}) {
    EXPECT_TRUE(same_bits(c.push_inside(p, 0.7), p));
  }
  // The largest sphere: onto the axis.
  const Vec3 axis = Cylinder(2.0, 5.0).push_inside({1.0, 1.0, 2.5}, 2.0);
  EXPECT_EQ(axis.x, 0.0);
  EXPECT_EQ(axis.y, 0.0);
  // Periodic ends: z untouched.
  const Cylinder tube(2.0, 3.0, true);
  const Vec3 far{3.0, 4.0, -7.1};
  const Vec3 q = tube.push_inside(far, 0.5);
  EXPECT_TRUE(same_bits(q.z, far.z));
  expect_vec_near(q, {0.9, 1.2, -7.1}, 1e-14);
}

// ---------------------------------------------------------------------------------------------
// Annulus

TEST(AnnulusContainer, VolumeBoundingBoxInradiusAndShape) {
  const Annulus a(1.0, 3.0, 4.0);
  EXPECT_EQ(a.shape(), "annulus");
  EXPECT_NEAR(a.volume(), 32.0 * PI, 1e-13);
  EXPECT_EQ(a.bounding_box().lower, (Vec3{-3.0, -3.0, 0.0}));
  EXPECT_EQ(a.bounding_box().upper, (Vec3{3.0, 3.0, 4.0}));
  EXPECT_EQ(a.periodic_axes(), (std::array{false, false, false}));
  EXPECT_EQ(a.inner_radius(), 1.0);
  EXPECT_EQ(a.outer_radius(), 3.0);
  EXPECT_EQ(a.height(), 4.0);
  EXPECT_DOUBLE_EQ(a.inradius(), 1.0);
  EXPECT_DOUBLE_EQ(Annulus(1.0, 3.0, 1.2).inradius(), 0.6);
  const Annulus periodic(1.0, 3.0, 1.2, true);
  EXPECT_DOUBLE_EQ(periodic.inradius(), 1.0);
  EXPECT_EQ(periodic.periodic_axes(), (std::array{false, false, true}));
  EXPECT_NEAR(Annulus(0.3, 0.7, 0.5).volume(), PI * (0.49 - 0.09) * 0.5, 1e-15);
}

TEST(AnnulusContainer, SignedDistanceAtHandComputedPoints) {
  const Annulus a(1.0, 3.0, 4.0);
  expect_distance(a, {1.5, 0.0, 2.0}, 0.5, {1, 0, 0});    // inner wall
  expect_distance(a, {0.0, -2.8, 1.0}, 0.2, {0, 1, 0});   // outer wall
  expect_distance(a, {1.2, 1.6, 0.25}, 0.25, {0, 0, 1});  // bottom (rho = 2)
  expect_distance(a, {-1.2, 1.6, 3.9}, 0.1, {0, 0, -1});  // top
  // Outside: in the hole, on the axis, beyond the outer wall, and past two rims.
  expect_distance(a, {0.3, 0.4, 2.0}, -0.5, {0.6, 0.8, 0});
  expect_distance(a, {0.0, 0.0, 2.0}, -1.0, {1, 0, 0});  // +x by convention
  expect_distance(a, {3.6, -4.8, 2.0}, -3.0, {-0.6, 0.8, 0});
  expect_distance(a, {0.7, 0.0, -0.4}, -0.5, {0.6, 0, 0.8});
  expect_distance(a, {0.0, 3.3, 4.4}, -0.5, {0, -0.6, -0.8});
  // Periodic ends: only the two curved walls.
  const Annulus periodic(1.0, 3.0, 1.0, true);
  expect_distance(periodic, {0.0, 1.25, -50.0}, 0.25, {0, 1, 0});
  expect_distance(periodic, {0.0, 0.0, 9.0}, -1.0, {1, 0, 0});
}

TEST(AnnulusContainer, SignedDistanceMatchesSampledWalls) {
  const Annulus a(0.3, 0.7, 0.5);
  WallSamples walls;
  add_tube(walls, 0.3, 0.0, 0.5, 400, 100);
  add_tube(walls, 0.7, 0.0, 0.5, 600, 100);
  add_ring(walls, 0.3, 0.7, 0.0, 600, 80);
  add_ring(walls, 0.3, 0.7, 0.5, 600, 80);
  auto inside = [](const Vec3& p) {
    const double r2 = p.x * p.x + p.y * p.y;
    return r2 >= 0.09 && r2 <= 0.49 && p.z >= 0.0 && p.z <= 0.5;
  };
  check_against_oracle(a, walls, inside, {{-0.9, -0.9, -0.2}, {0.9, 0.9, 0.7}}, 250, 31);
}

TEST(AnnulusContainer, PushInsideMovesRadiallyBothWays) {
  const Annulus a(1.0, 3.0, 4.0);
  for (const Vec3& p : {Vec3{1.1, 0.0, 2.0}, Vec3{0.3, 0.4, 2.0}, Vec3{-1.8, 2.4, 2.0},
                        Vec3{-3.0, -4.0, 1.5}, Vec3{1.2, 1.6, 0.1}, Vec3{1.2, 1.6, 4.1}}) {
    Vec3 n;
    const double d = a.signed_distance(p, &n);
    const Vec3 q = a.push_inside(p, 0.4);
    expect_vec_near(q, p + n * (0.4 - d), 1e-14);
    EXPECT_GE(a.signed_distance(q, nullptr), 0.4);
  }
  // From the axis: along +x.
  const Vec3 from_axis = a.push_inside({0.0, 0.0, 2.0}, 0.25);
  expect_vec_near(from_axis, {1.25, 0.0, 2.0}, 1e-15);
  EXPECT_GE(a.signed_distance(from_axis, nullptr), 0.25);
  // In the hole and below the bottom at once.
  const Vec3 rim = a.push_inside({0.3, -0.4, -2.0}, 0.5);
  expect_vec_near(rim, {0.9, -1.2, 0.5}, 1e-14);
  // Already clear: the same bits.
  const Vec3 clear{1.2345, -1.0101, 1.777};
  EXPECT_TRUE(same_bits(a.push_inside(clear, 0.3), clear));
  // At radius == inradius() the admissible radius (R_i + R_o) / 2 need not be attained by any
  // rounded sqrt(x^2 + y^2): the result is then within an ulp or two of clearing.
  RandomEngine engine = make_random_engine(61);
  for (const Annulus& thin : {Annulus(1.0, 3.0, 4.0), Annulus(0.1, 0.35, 9.0, true)}) {
    for (int k = 0; k < 1000; ++k) {
      const Vec3 p = random_point_in(thin.bounding_box(), engine, 0.5);
      const Vec3 q = thin.push_inside(p, thin.inradius());
      EXPECT_GE(thin.signed_distance(q, nullptr), thin.inradius() * (1.0 - 4e-16));
      const Vec3 s = thin.sample_interior(engine, thin.inradius());
      EXPECT_GE(thin.signed_distance(s, nullptr), thin.inradius() * (1.0 - 4e-16));
    }
  }
  // Periodic ends: z untouched.
  const Annulus periodic(1.0, 3.0, 1.0, true);
  const Vec3 far{0.0, 3.5, -9.25};
  const Vec3 q = periodic.push_inside(far, 0.5);
  EXPECT_TRUE(same_bits(q.z, far.z));
  expect_vec_near(q, {0.0, 2.5, -9.25}, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Sphere

TEST(SphereContainer, VolumeBoundingBoxInradiusAndShape) {
  const SphericalContainer s(2.0);
  EXPECT_EQ(s.shape(), "sphere");
  EXPECT_NEAR(s.volume(), 32.0 / 3.0 * PI, 1e-13);
  EXPECT_EQ(s.bounding_box().lower, (Vec3{-2.0, -2.0, -2.0}));
  EXPECT_EQ(s.bounding_box().upper, (Vec3{2.0, 2.0, 2.0}));
  EXPECT_EQ(s.periodic_axes(), (std::array{false, false, false}));
  EXPECT_EQ(s.radius(), 2.0);
  EXPECT_EQ(s.inradius(), 2.0);
}

TEST(SphereContainer, SignedDistanceAtHandComputedPointsAndSampledWall) {
  const SphericalContainer s(2.0);
  expect_distance(s, {0.0, 0.0, 0.0}, 2.0, {1, 0, 0});  // the centre: +x by convention
  expect_distance(s, {0.6, 0.0, 0.8}, 1.0, {-0.6, 0, -0.8});
  expect_distance(s, {0.0, 3.0, 4.0}, -3.0, {0, -0.6, -0.8});
  expect_distance(s, {0.0, -2.0, 0.0}, 0.0, {0, 1, 0});

  const SphericalContainer small(0.6);
  WallSamples wall;
  add_sphere_surface(wall, 0.6, 300, 600);
  auto inside = [](const Vec3& p) { return pebblepack::core::norm2(p) <= 0.36; };
  check_against_oracle(small, wall, inside, {{-0.8, -0.8, -0.8}, {0.8, 0.8, 0.8}}, 250, 41);
}

TEST(SphereContainer, PushInsideMovesRadially) {
  const SphericalContainer s(2.0);
  for (const Vec3& p : {Vec3{0.0, 1.9, 0.0}, Vec3{1.2, -1.6, 3.0}}) {
    Vec3 n;
    const double d = s.signed_distance(p, &n);
    const Vec3 q = s.push_inside(p, 0.3);
    expect_vec_near(q, p + n * (0.3 - d), 1e-14);
    EXPECT_GE(s.signed_distance(q, nullptr), 0.3);
  }
  const Vec3 clear{0.5, -0.25, 1.0};
  EXPECT_TRUE(same_bits(s.push_inside(clear, 0.5), clear));
  EXPECT_TRUE(same_bits(s.push_inside({0, 0, 0}, 2.0), Vec3{0, 0, 0}));
  const Vec3 centre = s.push_inside({1.0, 1.0, 1.0}, 2.0);
  EXPECT_EQ(centre, (Vec3{0, 0, 0}));
}

// ---------------------------------------------------------------------------------------------
// Every shape

TEST(Containers, PushInsideClearsExactlyAndKeepsClearCentresAndPeriodicCoordinates) {
  RandomEngine engine = make_random_engine(51);
  for (const auto& c : all_shapes()) {
    SCOPED_TRACE(c->shape());
    const double inradius = c->inradius();
    const auto periodic = c->periodic_axes();
    const double scale = std::min(inradius, norm(c->bounding_box().extent()));
    for (int k = 0; k < 20000; ++k) {
      const Vec3 p = random_point_in(c->bounding_box(), engine, 0.3 * scale);
      // Radii over the whole admissible range, the ends included.
      double r = uniform01(engine) * inradius;
      if (k % 50 == 0) r = 0.0;
      if (k % 50 == 1 && c->shape() != "annulus") r = inradius;
      const Vec3 q = c->push_inside(p, r);
      ASSERT_GE(c->signed_distance(q, nullptr), r)
          << "point (" << p.x << ", " << p.y << ", " << p.z << "), radius " << r;
      if (c->signed_distance(p, nullptr) >= r) {
        EXPECT_TRUE(same_bits(q, p));
      }
      for (int a = 0; a < 3; ++a) {
        if (periodic[a]) {
          EXPECT_TRUE(same_bits(q[a], p[a]));
        }
      }
    }
    // Points a hair closer than r to a wall, where the rounding of the pushed point matters.
    for (int k = 0; k < 5000; ++k) {
      const double r = (0.05 + 0.9 * uniform01(engine)) * inradius;
      const Vec3 inner = c->sample_interior(engine, 0.0);
      Vec3 n;
      const double d = c->signed_distance(inner, &n);
      if (!(d < INF)) continue;
      const Vec3 p = inner - n * (d - r * (1.0 - 1e-15 * uniform01(engine)));
      const Vec3 q = c->push_inside(p, r);
      ASSERT_GE(c->signed_distance(q, nullptr), r);
    }
  }
}

TEST(Containers, PushInsideGivesTheNearestAdmissiblePoint) {
  // Oracle: no admissible point (sampled uniformly) is nearer to the original centre.
  RandomEngine engine = make_random_engine(52);
  for (const auto& c : all_shapes()) {
    SCOPED_TRACE(c->shape());
    const double inradius = c->inradius();
    const double scale = std::min(inradius, norm(c->bounding_box().extent()));
    for (int k = 0; k < 10; ++k) {
      const double r = (0.1 + 0.6 * uniform01(engine)) * std::min(inradius, 1.0);
      const Vec3 p = random_point_in(c->bounding_box(), engine, 0.3 * scale);
      const Vec3 q = c->push_inside(p, r);
      const double moved = norm(q - p);
      for (int j = 0; j < 3000; ++j) {
        const Vec3 candidate = c->sample_interior(engine, r);
        Vec3 d = candidate - p;
        for (int a = 0; a < 3; ++a) {
          if (c->periodic_axes()[a]) d[a] = 0.0;  // the candidate's image at p's coordinate
        }
        ASSERT_GE(norm(d), moved - 1e-12);
      }
    }
  }
}

TEST(Containers, SampleInteriorRespectsClearanceAndPeriods) {
  RandomEngine engine = make_random_engine(53);
  for (const auto& c : all_shapes()) {
    SCOPED_TRACE(c->shape());
    const double inradius = c->inradius();
    const Aabb box = c->bounding_box();
    const auto periodic = c->periodic_axes();
    std::vector<double> clearances{0.0, 0.01, 0.5, 0.999};
    for (double& f : clearances) f *= std::isfinite(inradius) ? inradius : 0.2;
    if (std::isfinite(inradius) && c->shape() != "annulus") clearances.push_back(inradius);
    for (const double clearance : clearances) {
      for (int k = 0; k < 4000; ++k) {
        const Vec3 p = c->sample_interior(engine, clearance);
        ASSERT_GE(c->signed_distance(p, nullptr), clearance) << "clearance " << clearance;
        for (int a = 0; a < 3; ++a) {
          EXPECT_GE(p[a], box.lower[a]);
          if (periodic[a]) {
            EXPECT_LT(p[a], box.upper[a]);
          } else {
            EXPECT_LE(p[a], box.upper[a]);
          }
        }
      }
    }
  }
}

TEST(Containers, SampleInteriorIsReproducibleFromTheSeed) {
  for (const auto& c : all_shapes()) {
    SCOPED_TRACE(c->shape());
    const double clearance = std::isfinite(c->inradius()) ? 0.3 * c->inradius() : 0.0;
    RandomEngine first = make_random_engine(54, 3);
    RandomEngine second = make_random_engine(54, 3);
    RandomEngine other = make_random_engine(55, 3);
    int differing = 0;
    for (int k = 0; k < 500; ++k) {
      const Vec3 a = c->sample_interior(first, clearance);
      EXPECT_TRUE(same_bits(a, c->sample_interior(second, clearance)));
      differing += same_bits(a, c->sample_interior(other, clearance)) ? 0 : 1;
    }
    EXPECT_EQ(differing, 500);
  }
}

TEST(Containers, BadClearanceIsRejected) {
  RandomEngine engine = make_random_engine(56);
  const std::vector<std::pair<std::string, std::unique_ptr<Container>>> shapes = [] {
    std::vector<std::pair<std::string, std::unique_ptr<Container>>> v;
    v.emplace_back("Box", std::make_unique<Box>(Vec3{1.0, 0.6, 0.8}));
    v.emplace_back("Cylinder", std::make_unique<Cylinder>(2.0, 5.0));
    v.emplace_back("Annulus", std::make_unique<Annulus>(1.0, 3.0, 4.0));
    v.emplace_back("SphericalContainer", std::make_unique<SphericalContainer>(2.0));
    return v;
  }();
  for (const auto& [name, c] : shapes) {
    expect_invalid([&] { c->sample_interior(engine, -0.5); }, {name, "clearance", "-0.5"});
    expect_invalid([&] { c->sample_interior(engine, 7.5); }, {name, "clearance", "7.5"});
    expect_invalid([&] { c->sample_interior(engine, NaN); }, {name, "clearance", "nan"});
    expect_invalid([&] { c->sample_interior(engine, std::nextafter(c->inradius(), INF)); },
                   {name, "clearance"});
    EXPECT_NO_THROW(c->sample_interior(engine, c->inradius()));
  }
  // No walls: any clearance >= 0 goes.
  const Box all_periodic({1.0, 1.0, 1.0}, {true, true, true});
  EXPECT_NO_THROW(all_periodic.sample_interior(engine, 1e6));
  expect_invalid([&] { all_periodic.sample_interior(engine, -1.0); }, {"Box", "clearance"});
}

/// Fraction of `count` samples at `clearance` for which `in_part` holds, expected `fraction`
/// (the part's share of the admissible volume), checked within 5 standard deviations.
void expect_fraction(const Container& c, double clearance,
                     const std::function<bool(const Vec3&)>& in_part, double fraction,
                     const char* what) {
  constexpr int COUNT = 200000;
  RandomEngine engine = make_random_engine(57);
  int hits = 0;
  for (int k = 0; k < COUNT; ++k) hits += in_part(c.sample_interior(engine, clearance)) ? 1 : 0;
  const double sigma = std::sqrt(fraction * (1.0 - fraction) / COUNT);
  EXPECT_NEAR(double(hits) / COUNT, fraction, 5.0 * sigma) << c.shape() << ": " << what;
}

TEST(Containers, SampleInteriorIsUniformOverTheAdmissibleRegion) {
  // Box: clearance 0.05 leaves [0.05, 0.95] x [0.05, 0.55] x [0.05, 0.75].
  const Box box({1.0, 0.6, 0.8});
  expect_fraction(
      box, 0.05, [](const Vec3& p) { return p.x < 0.05 + 0.3 * 0.9; }, 0.3, "x");
  expect_fraction(
      box, 0.05, [](const Vec3& p) { return p.y > 0.05 + 0.75 * 0.5 && p.z < 0.4; }, 0.125,
      "y and z");
  const Box slab({1.0, 0.6, 0.8}, {true, true, false});  // x, y over a whole period
  expect_fraction(
      slab, 0.1, [](const Vec3& p) { return p.x < 0.25 && p.y > 0.3; }, 0.125, "x and y periodic");

  // Cylinder R = 2, H = 5, clearance 0.2: disc of radius 1.8, z in [0.2, 4.8].
  const Cylinder cylinder(2.0, 5.0);
  expect_fraction(
      cylinder, 0.2, [](const Vec3& p) { return p.x * p.x + p.y * p.y < 0.5 * 3.24; }, 0.5,
      "inner half of the area");
  expect_fraction(
      cylinder, 0.2, [](const Vec3& p) { return p.x * p.x + p.y * p.y < 0.81 && p.z < 2.5; }, 0.125,
      "rho < 0.9, lower half");
  expect_fraction(
      cylinder, 0.2, [](const Vec3& p) { return p.x > 0 && p.y > 0; }, 0.25, "quadrant");

  // Annulus 1..3, clearance 0.25: rho in [1.25, 2.75], equal areas either side of
  // rho^2 = (1.25^2 + 2.75^2) / 2.
  const Annulus annulus(1.0, 3.0, 4.0);
  const double split = 0.5 * (1.25 * 1.25 + 2.75 * 2.75);
  expect_fraction(
      annulus, 0.25, [&](const Vec3& p) { return p.x * p.x + p.y * p.y < split; }, 0.5,
      "equal areas");
  expect_fraction(
      annulus, 0.25,
      [](const Vec3& p) {
        const double angle = std::atan2(p.y, p.x);
        return angle >= 0.0 && angle < PI / 3.0;
      },
      1.0 / 6.0, "sector of 60 degrees");
  expect_fraction(
      annulus, 0.25, [](const Vec3& p) { return p.x * p.x + p.y * p.y < 1.5 * 1.5 && p.z > 3.0; },
      (1.5 * 1.5 - 1.25 * 1.25) / (2.75 * 2.75 - 1.25 * 1.25) * (3.75 - 3.0) / 3.5,
      "thin inner ring near the top");

  // Sphere R = 2, clearance 0.5: ball of radius 1.5. A cap of height h has volume
  // pi h^2 (3 s - h) / 3; h = s / 2 gives 5/32 of the ball.
  const SphericalContainer sphere(2.0);
  expect_fraction(
      sphere, 0.5, [](const Vec3& p) { return norm(p) < 0.75; }, 0.125, "half radius");
  expect_fraction(
      sphere, 0.5, [](const Vec3& p) { return p.z > 0.75; }, 5.0 / 32.0, "cap");
  expect_fraction(
      sphere, 0.5, [](const Vec3& p) { return p.x > 0 && p.y > 0 && p.z < 0; }, 0.125, "octant");
}

TEST(Containers, ScaledAndCloneKeepTheShape) {
  const double f = 1.5;
  for (const auto& c : all_shapes()) {
    SCOPED_TRACE(c->shape());
    const auto s = c->scaled(f);
    EXPECT_EQ(s->shape(), c->shape());
    EXPECT_EQ(s->periodic_axes(), c->periodic_axes());
    EXPECT_NEAR(s->volume(), c->volume() * f * f * f, 1e-13 * c->volume());
    EXPECT_NEAR(s->inradius(), c->inradius() * f, 1e-15 * c->inradius());
    expect_vec_near(s->bounding_box().lower, c->bounding_box().lower * f, 1e-15);
    expect_vec_near(s->bounding_box().upper, c->bounding_box().upper * f, 1e-15);
    const Vec3 p = c->bounding_box().upper * 0.4 + c->bounding_box().lower * 0.3;
    const double d = c->signed_distance(p, nullptr);
    if (std::isfinite(d)) {
      EXPECT_NEAR(s->signed_distance(p * f, nullptr), d * f, 1e-14);
    }
    const auto copy = c->clone();
    EXPECT_NE(copy.get(), c.get());
    EXPECT_EQ(copy->shape(), c->shape());
    EXPECT_EQ(copy->volume(), c->volume());
    EXPECT_EQ(copy->signed_distance(p, nullptr), d);
    expect_invalid([&] { c->scaled(0.0); }, {"scale factor", "0"});
    expect_invalid([&] { c->scaled(-2.0); }, {"scale factor", "-2"});
  }
  const auto cylinder = Cylinder(2.0, 5.0, true).scaled(0.5);
  const auto* scaled = dynamic_cast<const Cylinder*>(cylinder.get());
  ASSERT_NE(scaled, nullptr);
  EXPECT_EQ(scaled->radius(), 1.0);
  EXPECT_EQ(scaled->height(), 2.5);
  const auto annulus = Annulus(1.0, 3.0, 4.0).scaled(2.0);
  EXPECT_EQ(dynamic_cast<const Annulus&>(*annulus).inner_radius(), 2.0);
  EXPECT_EQ(dynamic_cast<const Annulus&>(*annulus).outer_radius(), 6.0);
  EXPECT_EQ(dynamic_cast<const SphericalContainer&>(*SphericalContainer(2.0).scaled(3.0)).radius(), 6.0);
  EXPECT_EQ(dynamic_cast<const Box&>(*Box({1, 2, 3}).scaled(2.0)).edges(), (Vec3{2, 4, 6}));
}

TEST(Containers, BadParametersAreRejectedWithTheirNames) {
  expect_invalid([] { Cylinder(-1.5, 2.0); },
                 {"Cylinder: radius must be a finite number > 0 (got -1.5)"});
  expect_invalid([] { Cylinder(1.0, 0.0); }, {"Cylinder", "height", "0"});
  expect_invalid([] { Cylinder(NaN, 1.0); }, {"Cylinder", "radius", "nan"});
  expect_invalid([] { Cylinder(1.0, INF, true); }, {"Cylinder", "height", "inf"});
  expect_invalid([] { Annulus(3.0, 2.0, 1.0); },
                 {"Annulus: inner_radius must be < outer_radius (got 3 and 2)"});
  expect_invalid([] { Annulus(2.0, 2.0, 1.0); }, {"Annulus", "inner_radius", "outer_radius"});
  expect_invalid([] { Annulus(0.0, 2.0, 1.0); }, {"Annulus", "inner_radius", "> 0", "got 0"});
  expect_invalid([] { Annulus(1.0, INF, 1.0); }, {"Annulus", "outer_radius", "inf"});
  expect_invalid([] { Annulus(1.0, 2.0, -3.0); }, {"Annulus", "height", "-3"});
  expect_invalid([] { SphericalContainer(0.0); }, {"SphericalContainer", "radius", "got 0"});
  expect_invalid([] { SphericalContainer(-INF); }, {"SphericalContainer", "radius", "-inf"});
  expect_invalid([] { Box({1.0, -2.0, 3.0}); }, {"Box", "edge Ly", "-2"});
  expect_invalid([] { Box({0.0, 2.0, 3.0}, {true, true, true}); }, {"Box", "edge Lx", "0"});
  expect_invalid([] { Box({1.0, 2.0, NaN}); }, {"Box", "edge Lz", "nan"});
}

}  // namespace
