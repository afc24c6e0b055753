#include "pebblepack/analysis/voronoi.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "pebblepack/core/random.h"
#include "pebblepack/geometry/annulus.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/geometry/spherical_container.h"
#include "pebblepack/geometry/triangle_mesh.h"

namespace pebblepack::analysis {
namespace {

using core::Vec3;
constexpr double PI = std::numbers::pi;

double sum(const std::vector<double>& values) {
  double s = 0.0;
  for (double v : values) s += v;
  return s;
}

// Random sequential addition: `count` non-overlapping spheres of radius r or r/2 (alternating),
// each clear of the walls, placed by rejection (brute-force overlap test, minimum image); keep
// the packing fraction well below the RSA jamming limit.
Spheres random_spheres(const geometry::Container& container, int count, double r,
                       std::uint64_t seed) {
  core::RandomEngine engine(seed);
  Spheres s;
  const std::array<bool, 3> periodic = container.periodic_axes();
  const Vec3 edges = container.bounding_box().extent();
  for (int attempt = 0; static_cast<int>(s.centres.size()) < count; ++attempt) {
    if (attempt > 1000000) throw std::runtime_error("random_spheres: too dense");
    const double radius = s.centres.size() % 2 == 0 ? r : 0.5 * r;
    const Vec3 p = container.sample_interior(engine, radius);
    bool clear = true;
    for (std::size_t j = 0; j < s.centres.size() && clear; ++j) {
      Vec3 d = p - s.centres[j];
      for (int axis = 0; axis < 3; ++axis) {
        if (periodic[axis]) d[axis] -= edges[axis] * std::nearbyint(d[axis] / edges[axis]);
      }
      clear = norm(d) >= radius + s.radii[j];
    }
    if (!clear) continue;
    s.centres.push_back(p);
    s.radii.push_back(radius);
  }
  return s;
}

TEST(Voronoi, PeriodicBoxVolumesSumToTheBoxVolume) {
  const geometry::PeriodicBox box(Vec3{3.0, 4.0, 5.0});
  const Spheres s = random_spheres(box, 600, 0.18, 1);
  const Voronoi v = voronoi(s, box);
  ASSERT_EQ(v.cell_volume.size(), s.centres.size());
  EXPECT_TRUE(v.exact_walls);
  EXPECT_NEAR(v.total_volume, box.volume(), 1e-9 * box.volume());
  EXPECT_DOUBLE_EQ(v.total_volume, sum(v.cell_volume));
  for (double c : v.cell_volume) EXPECT_GT(c, 0.0);
}

TEST(Voronoi, CentresOutsideOnePeriodAreWrapped) {
  const geometry::PeriodicBox box(Vec3{2.0, 2.0, 2.0});
  Spheres s = random_spheres(box, 100, 0.15, 2);
  const Voronoi inside = voronoi(s, box);
  for (std::size_t i = 0; i < s.centres.size(); i += 3) s.centres[i] += Vec3{-2.0, 4.0, 6.0};
  const Voronoi shifted = voronoi(s, box);
  for (std::size_t i = 0; i < s.centres.size(); ++i) {
    EXPECT_NEAR(shifted.cell_volume[i], inside.cell_volume[i], 1e-12);
  }
}

TEST(Voronoi, WalledBoxVolumesSumToTheBoxVolume) {
  const geometry::Box box(Vec3{3.0, 2.0, 2.5});
  Spheres s = random_spheres(box, 400, 0.15, 3);
  // Centres on the walls themselves (spheres that cross the wall are still tessellated).
  s.centres.push_back(Vec3{3.0, 1.0, 2.5});
  s.radii.push_back(0.01);
  s.centres.push_back(Vec3{0.0, 0.0, 0.0});
  s.radii.push_back(0.01);
  const Voronoi v = voronoi(s, box);
  EXPECT_TRUE(v.exact_walls);
  EXPECT_NEAR(v.total_volume, box.volume(), 1e-12 * box.volume());
  for (double c : v.cell_volume) EXPECT_GT(c, 0.0);
}

TEST(Voronoi, MixedPeriodicBoxesSumToTheBoxVolume) {
  const std::array<std::array<bool, 3>, 3> cases = {
      {{true, true, false}, {false, true, false}, {true, false, true}}};
  std::uint64_t seed = 10;
  for (const auto& periodic : cases) {
    const geometry::Box box(Vec3{2.5, 3.0, 2.0}, periodic);
    const Spheres s = random_spheres(box, 400, 0.15, seed++);
    const Voronoi v = voronoi(s, box);
    EXPECT_TRUE(v.exact_walls);
    EXPECT_NEAR(v.total_volume, box.volume(), 1e-9 * box.volume());
  }
}

TEST(Voronoi, SimpleCubicLatticeGivesCubicCells) {
  // n^3 equal spheres on a simple cubic lattice of spacing a: every cell is the cube a^3, in a
  // periodic box and in a walled box whose walls lie half a spacing beyond the outer layer.
  const int n = 5;
  const double a = 0.7;
  Spheres s;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        s.centres.push_back(Vec3{(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a});
        s.radii.push_back(0.5 * a);
      }
    }
  }
  const geometry::PeriodicBox periodic(Vec3{n * a, n * a, n * a});
  const geometry::Box walled(Vec3{n * a, n * a, n * a});
  for (const geometry::Container* c : {static_cast<const geometry::Container*>(&periodic),
                                       static_cast<const geometry::Container*>(&walled)}) {
    const Voronoi v = voronoi(s, *c);
    for (std::size_t i = 0; i < s.centres.size(); ++i) {
      EXPECT_NEAR(v.cell_volume[i], a * a * a, 1e-12);
      EXPECT_NEAR(v.local_packing_fraction[i], PI / 6.0, 1e-12);
    }
  }
}

TEST(Voronoi, SingleSphereInAPeriodicBoxOwnsTheBox) {
  const geometry::PeriodicBox box(Vec3{1.0, 2.0, 3.0});
  const Spheres s{{Vec3{0.2, 1.9, 0.1}}, {0.3}};
  const Voronoi v = voronoi(s, box);
  EXPECT_NEAR(v.cell_volume[0], 6.0, 1e-12);
}

TEST(Voronoi, RadicalPlaneOfTwoSpheresInAWalledBox) {
  // Power distance |p - c|^2 - r^2 equal for both spheres on the plane x = x1 + t with
  // t = (D^2 + r1^2 - r2^2) / (2 D), D = x2 - x1 (not the midpoint when r1 != r2).
  const double lx = 4.0, ly = 1.5, lz = 2.0;
  const geometry::Box box(Vec3{lx, ly, lz});
  const double x1 = 1.0, x2 = 2.5, r1 = 0.9, r2 = 0.4;
  const Spheres s{{Vec3{x1, 0.6, 1.1}, Vec3{x2, 0.9, 0.8}}, {r1, r2}};
  const Spheres line{{Vec3{x1, 0.75, 1.0}, Vec3{x2, 0.75, 1.0}}, {r1, r2}};
  const double dd = x2 - x1;
  const double plane = x1 + (dd * dd + r1 * r1 - r2 * r2) / (2.0 * dd);
  const Voronoi v = voronoi(line, box);
  EXPECT_NEAR(v.cell_volume[0], plane * ly * lz, 1e-12);
  EXPECT_NEAR(v.cell_volume[1], (lx - plane) * ly * lz, 1e-12);
  const double sphere1 = 4.0 / 3.0 * PI * r1 * r1 * r1;
  EXPECT_NEAR(v.local_packing_fraction[0], sphere1 / (plane * ly * lz), 1e-12);
  // An off-axis pair: the cells still fill the box exactly.
  const Voronoi w = voronoi(s, box);
  EXPECT_NEAR(w.total_volume, box.volume(), 1e-12);
}

TEST(Voronoi, CylinderTotalWithinTheStatedWallError) {
  // The cells keep at most a shell of depth tol = VORONOI_WALL_TOLERANCE * mean diameter outside
  // the curved wall, and every tangent plane keeps the whole inside: V <= total <= V + shell.
  const double radius = 2.0, height = 3.0;
  for (bool periodic_z : {false, true}) {
    const geometry::Cylinder cylinder(radius, height, periodic_z);
    const Spheres s = random_spheres(cylinder, 400, 0.2, periodic_z ? 21 : 20);
    const Voronoi v = voronoi(s, cylinder);
    EXPECT_FALSE(v.exact_walls);
    const double tol = VORONOI_WALL_TOLERANCE * mean_diameter(s);
    const double shell = PI * ((radius + tol) * (radius + tol) - radius * radius) * height;
    EXPECT_GE(v.total_volume, cylinder.volume() * (1.0 - 1e-12));
    EXPECT_LE(v.total_volume, cylinder.volume() + shell);
  }
}

TEST(Voronoi, SphereContainerTotalWithinTheStatedWallError) {
  const double radius = 2.0;
  const geometry::SphericalContainer sphere(radius);
  const Spheres s = random_spheres(sphere, 350, 0.2, 30);
  const Voronoi v = voronoi(s, sphere);
  const double tol = VORONOI_WALL_TOLERANCE * mean_diameter(s);
  const double shell = 4.0 / 3.0 * PI * (std::pow(radius + tol, 3) - std::pow(radius, 3));
  EXPECT_FALSE(v.exact_walls);
  EXPECT_GE(v.total_volume, sphere.volume() * (1.0 - 1e-12));
  EXPECT_LE(v.total_volume, sphere.volume() + shell);
}

TEST(Voronoi, AnnulusTotalWithinTheStatedWallError) {
  // Outer wall as for the cylinder. The inner wall cuts each cell by one tangent plane, which
  // loses the sagitta t^2 / (2 R_i) between that plane and the inner cylinder across the cell's
  // width: per unit height pi w^2 / 3 for cells of half-width w along the wall, whatever R_i.
  // Bounded here with w = 1.5 sphere spacings.
  const double inner = 1.5, outer = 3.0, height = 2.0;
  const geometry::Annulus annulus(inner, outer, height);
  const Spheres s = random_spheres(annulus, 450, 0.2, 40);
  const Voronoi v = voronoi(s, annulus);
  const double tol = VORONOI_WALL_TOLERANCE * mean_diameter(s);
  const double outer_shell = PI * ((outer + tol) * (outer + tol) - outer * outer) * height;
  const double w = 1.5 * std::cbrt(annulus.volume() / 450.0);
  const double inner_loss = PI * w * w / 3.0 * height;
  EXPECT_FALSE(v.exact_walls);
  EXPECT_LE(v.total_volume, annulus.volume() + outer_shell);
  EXPECT_LT(v.total_volume, annulus.volume());  // the inner wall only removes
  EXPECT_GE(v.total_volume, annulus.volume() - inner_loss);
  RecordProperty("relative_error", std::to_string(v.total_volume / annulus.volume() - 1.0));
}

// The closed mesh of the polygon `outline` (counter-clockwise, fan-triangulable from its first
// vertex) extruded over 0 <= z <= height.
geometry::TriangleMesh extrusion(const std::vector<std::array<double, 2>>& outline,
                                 double height) {
  std::vector<Vec3> vertices;
  std::vector<geometry::TriangleMesh::Face> faces;
  const auto n = static_cast<std::uint32_t>(outline.size());
  for (const auto& p : outline) {
    vertices.push_back(Vec3{p[0], p[1], 0.0});
    vertices.push_back(Vec3{p[0], p[1], height});
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t b0 = 2 * i, t0 = b0 + 1, b1 = 2 * ((i + 1) % n), t1 = b1 + 1;
    faces.push_back({b0, b1, t1});
    faces.push_back({b0, t1, t0});
  }
  for (std::uint32_t i = 1; i + 1 < n; ++i) {
    faces.push_back({0, 2 * (i + 1), 2 * i});  // bottom, seen from below
    faces.push_back({1, 2 * i + 1, 2 * (i + 1) + 1});
  }
  return geometry::TriangleMesh(vertices, faces);
}

geometry::TriangleMesh prism(int sides, double radius, double height) {
  std::vector<std::array<double, 2>> outline;
  for (int i = 0; i < sides; ++i) {
    const double t = 2.0 * PI * i / sides;
    outline.push_back({radius * std::cos(t), radius * std::sin(t)});
  }
  return extrusion(outline, height);
}

TEST(Voronoi, ConvexMeshTotalWithinTheStatedWallError) {
  // For a convex mesh every tangent plane at a nearest surface point supports the region, so
  // the bound of the analytic walls holds: V <= total <= V + area * tol (a slab over the
  // surface, slightly more at the edges: allow twice that).
  const geometry::TriangleMesh mesh = prism(24, 2.0, 3.0);
  const Spheres s = random_spheres(mesh, 500, 0.2, 50);
  const Voronoi v = voronoi(s, mesh);
  const double tol = VORONOI_WALL_TOLERANCE * mean_diameter(s);
  const double side = 2.0 * 2.0 * std::sin(PI / 24.0);
  const double area = 24.0 * side * 3.0 + 2.0 * mesh.volume() / 3.0;
  EXPECT_FALSE(v.exact_walls);
  EXPECT_GE(v.total_volume, mesh.volume() * (1.0 - 1e-12));
  EXPECT_LE(v.total_volume, mesh.volume() + 2.0 * area * tol);
}

TEST(Voronoi, NonConvexMeshLosesOnlyNearTheReflexEdge) {
  // An L-shaped prism: its reflex edge (length 1.5) is the only place where a tangent plane can
  // cut away inside space or miss outside space, a wedge no wider than a cell (about a sphere
  // spacing s ~ 0.34 here) along it, so the error stays below length * s^2 (1.7 % of V here;
  // measured -0.06 %).
  const geometry::TriangleMesh mesh =
      extrusion({{0.0, 0.0}, {3.0, 0.0}, {3.0, 1.5}, {1.5, 1.5}, {1.5, 3.0}, {0.0, 3.0}}, 1.5);
  const Spheres s = random_spheres(mesh, 250, 0.15, 70);
  const Voronoi v = voronoi(s, mesh);
  const double spacing = std::cbrt(mesh.volume() / 250.0);
  const double bound = 1.5 * spacing * spacing;
  EXPECT_NEAR(v.total_volume, mesh.volume(), bound);
  for (double c : v.cell_volume) EXPECT_GT(c, 0.0);
}

TEST(Voronoi, LocalPackingFractionIsSphereOverCellVolume) {
  const geometry::Box box(Vec3{2.0, 2.0, 2.0}, {true, false, false});
  const Spheres s = random_spheres(box, 100, 0.2, 60);
  const Voronoi v = voronoi(s, box);
  for (std::size_t i = 0; i < s.centres.size(); ++i) {
    const double r = s.radii[i];
    EXPECT_DOUBLE_EQ(v.local_packing_fraction[i], 4.0 / 3.0 * PI * r * r * r / v.cell_volume[i]);
    EXPECT_GT(v.local_packing_fraction[i], 0.0);
    EXPECT_LT(v.local_packing_fraction[i], 1.0);  // non-overlapping spheres fit their cells
  }
}

TEST(Voronoi, EmptyPackingGivesNoCells) {
  const geometry::Box box(Vec3{1.0, 1.0, 1.0});
  const Voronoi v = voronoi(Spheres{}, box);
  EXPECT_TRUE(v.cell_volume.empty());
  EXPECT_EQ(v.total_volume, 0.0);
}

TEST(Voronoi, RejectsBadInput) {
  const geometry::Cylinder cylinder(1.0, 1.0);
  EXPECT_THROW(voronoi(Spheres{{Vec3{0.9, 0.9, 0.5}}, {0.1}}, cylinder), std::invalid_argument);
  EXPECT_THROW(voronoi(Spheres{{Vec3{0.0, 0.0, 0.5}}, {}}, cylinder), std::invalid_argument);
  EXPECT_THROW(voronoi(Spheres{{Vec3{0.0, 0.0, 0.5}}, {-1.0}}, cylinder), std::invalid_argument);
  try {
    voronoi(Spheres{{Vec3{0.0, 0.0, 1.5}}, {0.1}}, cylinder);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inside the container"), std::string::npos);
  }
}

}  // namespace
}  // namespace pebblepack::analysis
