// Validation of Jodrey-Tory packings in rigid containers: for every shape, every sphere of the
// returned packing is inside the container by the shape's closed form (written here, independent
// of the geometry classes) and no two spheres overlap (O(N^2) brute force, minimum image along
// periodic axes); the faceted STL cylinder packs like the analytic one; target mode hits phi*
// exactly or ends "not reached" in bounded time; spheres too large for a container are refused.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "pebblepack/geometry/annulus.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/geometry/conical_cylinder.h"
#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/geometry/spherical_container.h"
#include "pebblepack/geometry/triangle_mesh.h"
#include "pebblepack/io/formats/stl_reader.h"
#include "pebblepack/packing/jodrey_tory.h"
#include "pebblepack/packing/packing.h"

namespace {

namespace geometry = pebblepack::geometry;
using pebblepack::core::Vec3;
using pebblepack::packing::JodreyTory;
using pebblepack::packing::JodreyToryParameters;
using pebblepack::packing::Packing;
using pebblepack::packing::PackingStatus;

constexpr double PI = std::numbers::pi;
/// Rounding allowance of the inside checks, relative to the container size.
constexpr double INSIDE_TOLERANCE = 1e-12;

/// The equal-sphere diameter that gives `fraction` with `n` spheres in `volume`.
double diameter_for(double fraction, std::size_t n, double volume) {
  return std::cbrt(6.0 * fraction * volume / (PI * static_cast<double>(n)));
}

Packing pack(const geometry::Container& container, std::size_t n, double diameter, double rate,
             std::uint64_t seed = 1, double target = 0.0) {
  JodreyToryParameters params;
  params.contraction_rate = rate;
  params.seed = seed;
  params.target_packing_fraction = target;
  JodreyTory jt(container, std::vector<double>(n, diameter), params);
  return jt.run();
}

/// Largest (r_I + r_J - d) / (r_I + r_J) over all pairs; d by minimum image along the axes
/// `periodic` with periods `edges`.
double brute_force_max_overlap(const Packing& p, std::array<bool, 3> periodic, const Vec3& edges) {
  double worst = -INFINITY;
  for (std::size_t i = 0; i < p.centres.size(); ++i) {
    for (std::size_t j = i + 1; j < p.centres.size(); ++j) {
      Vec3 d = p.centres[j] - p.centres[i];
      for (int a = 0; a < 3; ++a) {
        if (periodic[a]) d[a] -= edges[a] * std::round(d[a] / edges[a]);
      }
      const double contact = p.radii[i] + p.radii[j];
      worst = std::max(worst, (contact - pebblepack::core::norm(d)) / contact);
    }
  }
  return worst;
}

/// Checks every sphere against `inside(centre, radius)` and the pairs by brute force, and that
/// phi is the sphere volume over `volume`.
void expect_valid(const Packing& p, double volume, std::array<bool, 3> periodic, const Vec3& edges,
                  const std::function<bool(const Vec3&, double)>& inside) {
  ASSERT_FALSE(p.centres.empty());
  std::size_t outside = 0;
  double sphere_volume = 0.0;
  for (std::size_t i = 0; i < p.centres.size(); ++i) {
    if (!inside(p.centres[i], p.radii[i])) ++outside;
    sphere_volume += 4.0 / 3.0 * PI * std::pow(p.radii[i], 3);
  }
  EXPECT_EQ(outside, 0u) << "spheres crossing a wall";
  EXPECT_LE(brute_force_max_overlap(p, periodic, edges), 1e-9);
  EXPECT_NEAR(p.packing_fraction, sphere_volume / volume, 1e-12);
  EXPECT_NEAR(p.container_volume, volume, 1e-12 * volume);
}

/// Inside [lo, hi] along a walled axis for a sphere of radius r.
bool within(double x, double r, double lo, double hi) {
  const double slack = INSIDE_TOLERANCE * (hi - lo);
  return x - r >= lo - slack && x + r <= hi + slack;
}

TEST(ContainerPacking, WalledBox) {
  const Vec3 L{10.0, 8.0, 6.0};
  const geometry::Box box(L);
  const Packing p = pack(box, 600, diameter_for(0.6, 600, box.volume()), 1e-2);
  expect_valid(p, L.x * L.y * L.z, {false, false, false}, L, [&](const Vec3& c, double r) {
    return within(c.x, r, 0, L.x) && within(c.y, r, 0, L.y) && within(c.z, r, 0, L.z);
  });
  EXPECT_EQ(p.status, PackingStatus::converged);
  EXPECT_GT(p.packing_fraction, 0.5);
  EXPECT_LT(p.packing_fraction, 0.64);
}

TEST(ContainerPacking, SlabBetweenPlates) {
  const Vec3 L{8.0, 8.0, 5.0};
  const geometry::Box slab(L, {true, true, false});
  const Packing p = pack(slab, 600, diameter_for(0.6, 600, slab.volume()), 1e-2);
  expect_valid(p, L.x * L.y * L.z, {true, true, false}, L, [&](const Vec3& c, double r) {
    return c.x >= 0 && c.x < L.x && c.y >= 0 && c.y < L.y && within(c.z, r, 0, L.z);
  });
  EXPECT_GT(p.packing_fraction, 0.52);
}

TEST(ContainerPacking, FixedSizePeriodicBoxKeepsItsSize) {
  const Vec3 L{6.0, 6.0, 6.0};
  const geometry::Box box(L, {true, true, true});
  const double d = diameter_for(0.6, 500, box.volume());
  const Packing p = pack(box, 500, d, 1e-2);
  expect_valid(p, L.x * L.y * L.z, {true, true, true}, L,
               [&](const Vec3& c, double) { return c.x >= 0 && c.x < L.x && c.z < L.z; });
  // No walls: the container stays, the diameters follow phi.
  EXPECT_NEAR(p.diameter_scale, std::cbrt(p.packing_fraction / 0.6), 1e-12);
}

bool inside_cylinder(const Vec3& c, double r, double radius, double height, bool periodic_z) {
  const double rho = std::hypot(c.x, c.y);
  const bool side = rho + r <= radius * (1.0 + INSIDE_TOLERANCE);
  return side && (periodic_z ? c.z >= 0 && c.z < height : within(c.z, r, 0, height));
}

TEST(ContainerPacking, Cylinder) {
  const double R = 10.0, H = 20.0;
  const geometry::Cylinder cylinder(R, H);
  const Packing p = pack(cylinder, 800, diameter_for(0.6, 800, cylinder.volume()), 1e-2);
  expect_valid(p, PI * R * R * H, {false, false, false}, {2 * R, 2 * R, H},
               [&](const Vec3& c, double r) { return inside_cylinder(c, r, R, H, false); });
  EXPECT_GT(p.packing_fraction, 0.5);
}

TEST(ContainerPacking, LongTubeWithPeriodicEnds) {
  const double R = 5.0, H = 20.0;
  const geometry::Cylinder tube(R, H, true);
  const Packing p = pack(tube, 600, diameter_for(0.6, 600, tube.volume()), 1e-2);
  expect_valid(p, PI * R * R * H, {false, false, true}, {2 * R, 2 * R, H},
               [&](const Vec3& c, double r) { return inside_cylinder(c, r, R, H, true); });
}

bool inside_annulus(const Vec3& c, double r, double ri, double ro, double height, bool periodic) {
  const double rho = std::hypot(c.x, c.y);
  const bool radial =
      rho - r >= ri * (1.0 - INSIDE_TOLERANCE) && rho + r <= ro * (1.0 + INSIDE_TOLERANCE);
  return radial && (periodic ? c.z >= 0 && c.z < height : within(c.z, r, 0, height));
}

TEST(ContainerPacking, Annulus) {
  const double ri = 4.0, ro = 9.0, H = 8.0;
  const geometry::Annulus annulus(ri, ro, H);
  const Packing p = pack(annulus, 700, diameter_for(0.6, 700, annulus.volume()), 1e-2);
  expect_valid(p, PI * (ro * ro - ri * ri) * H, {false, false, false}, {2 * ro, 2 * ro, H},
               [&](const Vec3& c, double r) { return inside_annulus(c, r, ri, ro, H, false); });
  EXPECT_GT(p.packing_fraction, 0.48);
}

TEST(ContainerPacking, NarrowAnnulusStartsFromTheLargestRadiusThatFits) {
  // A gap of 2.2 for diameter 2: the phi_n = 1 start radius would not fit, the start is limited.
  const double ri = 10.0, ro = 12.2, H = 12.0;
  const geometry::Annulus annulus(ri, ro, H, true);
  const Packing p = pack(annulus, 250, 2.0 * std::cbrt(0.5 * annulus.volume() / (250 * 4.18879)),
                         1e-2);
  EXPECT_LT(p.initial_nominal_packing_fraction, 1.0);
  expect_valid(p, PI * (ro * ro - ri * ri) * H, {false, false, true}, {2 * ro, 2 * ro, H},
               [&](const Vec3& c, double r) { return inside_annulus(c, r, ri, ro, H, true); });
}

TEST(ContainerPacking, SpheresTooLargeForTheGapAreRefused) {
  const geometry::Annulus annulus(10.0, 11.0, 20.0);
  JodreyToryParameters params;
  try {
    JodreyTory jt(annulus, std::vector<double>(100, 1.5), params);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot fit"), std::string::npos) << e.what();
  }
}

TEST(ContainerPacking, CylinderWithAConicalBottom) {
  // Inside: clear of the outlet plate, the lid and the side, and at least r inside the cone's
  // surface, the line rho = r_o + z tan(alpha) at distance (r_o - rho) cos(alpha) + z sin(alpha)
  // (the vessel is convex: a ball is inside when it clears each of the four walls' surfaces).
  const double R = 10.0, H = 8.0, r_o = 3.0, alpha = 40.0 * PI / 180.0;
  const geometry::ConicalCylinder vessel(R, H, alpha, r_o);
  const double top = vessel.total_height();
  const double closed_form = PI * R * R * H + PI * vessel.cone_height() * (R * R + R * r_o + r_o * r_o) / 3.0;
  const Packing p = pack(vessel, 800, diameter_for(0.56, 800, closed_form), 1e-3, 3, 0.56);
  EXPECT_EQ(p.status, PackingStatus::target_reached);
  expect_valid(p, closed_form, {false, false, false}, {2 * R, 2 * R, top},
               [&](const Vec3& c, double r) {
                 const double rho = std::hypot(c.x, c.y);
                 const double slack = INSIDE_TOLERANCE * top;
                 return rho + r <= R + slack && within(c.z, r, 0.0, top) &&
                        (r_o - rho) * std::cos(alpha) + c.z * std::sin(alpha) >= r - slack;
               });
  EXPECT_NEAR(p.packing_fraction, 0.56, 1e-12);
}

TEST(ContainerPacking, SphericalContainer) {
  const double R = 8.0;
  const geometry::SphericalContainer sphere(R);
  const Packing p = pack(sphere, 700, diameter_for(0.6, 700, sphere.volume()), 1e-2);
  expect_valid(p, 4.0 / 3.0 * PI * R * R * R, {false, false, false}, {2 * R, 2 * R, 2 * R},
               [&](const Vec3& c, double r) {
                 return pebblepack::core::norm(c) + r <= R * (1.0 + INSIDE_TOLERANCE);
               });
}

std::filesystem::path example_mesh(const char* name) {
  return std::filesystem::path(PEBBLEPACK_SOURCE_DIR) / "examples" / "meshes" / name;
}

/// Inside the regular `segments`-gon prism of circumradius `radius` (vertices at angles
/// 2 pi k / segments), 0 <= z <= height: the faceted cylinder of scripts/make_example_meshes.py.
bool inside_polygon_prism(const Vec3& c, double r, double radius, double height, int segments) {
  const double apothem = radius * std::cos(PI / segments);
  for (int k = 0; k < segments; ++k) {
    const double angle = 2.0 * PI * (k + 0.5) / segments;  // outward normal of edge k
    if (c.x * std::cos(angle) + c.y * std::sin(angle) + r > apothem * (1.0 + INSIDE_TOLERANCE)) {
      return false;
    }
  }
  return within(c.z, r, 0, height);
}

TEST(ContainerPacking, FacetedStlCylinderPacksLikeTheAnalyticOne) {
  const geometry::TriangleMesh mesh = pebblepack::io::read_stl(example_mesh("faceted_cylinder.stl"));
  const double R = 10.0, H = 20.0;
  const geometry::Cylinder cylinder(R, H);
  const std::size_t n = 1500;
  double phi_mesh = 0.0, phi_cylinder = 0.0;
  const int seeds = 2;
  for (int seed = 1; seed <= seeds; ++seed) {
    // The same sphere size relative to each container.
    const Packing pm = pack(mesh, n, diameter_for(0.6, n, mesh.volume()), 2e-3, seed);
    const Packing pc = pack(cylinder, n, diameter_for(0.6, n, cylinder.volume()), 2e-3, seed);
    expect_valid(pm, mesh.volume(), {false, false, false}, {2 * R, 2 * R, H},
                 [&](const Vec3& c, double r) { return inside_polygon_prism(c, r, R, H, 128); });
    phi_mesh += pm.packing_fraction / seeds;
    phi_cylinder += pc.packing_fraction / seeds;
  }
  EXPECT_NEAR(phi_mesh, phi_cylinder, 0.01);
}

/// Inside the L prism of scripts/make_example_meshes.py: the square [0,30]^2 without
/// (15,30]^2, 0 <= z <= 15.
bool inside_l_prism(const Vec3& c, double r) {
  if (!within(c.x, r, 0, 30) || !within(c.y, r, 0, 30) || !within(c.z, r, 0, 15)) return false;
  const double dx = std::max(15.0 - c.x, 0.0);
  const double dy = std::max(15.0 - c.y, 0.0);
  return std::hypot(dx, dy) >= r * (1.0 - 1e-12);  // clear of the notch
}

TEST(ContainerPacking, NonConvexLPrismFromStl) {
  const geometry::TriangleMesh mesh = pebblepack::io::read_stl(example_mesh("l_prism.stl"));
  ASSERT_NEAR(mesh.volume(), 3.0 * 15.0 * 15.0 * 15.0, 1e-9);
  const Packing p = pack(mesh, 900, diameter_for(0.6, 900, mesh.volume()), 1e-2);
  expect_valid(p, mesh.volume(), {false, false, false}, {30, 30, 15}, inside_l_prism);
}

TEST(ContainerPacking, TargetModeHitsThePackingFractionExactly) {
  const geometry::Cylinder cylinder(10.0, 20.0);
  const std::size_t n = 800;
  const double d = diameter_for(0.55, n, cylinder.volume());
  const Packing p = pack(cylinder, n, d, 1e-3, 3, 0.55);
  EXPECT_EQ(p.status, PackingStatus::target_reached);
  EXPECT_NEAR(p.packing_fraction, 0.55, 1e-9 * 0.55);
  EXPECT_NEAR(p.diameter_scale, 1.0, 1e-9);  // the requested size gives phi* exactly
  expect_valid(p, cylinder.volume(), {false, false, false}, {20, 20, 20},
               [&](const Vec3& c, double r) { return inside_cylinder(c, r, 10, 20, false); });
}

TEST(ContainerPacking, TargetModeInAPeriodicBox) {
  const Packing p = pack(geometry::PeriodicBox(), 500, 1.0, 1e-3, 2, 0.6);
  EXPECT_EQ(p.status, PackingStatus::target_reached);
  EXPECT_NEAR(p.packing_fraction, 0.6, 1e-9 * 0.6);
  EXPECT_DOUBLE_EQ(p.radii.front(), 0.5);
  EXPECT_LE(brute_force_max_overlap(p, {true, true, true}, p.box_edges), 1e-9);
}

TEST(ContainerPacking, UnreachableTargetEndsNotReachedInBoundedTime) {
  // 0.70 is far beyond random close packing of equal spheres: the run must give up, with the
  // best overlap-free state, after a bounded number of iterations.
  const geometry::Cylinder cylinder(6.0, 12.0);
  const std::size_t n = 300;
  const Packing p = pack(cylinder, n, diameter_for(0.70, n, cylinder.volume()), 1e-2, 1, 0.70);
  EXPECT_EQ(p.status, PackingStatus::not_reached);
  EXPECT_LT(p.packing_fraction, 0.66);
  EXPECT_GT(p.packing_fraction, 0.4);
  EXPECT_LT(p.iterations, 10'000'000u);
  expect_valid(p, cylinder.volume(), {false, false, false}, {12, 12, 12},
               [&](const Vec3& c, double r) { return inside_cylinder(c, r, 6, 12, false); });
}

TEST(ContainerPacking, SameSeedSameCylinderPacking) {
  const geometry::Cylinder cylinder(6.0, 10.0);
  const double d = diameter_for(0.6, 300, cylinder.volume());
  const Packing a = pack(cylinder, 300, d, 1e-2, 5);
  const Packing b = pack(cylinder, 300, d, 1e-2, 5);
  ASSERT_EQ(a.centres.size(), b.centres.size());
  for (std::size_t i = 0; i < a.centres.size(); ++i) {
    EXPECT_EQ(a.centres[i].x, b.centres[i].x);
    EXPECT_EQ(a.centres[i].z, b.centres[i].z);
  }
  EXPECT_EQ(a.iterations, b.iterations);
}

}  // namespace
