// Container surfaces: closed, outward, enclosing the region (closed-form volumes of the
// circumscribed/inscribed prisms), and the ASCII STL read back by io::read_stl.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <utility>

#include "pebblepack/geometry/annulus.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/conical_cylinder.h"
#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/geometry/spherical_container.h"
#include "pebblepack/geometry/triangle_mesh.h"
#include "pebblepack/io/formats/container_surface.h"
#include "pebblepack/io/formats/stl_reader.h"
#include "temp_dir.h"

namespace pebblepack::io {
namespace {

using std::numbers::pi;

core::Vec3 cross(const core::Vec3& a, const core::Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// Every directed edge once, and its reverse once: closed and consistently oriented.
void expect_closed(const SurfaceMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& f : m.faces) {
    for (int k = 0; k < 3; ++k) ++edges[{f[k], f[(k + 1) % 3]}];
  }
  for (const auto& [e, n] : edges) {
    EXPECT_EQ(n, 1);
    const auto reverse = edges.find({e.second, e.first});
    ASSERT_NE(reverse, edges.end());
    EXPECT_EQ(reverse->second, 1);
  }
}

/// Signed volume (divergence theorem): positive for outward normals.
double volume(const SurfaceMesh& m) {
  double v = 0.0;
  for (const auto& f : m.faces) {
    v += core::dot(m.vertices[f[0]], cross(m.vertices[f[1]], m.vertices[f[2]])) / 6.0;
  }
  return v;
}

TEST(ContainerSurface, BoxIsItsTwelveTriangles) {
  const SurfaceMesh m = container_surface(geometry::Box({1.0, 2.0, 3.0}));
  EXPECT_EQ(m.faces.size(), 12u);
  expect_closed(m);
  EXPECT_NEAR(volume(m), 6.0, 1e-12);
}

TEST(ContainerSurface, CylinderIsTheCircumscribedPrism) {
  const double r = 0.02, h = 0.05;
  const std::size_t n = 24;
  const SurfaceMesh m = container_surface(geometry::Cylinder(r, h), n);
  expect_closed(m);
  // Circumscribed n-gon: area n r^2 tan(pi / n).
  EXPECT_NEAR(volume(m), n * r * r * std::tan(pi / n) * h, 1e-12 * r * r * h);
  // Periodic along z: the side only (open), each side face at distance r from the axis.
  const SurfaceMesh side = container_surface(geometry::Cylinder(r, h, true), n);
  EXPECT_EQ(side.faces.size(), 2 * n);
}

TEST(ContainerSurface, ConicalCylinderIsTheCircumscribedPrismOnItsFrustum) {
  // Rings of n vertices at the radii scaled by 1 / cos(pi / n): every cross-section is the
  // circumscribed n-gon, of area k rho^2 with k = n tan(pi / n), so the volume is k / pi times the
  // vessel's (prism and frustum of similar polygons alike).
  const std::size_t n = 24;
  const double k = n * std::tan(pi / n);
  for (const double outlet : {0.004, 0.0}) {
    const geometry::ConicalCylinder vessel(0.02, 0.03, 35.0 * pi / 180.0, outlet);
    const SurfaceMesh m = container_surface(vessel, n);
    expect_closed(m);
    EXPECT_NEAR(volume(m), k / pi * vessel.volume(), 1e-12 * vessel.volume()) << outlet;
    // Every vertex lies on or outside the vessel's walls (the facets circumscribe them).
    for (const core::Vec3& v : m.vertices) {
      EXPECT_LE(vessel.signed_distance(v, nullptr), 1e-15) << v.x << " " << v.y << " " << v.z;
    }
  }
}

TEST(ContainerSurface, AnnulusIsOuterCircumscribedMinusInnerInscribed) {
  const double ri = 0.01, ro = 0.03, h = 0.02;
  const std::size_t n = 32;
  const SurfaceMesh m = container_surface(geometry::Annulus(ri, ro, h), n);
  expect_closed(m);
  const double area = n * ro * ro * std::tan(pi / n) - 0.5 * n * ri * ri * std::sin(2 * pi / n);
  EXPECT_NEAR(volume(m), area * h, 1e-12 * ro * ro * h);
}

TEST(ContainerSurface, SphereEnclosesTheSphereClosely) {
  const double r = 0.1;
  const SurfaceMesh m = container_surface(geometry::SphericalContainer(r), 96);
  expect_closed(m);
  double nearest = 1e300;
  for (const auto& f : m.faces) {
    const core::Vec3 normal = cross(m.vertices[f[1]] - m.vertices[f[0]],
                                    m.vertices[f[2]] - m.vertices[f[0]]);
    const double d = core::dot(normal, m.vertices[f[0]]) / core::norm(normal);
    EXPECT_GT(d, 0.0);  // outward
    nearest = std::min(nearest, d);
  }
  EXPECT_GE(nearest, r * (1.0 - 1e-12));
  const double exact = 4.0 / 3.0 * pi * r * r * r;
  EXPECT_GT(volume(m), exact);
  EXPECT_LT(volume(m), 1.01 * exact);
}

TEST(ContainerSurface, StlReadsBackAsTheSameSolid) {
  test::TempDir dir;
  const SurfaceMesh m = container_surface(geometry::Cylinder(0.02, 0.05), 16);
  {
    std::ofstream out(dir / "c.stl");
    write_ascii_stl(out, m, "wall");
  }
  const geometry::TriangleMesh back = read_stl(dir / "c.stl");
  EXPECT_EQ(back.faces().size(), m.faces.size());
  EXPECT_EQ(back.vertices().size(), m.vertices.size());
  EXPECT_NEAR(back.volume(), volume(m), 1e-12 * volume(m));
  // A mesh container is its own triangles.
  const SurfaceMesh again = container_surface(back);
  EXPECT_EQ(again.faces.size(), back.faces().size());
}

TEST(ContainerSurface, RejectsTooFewSegments) {
  EXPECT_THROW(container_surface(geometry::Cylinder(1, 1), 2), std::invalid_argument);
}

}  // namespace
}  // namespace pebblepack::io
