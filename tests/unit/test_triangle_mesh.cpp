// Tests of TriangleMesh: volume, wall distance and normal against closed forms (box, octahedron,
// faceted cylinder), distances against brute force over every face with the side of the surface
// from a ray-parity count, push_inside and sample_interior checked the same way (convex corners of
// a box, the re-entrant edge of an L prism), and the rejection of defective meshes.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "pebblepack/core/random.h"
#include "pebblepack/geometry/triangle_mesh.h"

namespace {

using pebblepack::core::make_random_engine;
using pebblepack::core::RandomEngine;
using pebblepack::core::uniform01;
using pebblepack::core::Vec3;
using pebblepack::geometry::TriangleMesh;
using Face = TriangleMesh::Face;

constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

struct MeshData {
  std::vector<Vec3> vertices;
  std::vector<Face> faces;
};

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

double uniform(RandomEngine& engine, double low, double high) {
  return low + (high - low) * uniform01(engine);
}

Vec3 uniform_point(RandomEngine& engine, const Vec3& low, const Vec3& high) {
  const double x = uniform(engine, low.x, high.x);
  const double y = uniform(engine, low.y, high.y);
  const double z = uniform(engine, low.z, high.z);
  return {x, y, z};
}

Vec3 unit_vector(RandomEngine& engine) {
  for (;;) {
    const Vec3 v = uniform_point(engine, {-1, -1, -1}, {1, 1, 1});
    const double n = norm(v);
    if (n > 0.1 && n <= 1.0) return v * (1.0 / n);
  }
}

/// Turns every face of a convex mesh so that its normal points away from `centre`.
void orient_convex(MeshData& mesh, const Vec3& centre) {
  for (Face& f : mesh.faces) {
    const Vec3& a = mesh.vertices[f[0]];
    const Vec3& b = mesh.vertices[f[1]];
    const Vec3& c = mesh.vertices[f[2]];
    if (dot(cross(b - a, c - a), (a + b + c) * (1.0 / 3.0) - centre) < 0.0) std::swap(f[1], f[2]);
  }
}

/// The box [low, high] as 8 vertices (index x + 2y + 4z of the corner bits) and 12 faces.
MeshData box_mesh(const Vec3& low, const Vec3& high) {
  MeshData mesh;
  for (std::uint32_t i = 0; i < 8; ++i) {
    mesh.vertices.push_back(
        {(i & 1) ? high.x : low.x, (i & 2) ? high.y : low.y, (i & 4) ? high.z : low.z});
  }
  for (int axis = 0; axis < 3; ++axis) {
    for (std::uint32_t side = 0; side < 2; ++side) {
      const std::uint32_t b = 1u << ((axis + 1) % 3);
      const std::uint32_t c = 1u << ((axis + 2) % 3);
      const std::uint32_t base = side << axis;
      mesh.faces.push_back({base, base + b, base + b + c});
      mesh.faces.push_back({base, base + b + c, base + c});
    }
  }
  orient_convex(mesh, (low + high) * 0.5);
  return mesh;
}

/// |x| + |y| + |z| <= a.
MeshData octahedron_mesh(double a) {
  MeshData mesh;
  mesh.vertices = {{a, 0, 0}, {-a, 0, 0}, {0, a, 0}, {0, -a, 0}, {0, 0, a}, {0, 0, -a}};
  for (std::uint32_t sx = 0; sx < 2; ++sx) {
    for (std::uint32_t sy = 0; sy < 2; ++sy) {
      for (std::uint32_t sz = 0; sz < 2; ++sz) mesh.faces.push_back({sx, 2 + sy, 4 + sz});
    }
  }
  orient_convex(mesh, {0, 0, 0});
  return mesh;
}

/// Regular n-gon prism of circumradius r about the z axis, 0 <= z <= h, caps fanned from their
/// centres; faces written outward by construction.
MeshData faceted_cylinder_mesh(double r, double h, std::uint32_t n) {
  MeshData mesh;
  for (std::uint32_t z = 0; z < 2; ++z) {
    for (std::uint32_t k = 0; k < n; ++k) {
      const double angle = 2.0 * std::numbers::pi * k / n;
      mesh.vertices.push_back({r * std::cos(angle), r * std::sin(angle), z * h});
    }
  }
  mesh.vertices.push_back({0, 0, 0});
  mesh.vertices.push_back({0, 0, h});
  const std::uint32_t bottom = 2 * n;
  const std::uint32_t top = 2 * n + 1;
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t next = (k + 1) % n;
    mesh.faces.push_back({k, next, n + next});
    mesh.faces.push_back({k, n + next, n + k});
    mesh.faces.push_back({bottom, next, k});
    mesh.faces.push_back({top, n + k, n + next});
  }
  return mesh;
}

/// [0,30]^2 minus [15,30]^2, extruded over 0 <= z <= 15: the re-entrant edge is x = y = 15.
MeshData l_prism_mesh() {
  const std::array<std::array<double, 2>, 6> footprint{
      {{0, 0}, {30, 0}, {30, 15}, {15, 15}, {15, 30}, {0, 30}}};
  MeshData mesh;
  for (std::uint32_t z = 0; z < 2; ++z) {
    for (const auto& p : footprint) mesh.vertices.push_back({p[0], p[1], 15.0 * z});
  }
  for (std::uint32_t k = 0; k < 6; ++k) {
    const std::uint32_t next = (k + 1) % 6;
    mesh.faces.push_back({k, next, 6 + next});
    mesh.faces.push_back({k, 6 + next, 6 + k});
  }
  const std::uint32_t reflex = 3;  // caps fanned from the re-entrant corner
  for (std::uint32_t k = 1; k < 5; ++k) {
    const std::uint32_t a = (reflex + k) % 6;
    const std::uint32_t b = (reflex + k + 1) % 6;
    mesh.faces.push_back({6 + reflex, 6 + a, 6 + b});
    mesh.faces.push_back({reflex, b, a});
  }
  return mesh;
}

/// The regular tetrahedron with vertices (1,1,1), (1,-1,-1), (-1,1,-1), (-1,-1,1): inradius
/// 1/sqrt(3), dihedral angles of 70.5 degrees.
MeshData tetrahedron_mesh() {
  MeshData mesh;
  mesh.vertices = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  mesh.faces = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  orient_convex(mesh, {0, 0, 0});
  return mesh;
}

/// The triangle (0,0), (10,0), (10,1.76) (an acute corner of 10 degrees at the origin) extruded
/// over 0 <= z <= 3.
MeshData wedge_mesh() {
  MeshData mesh;
  const std::array<std::array<double, 2>, 3> footprint{{{0, 0}, {10, 0}, {10, 1.76}}};
  for (std::uint32_t z = 0; z < 2; ++z) {
    for (const auto& p : footprint) mesh.vertices.push_back({p[0], p[1], 3.0 * z});
  }
  for (std::uint32_t k = 0; k < 3; ++k) {
    const std::uint32_t next = (k + 1) % 3;
    mesh.faces.push_back({k, next, 3 + next});
    mesh.faces.push_back({k, 3 + next, 3 + k});
  }
  mesh.faces.push_back({3, 4, 5});
  mesh.faces.push_back({0, 2, 1});
  return mesh;
}

TriangleMesh build(const MeshData& data) { return TriangleMesh(data.vertices, data.faces); }

// ---- brute force, independent of the library's algorithms ----

double segment_distance2(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
  return norm2(p - (a + t * ab));
}

/// Projection onto the plane if it falls inside the triangle, else the nearest edge.
double triangle_distance2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = cross(b - a, c - a);
  const Vec3 q = p - n * (dot(p - a, n) / dot(n, n));
  if (dot(cross(b - a, q - a), n) >= 0.0 && dot(cross(c - b, q - b), n) >= 0.0 &&
      dot(cross(a - c, q - c), n) >= 0.0) {
    return norm2(p - q);
  }
  return std::min(
      {segment_distance2(p, a, b), segment_distance2(p, b, c), segment_distance2(p, c, a)});
}

double brute_distance(const TriangleMesh& mesh, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Face& f : mesh.faces()) {
    best = std::min(best, triangle_distance2(p, mesh.vertices()[f[0]], mesh.vertices()[f[1]],
                                             mesh.vertices()[f[2]]));
  }
  return std::sqrt(best);
}

/// Odd number of crossings of a ray in a fixed generic direction (Moller-Trumbore).
bool ray_parity_inside(const TriangleMesh& mesh, const Vec3& p) {
  const Vec3 direction = Vec3{0.5773, 0.3178, 0.7517} * (1.0 / norm(Vec3{0.5773, 0.3178, 0.7517}));
  int crossings = 0;
  for (const Face& f : mesh.faces()) {
    const Vec3& a = mesh.vertices()[f[0]];
    const Vec3 e1 = mesh.vertices()[f[1]] - a;
    const Vec3 e2 = mesh.vertices()[f[2]] - a;
    const Vec3 h = cross(direction, e2);
    const double det = dot(e1, h);
    if (std::abs(det) < 1e-300) continue;
    const double inverse = 1.0 / det;
    const Vec3 s = p - a;
    const double u = inverse * dot(s, h);
    if (u < 0.0 || u > 1.0) continue;
    const Vec3 q = cross(s, e1);
    const double v = inverse * dot(direction, q);
    if (v < 0.0 || u + v > 1.0) continue;
    if (inverse * dot(e2, q) > 0.0) ++crossings;
  }
  return crossings % 2 == 1;
}

double brute_signed_distance(const TriangleMesh& mesh, const Vec3& p) {
  const double d = brute_distance(mesh, p);
  return ray_parity_inside(mesh, p) ? d : -d;
}

/// Closed-form signed distance to the box [low, high] and its inward normal.
double box_signed_distance(const Vec3& low, const Vec3& high, const Vec3& p, Vec3* normal,
                           bool* ambiguous) {
  Vec3 clamped;
  for (int a = 0; a < 3; ++a) clamped[a] = std::clamp(p[a], low[a], high[a]);
  const double outside = norm(clamped - p);
  if (outside > 0.0) {
    *normal = (clamped - p) * (1.0 / outside);
    *ambiguous = false;
    return -outside;
  }
  std::array<double, 6> d{};
  for (int a = 0; a < 3; ++a) {
    d[static_cast<std::size_t>(2 * a)] = p[a] - low[a];
    d[static_cast<std::size_t>(2 * a + 1)] = high[a] - p[a];
  }
  std::array<double, 6> sorted = d;
  std::sort(sorted.begin(), sorted.end());
  *ambiguous = sorted[1] - sorted[0] < 1e-9;
  const auto nearest = static_cast<int>(std::min_element(d.begin(), d.end()) - d.begin());
  *normal = {0, 0, 0};
  (*normal)[nearest / 2] = nearest % 2 == 0 ? 1.0 : -1.0;
  return sorted[0];
}

/// Points anywhere around the mesh and points close to its vertices and edge midpoints (the
/// features where the side of the surface is hardest to tell).
std::vector<Vec3> probe_points(const TriangleMesh& mesh, RandomEngine& engine, int spread,
                               int near_features) {
  const auto box = mesh.bounding_box();
  const Vec3 margin = box.extent() * 0.2;
  std::vector<Vec3> points;
  for (int i = 0; i < spread; ++i)
    points.push_back(uniform_point(engine, box.lower - margin, box.upper + margin));
  const double size = norm(box.extent());
  for (int i = 0; i < near_features; ++i) {
    const Face& f = mesh.faces()[pebblepack::core::uniform_index(engine, mesh.faces().size())];
    const Vec3& a = mesh.vertices()[f[0]];
    const Vec3& b = mesh.vertices()[f[1]];
    const Vec3 feature = i % 2 == 0 ? a : (a + b) * 0.5;
    const double offset = size * std::pow(10.0, uniform(engine, -7.0, -1.5));
    points.push_back(feature + unit_vector(engine) * offset);
  }
  return points;
}

// ---- closed forms ----

TEST(TriangleMesh, BoxVolumeDistanceAndNormalsMatchTheClosedForm) {
  const Vec3 low{-1.0, 0.5, 2.0};
  const Vec3 high{1.0, 2.0, 5.0};
  const TriangleMesh mesh = build(box_mesh(low, high));
  EXPECT_EQ(mesh.shape(), "mesh");
  EXPECT_NEAR(mesh.volume(), 2.0 * 1.5 * 3.0, 1e-12);
  EXPECT_EQ(mesh.bounding_box().lower, low);
  EXPECT_EQ(mesh.bounding_box().upper, high);
  const auto axes = mesh.periodic_axes();
  EXPECT_FALSE(axes[0] || axes[1] || axes[2]);
  EXPECT_LE(mesh.inradius(), 0.75);
  EXPECT_GE(mesh.inradius(), 0.75 - 1e-6);

  RandomEngine engine = make_random_engine(11);
  int checked_normals = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec3 p = uniform_point(engine, low - Vec3{1, 1, 1}, high + Vec3{1, 1, 1});
    Vec3 expected_normal;
    bool ambiguous = false;
    const double expected = box_signed_distance(low, high, p, &expected_normal, &ambiguous);
    Vec3 normal;
    const double d = mesh.signed_distance(p, &normal);
    ASSERT_NEAR(d, expected, 1e-12) << p.x << " " << p.y << " " << p.z;
    EXPECT_NEAR(norm(normal), 1.0, 1e-12);
    if (!ambiguous) {
      ++checked_normals;
      ASSERT_NEAR(norm(normal - expected_normal), 0.0, 1e-9) << p.x << " " << p.y << " " << p.z;
    }
    EXPECT_EQ(mesh.signed_distance(p, nullptr), d);
  }
  EXPECT_GT(checked_normals, 3500);
}

TEST(TriangleMesh, OctahedronAndFacetedCylinderVolumesAndInradiiMatchTheClosedForms) {
  const double a = 1.3;
  const TriangleMesh octahedron = build(octahedron_mesh(a));
  EXPECT_NEAR(octahedron.volume(), 4.0 / 3.0 * a * a * a, 1e-12);
  EXPECT_LE(octahedron.inradius(), a / std::sqrt(3.0));
  EXPECT_GE(octahedron.inradius(), a / std::sqrt(3.0) - 1e-6);
  EXPECT_NEAR(octahedron.signed_distance({0, 0, 0}, nullptr), a / std::sqrt(3.0), 1e-14);

  const double r = 10.0;
  const double h = 20.0;
  const std::uint32_t n = 128;
  const MeshData data = faceted_cylinder_mesh(r, h, n);
  const TriangleMesh cylinder = build(data);
  EXPECT_EQ(cylinder.faces(), data.faces);  // already outward: not turned
  const double polygon_area = 0.5 * n * r * r * std::sin(2.0 * std::numbers::pi / n);
  EXPECT_NEAR(cylinder.volume(), polygon_area * h, 1e-10);
  const double apothem = r * std::cos(std::numbers::pi / n);
  EXPECT_LE(cylinder.inradius(), apothem);
  EXPECT_GE(cylinder.inradius(), apothem - 1e-6);
  // On a facet's mid-line at mid-height, outside by 1: the closed form of the polygon.
  const double angle = std::numbers::pi / n;
  Vec3 normal;
  const double d = cylinder.signed_distance(
      {(apothem + 1.0) * std::cos(angle), (apothem + 1.0) * std::sin(angle), 7.0}, &normal);
  EXPECT_NEAR(d, -1.0, 1e-12);
  EXPECT_NEAR(normal.x, -std::cos(angle), 1e-12);
  EXPECT_NEAR(normal.y, -std::sin(angle), 1e-12);
  EXPECT_NEAR(normal.z, 0.0, 1e-12);

  const TriangleMesh l_prism = build(l_prism_mesh());
  EXPECT_NEAR(l_prism.volume(), (900.0 - 225.0) * 15.0, 1e-9);
  EXPECT_LE(l_prism.inradius(), 7.5);
  EXPECT_GE(l_prism.inradius(), 7.5 - 1e-6);

  const TriangleMesh tetrahedron = build(tetrahedron_mesh());
  EXPECT_NEAR(tetrahedron.volume(), 8.0 / 3.0, 1e-12);
  EXPECT_LE(tetrahedron.inradius(), 1.0 / std::sqrt(3.0));
  EXPECT_GE(tetrahedron.inradius(), 1.0 / std::sqrt(3.0) - 1e-6);

  // The wedge's inscribed sphere touches its three sides (the incircle of the footprint, radius
  // twice the area over the perimeter), not its end plates 3 apart: where the three walls meet.
  const TriangleMesh wedge = build(wedge_mesh());
  const double perimeter = 10.0 + 1.76 + std::hypot(10.0, 1.76);
  const double incircle = 10.0 * 1.76 / perimeter;
  EXPECT_NEAR(wedge.volume(), 0.5 * 10.0 * 1.76 * 3.0, 1e-12);
  EXPECT_LE(wedge.inradius(), incircle);
  EXPECT_GE(wedge.inradius(), incircle - 1e-6);
}

// ---- brute force ----

TEST(TriangleMesh, DistanceMatchesBruteForceAndSideMatchesRayParity) {
  RandomEngine engine = make_random_engine(12);
  const std::vector<TriangleMesh> meshes = {build(faceted_cylinder_mesh(10.0, 20.0, 128)),
                                            build(l_prism_mesh()), build(octahedron_mesh(2.0))};
  for (const TriangleMesh& mesh : meshes) {
    const double size = norm(mesh.bounding_box().extent());
    for (const Vec3& p : probe_points(mesh, engine, 1500, 1500)) {
      const double expected = brute_distance(mesh, p);
      Vec3 normal;
      const double d = mesh.signed_distance(p, &normal);
      ASSERT_NEAR(std::abs(d), expected, 1e-12 * size) << p.x << " " << p.y << " " << p.z;
      if (expected > 1e-9 * size) {
        ASSERT_EQ(d > 0.0, ray_parity_inside(mesh, p)) << p.x << " " << p.y << " " << p.z;
        // The inward normal lies along the way to the nearest surface point (towards it outside,
        // away from it inside): half-way there, the distance is halved.
        const Vec3 towards_surface = p + normal * (d > 0.0 ? -0.5 * expected : 0.5 * expected);
        ASSERT_NEAR(brute_distance(mesh, towards_surface), 0.5 * expected, 1e-9 * size)
            << p.x << " " << p.y << " " << p.z;
      }
    }
  }
}

// ---- push_inside ----

/// Checks the contract of push_inside for one sphere against brute force.
void expect_pushed_inside(const TriangleMesh& mesh, const Vec3& centre, double radius) {
  const double size = norm(mesh.bounding_box().extent());
  const Vec3 q = mesh.push_inside(centre, radius);
  const double exact_before = mesh.signed_distance(centre, nullptr);
  if (exact_before >= radius) {
    EXPECT_TRUE(q == centre) << "moved a sphere that was clear";
    return;
  }
  EXPECT_FALSE(q == centre);
  EXPECT_GE(mesh.signed_distance(q, nullptr), radius)
      << "centre " << centre.x << " " << centre.y << " " << centre.z << " r " << radius;
  EXPECT_GE(brute_distance(mesh, q), radius - 1e-12 * size);
  EXPECT_TRUE(ray_parity_inside(mesh, q));
}

TEST(TriangleMesh, PushInsideClearsEveryWallByBruteForce) {
  RandomEngine engine = make_random_engine(13);
  const std::vector<TriangleMesh> meshes = {build(box_mesh({0, 0, 0}, {1, 2, 3})),
                                            build(l_prism_mesh()),
                                            build(faceted_cylinder_mesh(10.0, 20.0, 128)),
                                            build(octahedron_mesh(1.0)),
                                            build(tetrahedron_mesh()),
                                            build(wedge_mesh())};
  for (const TriangleMesh& mesh : meshes) {
    const auto box = mesh.bounding_box();
    for (const double fraction : {0.02, 0.3, 0.9, 1.0}) {
      const double radius = fraction * mesh.inradius();
      for (int i = 0; i < 300; ++i) {
        const Vec3 centre =
            uniform_point(engine, box.lower - box.extent() * 0.1, box.upper + box.extent() * 0.1);
        expect_pushed_inside(mesh, centre, radius);
      }
    }
  }
}

TEST(TriangleMesh, PushInsideAtTheReEntrantEdgeOfTheLPrism) {
  const TriangleMesh mesh = build(l_prism_mesh());
  const double radius = 2.0;
  // Inside, 0.5 from both faces of the re-entrant edge: pushed radially away from the edge.
  const Vec3 q = mesh.push_inside({14.5, 14.5, 7.5}, radius);
  EXPECT_NEAR(q.x, 15.0 - std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(q.y, 15.0 - std::sqrt(2.0), 1e-9);
  EXPECT_EQ(q.z, 7.5);
  // In the notch, nearest the face x = 15: through it, to 2 beyond.
  const Vec3 p = mesh.push_inside({15.5, 16.0, 7.5}, radius);
  EXPECT_NEAR(p.x, 13.0, 1e-9);
  EXPECT_NEAR(p.y, 16.0, 1e-12);
  EXPECT_NEAR(p.z, 7.5, 1e-12);

  RandomEngine engine = make_random_engine(14);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 centre = uniform_point(engine, {12, 12, 0}, {18, 18, 15});
    expect_pushed_inside(mesh, centre, uniform(engine, 0.1, 5.0));
  }
}

TEST(TriangleMesh, PushInsideAtConvexCornersOfTheBox) {
  const Vec3 low{0, 0, 0};
  const Vec3 high{1, 1, 1};
  const TriangleMesh mesh = build(box_mesh(low, high));
  const double radius = 0.3;
  RandomEngine engine = make_random_engine(15);
  for (std::uint32_t corner = 0; corner < 8; ++corner) {
    Vec3 c;
    Vec3 inward;
    for (int a = 0; a < 3; ++a) {
      const bool upper = ((corner >> a) & 1u) != 0;
      c[a] = upper ? high[a] : low[a];
      inward[a] = upper ? -1.0 : 1.0;
    }
    // Inside near the corner, nearest one wall after another: each axis ends at the radius.
    const Vec3 inside = c + Vec3{0.05 * inward.x, 0.07 * inward.y, 0.09 * inward.z};
    const Vec3 q = mesh.push_inside(inside, radius);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(q[a], c[a] + radius * inward[a], 1e-9);
    expect_pushed_inside(mesh, inside, radius);
    // Outside beyond the corner, and around it.
    expect_pushed_inside(mesh, c - inward * 0.2, radius);
    for (int i = 0; i < 200; ++i) {
      expect_pushed_inside(mesh, c + unit_vector(engine) * uniform(engine, 0.0, 0.6),
                           uniform(engine, 0.01, 0.5));
    }
  }
}

TEST(TriangleMesh, FastPathsGiveTheSameAnswersAsTheExactDistance) {
  // A sphere is left where it is exactly when its exact signed distance is at least its radius,
  // whether the grid, the bounded BVH query or the full query decided it.
  RandomEngine engine = make_random_engine(16);
  const std::vector<TriangleMesh> meshes = {build(faceted_cylinder_mesh(10.0, 20.0, 128)),
                                            build(l_prism_mesh())};
  for (const TriangleMesh& mesh : meshes) {
    const auto box = mesh.bounding_box();
    const double size = norm(box.extent());
    int unchanged = 0;
    for (int i = 0; i < 8000; ++i) {
      const Vec3 centre = uniform_point(engine, box.lower, box.upper);
      const double radius = mesh.inradius() * std::pow(10.0, uniform(engine, -3.0, 0.0));
      const Vec3 q = mesh.push_inside(centre, radius);
      const bool kept = q == centre;
      ASSERT_EQ(kept, mesh.signed_distance(centre, nullptr) >= radius);
      const double brute = brute_signed_distance(mesh, centre);
      if (brute >= radius + 1e-9 * size) {
        ASSERT_TRUE(kept);
      }
      if (brute < radius - 1e-9 * size) {
        ASSERT_FALSE(kept);
        ASSERT_GE(brute_signed_distance(mesh, q), radius - 1e-12 * size);
      }
      unchanged += kept ? 1 : 0;
    }
    EXPECT_GT(unchanged, 400);
    EXPECT_LT(unchanged, 7600);
  }
}

// ---- candidate lists near the surface ----

/// Points near the surface: on a random face, offset along a random direction by 1e-7 to 0.1 of
/// the diagonal; each also with one, two or three coordinates moved onto the nearest plane of the
/// candidate grid as built today (cells of 1/64 of the longest bounding-box edge from 1/32 below
/// the box), that is onto the faces, edges and corners of its cells, where rounding decides the
/// cell. The checks do not rely on that layout; it only aims the points at the boundaries.
std::vector<Vec3> near_surface_points(const TriangleMesh& mesh, RandomEngine& engine, int count) {
  const auto box = mesh.bounding_box();
  const Vec3 extent = box.extent();
  const double longest = std::max({extent.x, extent.y, extent.z});
  const double cell = longest / 64.0;
  const Vec3 origin = box.lower - Vec3{2.0 * cell, 2.0 * cell, 2.0 * cell};
  const double size = norm(extent);
  std::vector<Vec3> points;
  for (int i = 0; i < count; ++i) {
    const Face& f = mesh.faces()[pebblepack::core::uniform_index(engine, mesh.faces().size())];
    double u = uniform01(engine);
    double v = uniform01(engine);
    if (u + v > 1.0) {
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const Vec3& a = mesh.vertices()[f[0]];
    const Vec3 on_face = a + (mesh.vertices()[f[1]] - a) * u + (mesh.vertices()[f[2]] - a) * v;
    const Vec3 p =
        on_face + unit_vector(engine) * (size * std::pow(10.0, uniform(engine, -7.0, -1.0)));
    points.push_back(p);
    const auto snapped = [&](int axes) {
      Vec3 q = p;
      for (int axis = 0; axis < 3; ++axis) {
        if ((axes >> axis) & 1) {
          q[axis] = origin[axis] + std::round((p[axis] - origin[axis]) / cell) * cell;
        }
      }
      return q;
    };
    points.push_back(snapped(1 << (i % 3)));        // on a cell face
    points.push_back(snapped(7 & ~(1 << (i % 3))));  // on a cell edge
    points.push_back(snapped(7));                    // on a cell corner
  }
  return points;
}

TEST(TriangleMesh, NearSurfaceQueriesMatchBruteForceOnCellsAndTheirBoundaries) {
  // Near the surface the nearest face comes from a short candidate list per grid cell instead of
  // the BVH: distance, side, normal and push_inside against brute force over every face, and a
  // copy answering bit for bit the same.
  RandomEngine engine = make_random_engine(19);
  const std::vector<TriangleMesh> meshes = {build(box_mesh({0, 0, 0}, {1, 1, 1})),
                                            build(faceted_cylinder_mesh(10.0, 20.0, 128)),
                                            build(l_prism_mesh())};
  for (const TriangleMesh& mesh : meshes) {
    const TriangleMesh copy = mesh;
    const double size = norm(mesh.bounding_box().extent());
    int pushed = 0;
    int kept = 0;
    for (const Vec3& p : near_surface_points(mesh, engine, 700)) {
      const double expected = brute_distance(mesh, p);
      Vec3 normal;
      const double d = mesh.signed_distance(p, &normal);
      ASSERT_NEAR(std::abs(d), expected, 1e-12 * size) << p.x << " " << p.y << " " << p.z;
      ASSERT_NEAR(norm(normal), 1.0, 1e-12);
      if (expected > 1e-9 * size) {
        ASSERT_EQ(d > 0.0, ray_parity_inside(mesh, p)) << p.x << " " << p.y << " " << p.z;
        const Vec3 towards_surface = p + normal * (d > 0.0 ? -0.5 * expected : 0.5 * expected);
        ASSERT_NEAR(brute_distance(mesh, towards_surface), 0.5 * expected, 1e-9 * size)
            << p.x << " " << p.y << " " << p.z;
      }
      ASSERT_EQ(copy.signed_distance(p, nullptr), d);

      const double radius = mesh.inradius() * std::pow(10.0, uniform(engine, -2.5, -0.5));
      const Vec3 q = mesh.push_inside(p, radius);
      ASSERT_TRUE(copy.push_inside(p, radius) == q);
      if (d >= radius) {
        ASSERT_TRUE(q == p) << "moved a sphere that was clear";
        ++kept;
        continue;
      }
      ++pushed;
      ASSERT_GE(mesh.signed_distance(q, nullptr), radius) << p.x << " " << p.y << " " << p.z;
      ASSERT_GE(brute_distance(mesh, q), radius - 1e-12 * size);
      ASSERT_TRUE(ray_parity_inside(mesh, q));
    }
    EXPECT_GT(pushed, 1000);
    EXPECT_GT(kept, 100);
  }
}

// ---- sample_interior ----

TEST(TriangleMesh, SampleInteriorKeepsTheClearanceAndIsUniform) {
  const TriangleMesh l_prism = build(l_prism_mesh());
  RandomEngine engine = make_random_engine(17);
  // Clearance 0: the arm y > 15 holds 225/675 of the volume.
  const int n = 6000;
  int in_arm = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 p = l_prism.sample_interior(engine, 0.0);
    ASSERT_TRUE(ray_parity_inside(l_prism, p));
    in_arm += p.y > 15.0 ? 1 : 0;
  }
  const double fraction = static_cast<double>(in_arm) / n;
  EXPECT_NEAR(fraction, 1.0 / 3.0, 4.0 * std::sqrt(2.0 / 9.0 / n));

  for (const double clearance : {2.0, 6.0, l_prism.inradius() * 0.99}) {
    for (int i = 0; i < 300; ++i) {
      const Vec3 p = l_prism.sample_interior(engine, clearance);
      ASSERT_GE(l_prism.signed_distance(p, nullptr), clearance);
      ASSERT_GE(brute_signed_distance(l_prism, p), clearance - 1e-12);
    }
  }

  // A box with clearance c: uniform over the box shrunk by c on every side.
  const TriangleMesh box = build(box_mesh({0, 0, 0}, {2, 4, 6}));
  const double clearance = 0.5;
  Vec3 mean;
  int low_half = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 p = box.sample_interior(engine, clearance);
    for (int a = 0; a < 3; ++a) {
      ASSERT_GE(p[a], clearance - 1e-12);
      ASSERT_LE(p[a], 2.0 * (a + 1) - clearance + 1e-12);
    }
    mean += p * (1.0 / n);
    low_half += p.z < 3.0 ? 1 : 0;
  }
  EXPECT_NEAR(mean.x, 1.0, 4.0 * 1.0 / std::sqrt(12.0 * n));
  EXPECT_NEAR(mean.y, 2.0, 4.0 * 3.0 / std::sqrt(12.0 * n));
  EXPECT_NEAR(mean.z, 3.0, 4.0 * 5.0 / std::sqrt(12.0 * n));
  EXPECT_NEAR(static_cast<double>(low_half) / n, 0.5, 4.0 * 0.5 / std::sqrt(n));
}

TEST(TriangleMesh, SampleInteriorIsReproducibleAndRejectsBadClearances) {
  const TriangleMesh mesh = build(faceted_cylinder_mesh(10.0, 20.0, 128));
  RandomEngine a = make_random_engine(5);
  RandomEngine b = make_random_engine(5);
  const TriangleMesh copy = mesh;
  for (int i = 0; i < 100; ++i)
    EXPECT_EQ(mesh.sample_interior(a, 1.0), copy.sample_interior(b, 1.0));
  // At the inradius itself the region is (nearly) a point: still a point that far inside.
  const Vec3 deepest = mesh.sample_interior(a, mesh.inradius());
  EXPECT_GE(mesh.signed_distance(deepest, nullptr), mesh.inradius());
  EXPECT_THROW(mesh.sample_interior(a, -1e-9), std::invalid_argument);
  EXPECT_THROW(mesh.sample_interior(a, NaN), std::invalid_argument);
  EXPECT_THROW(mesh.sample_interior(a, mesh.inradius() * 1.001), std::invalid_argument);
}

// ---- validation ----

std::string error_of(const MeshData& data) {
  try {
    build(data);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument";
  return "";
}

TEST(TriangleMesh, RejectsDefectsNamingThem) {
  const MeshData cube = box_mesh({0, 0, 0}, {1, 1, 1});

  MeshData open = cube;
  const Face removed = open.faces[5];
  open.faces.erase(open.faces.begin() + 5);
  // The first edge (in vertex order) of the missing face.
  std::array<std::pair<std::uint32_t, std::uint32_t>, 3> edges{};
  for (int e = 0; e < 3; ++e) {
    const std::uint32_t u = removed[static_cast<std::size_t>(e)];
    const std::uint32_t v = removed[static_cast<std::size_t>((e + 1) % 3)];
    edges[static_cast<std::size_t>(e)] = {std::min(u, v), std::max(u, v)};
  }
  const auto first = *std::min_element(edges.begin(), edges.end());
  EXPECT_EQ(error_of(open), "TriangleMesh: not closed (edge " + std::to_string(first.first) + "-" +
                                std::to_string(first.second) + " has 1 adjacent face)");

  MeshData flipped = cube;
  std::swap(flipped.faces[3][1], flipped.faces[3][2]);
  EXPECT_NE(error_of(flipped).find("TriangleMesh: not consistently oriented (faces "),
            std::string::npos)
      << error_of(flipped);
  EXPECT_NE(error_of(flipped).find(" 3 "), std::string::npos) << error_of(flipped);

  MeshData repeated = cube;
  repeated.faces[2][1] = repeated.faces[2][0];
  EXPECT_NE(error_of(repeated).find("TriangleMesh: degenerate face 2"), std::string::npos)
      << error_of(repeated);

  // A ninth vertex on the middle of an edge, used by a face of zero area.
  MeshData flat = cube;
  flat.vertices.push_back((cube.vertices[0] + cube.vertices[1]) * 0.5);
  flat.faces[7] = {0, 1, 8};
  EXPECT_NE(error_of(flat).find("TriangleMesh: degenerate face 7"), std::string::npos)
      << error_of(flat);

  MeshData out_of_range = cube;
  out_of_range.faces[4][2] = 8;
  EXPECT_EQ(error_of(out_of_range),
            "TriangleMesh: face 4 has vertex index 8 out of range (8 vertices)");

  MeshData non_finite = cube;
  non_finite.vertices[6].y = NaN;
  EXPECT_NE(error_of(non_finite).find("TriangleMesh: vertex 6 has a non-finite coordinate"),
            std::string::npos)
      << error_of(non_finite);

  MeshData too_few = cube;
  too_few.faces.resize(3);
  EXPECT_NE(error_of(too_few).find("at least 4 faces (got 3)"), std::string::npos);

  // Two cubes sharing nothing but listed as one surface with a third face on an edge.
  MeshData fin = cube;
  fin.vertices.push_back({0.5, -1.0, 0.0});
  fin.faces.push_back({0, 1, 8});
  fin.faces.push_back({1, 0, 8});
  EXPECT_NE(error_of(fin).find("not manifold (edge 0-1 has 4 adjacent faces)"), std::string::npos)
      << error_of(fin);
}

TEST(TriangleMesh, InvertedMeshIsTurnedOutwards) {
  const MeshData data = l_prism_mesh();
  MeshData inverted = data;
  for (Face& f : inverted.faces) f = {f[0], f[2], f[1]};
  const TriangleMesh mesh = build(inverted);
  EXPECT_NEAR(mesh.volume(), 10125.0, 1e-9);
  EXPECT_EQ(mesh.faces(), data.faces);
  EXPECT_NEAR(mesh.signed_distance({5, 5, 5}, nullptr), 5.0, 1e-12);
  EXPECT_NEAR(mesh.signed_distance({20, 20, 5}, nullptr), -5.0, 1e-12);
}

// ---- value semantics ----

TEST(TriangleMesh, ScaledCloneCopyAndMove) {
  const TriangleMesh mesh = build(l_prism_mesh());
  const auto scaled = mesh.scaled(1e-3);
  EXPECT_EQ(scaled->shape(), "mesh");
  EXPECT_NEAR(scaled->volume(), 10125.0e-9, 1e-18);
  EXPECT_NEAR(scaled->inradius(), 7.5e-3, 1e-9);
  EXPECT_NEAR(scaled->bounding_box().upper.x, 30e-3, 1e-18);
  EXPECT_NEAR(scaled->signed_distance({5e-3, 5e-3, 5e-3}, nullptr), 5e-3, 1e-15);
  EXPECT_THROW(mesh.scaled(0.0), std::invalid_argument);
  EXPECT_THROW(mesh.scaled(-2.0), std::invalid_argument);
  EXPECT_THROW(mesh.scaled(NaN), std::invalid_argument);

  const auto clone = mesh.clone();
  const Vec3 p{14.0, 14.5, 1.0};
  EXPECT_EQ(clone->signed_distance(p, nullptr), mesh.signed_distance(p, nullptr));
  EXPECT_EQ(clone->push_inside(p, 2.0), mesh.push_inside(p, 2.0));

  TriangleMesh copy = mesh;
  TriangleMesh assigned = build(box_mesh({0, 0, 0}, {1, 1, 1}));
  assigned = copy;
  EXPECT_EQ(assigned.faces(), mesh.faces());
  EXPECT_EQ(assigned.push_inside(p, 2.0), mesh.push_inside(p, 2.0));
  TriangleMesh moved = std::move(copy);
  EXPECT_EQ(moved.push_inside(p, 2.0), mesh.push_inside(p, 2.0));
  TriangleMesh move_assigned = build(box_mesh({0, 0, 0}, {1, 1, 1}));
  move_assigned = std::move(moved);
  EXPECT_EQ(move_assigned.signed_distance(p, nullptr), mesh.signed_distance(p, nullptr));
  EXPECT_NEAR(move_assigned.volume(), 10125.0, 1e-9);
}

}  // namespace
