// Tests of the packing-fraction profiles: closed forms for single spheres, Monte Carlo and a
// brute-force cylindrical-coordinate integral as oracles of the intersection volumes, the
// profiles integrating back to the global packing fraction in every container, periodic images,
// the mesh quadrature against the analytic box, and bad parameters.
#include "pebblepack/analysis/packing_fraction_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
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

// The library is built with OpenMP; the thread count is set through its C entry point.
extern "C" void omp_set_num_threads(int);

namespace {

using pebblepack::analysis::axial_profile;
using pebblepack::analysis::packing_fraction;
using pebblepack::analysis::Profile;
using pebblepack::analysis::ProfileParameters;
using pebblepack::analysis::radial_profile;
using pebblepack::analysis::Spheres;
using pebblepack::analysis::wall_distance_profile;
using pebblepack::core::RandomEngine;
using pebblepack::core::uniform01;
using pebblepack::core::Vec3;
namespace geometry = pebblepack::geometry;

constexpr double PI = std::numbers::pi;

double ball_volume(double r) { return 4.0 / 3.0 * PI * r * r * r; }

/// Ball of radius r below the plane at height h above its lowest point (spherical cap).
double cap(double r, double h) {
  h = std::clamp(h, 0.0, 2.0 * r);
  return PI * h * h * (3.0 * r - h) / 3.0;
}

double sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

/// sum_i phi_i binvol_i / V: the profile integrated back to a global packing fraction.
double integrated_phi(const Profile& p, double container_volume) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.lower.size(); ++i) s += p.packing_fraction(i) * p.bin_volume[i];
  return s / container_volume;
}

/// Bins contiguous, of equal width but the last, from `lo` to `hi`.
void expect_bins(const Profile& p, double lo, double hi, double width) {
  ASSERT_FALSE(p.lower.empty());
  ASSERT_EQ(p.lower.size(), p.upper.size());
  ASSERT_EQ(p.lower.size(), p.sphere_volume.size());
  ASSERT_EQ(p.lower.size(), p.bin_volume.size());
  EXPECT_DOUBLE_EQ(p.lower.front(), lo);
  EXPECT_DOUBLE_EQ(p.upper.back(), hi);
  for (std::size_t i = 0; i < p.lower.size(); ++i) {
    if (i > 0) {
      EXPECT_EQ(p.lower[i], p.upper[i - 1]);
    }
    if (i + 1 < p.lower.size()) {
      EXPECT_NEAR(p.upper[i] - p.lower[i], width, 1e-12 * hi);
    }
    EXPECT_GT(p.upper[i], p.lower[i]);
    EXPECT_LE(p.upper[i] - p.lower[i], width * (1 + 1e-9));
  }
}

/// Random sequential addition of non-overlapping spheres of radii drawn in [r_min, r_max],
/// clear of the walls (minimum image along periodic axes).
Spheres random_spheres(const geometry::Container& container, int count, double r_min,
                       double r_max, std::uint64_t seed) {
  RandomEngine engine = pebblepack::core::make_random_engine(seed);
  Spheres s;
  for (int attempt = 0; attempt < 200 * count && static_cast<int>(s.radii.size()) < count;
       ++attempt) {
    const double r = r_min + (r_max - r_min) * uniform01(engine);
    const Vec3 c = container.sample_interior(engine, r);
    bool free = true;
    for (std::size_t j = 0; j < s.radii.size() && free; ++j) {
      const Vec3 d = pebblepack::analysis::separation(container, c, s.centres[j]);
      free = norm(d) >= r + s.radii[j];
    }
    if (free) {
      s.centres.push_back(c);
      s.radii.push_back(r);
    }
  }
  return s;
}

/// Monte Carlo volume of the ball (c, r) where `inside(x)` holds, with its standard error.
template <class Predicate>
std::pair<double, double> monte_carlo(const Vec3& c, double r, const Predicate& inside, int n,
                                      std::uint64_t seed) {
  RandomEngine engine = pebblepack::core::make_random_engine(seed, 7);
  int hits = 0;
  int total = 0;
  while (total < n) {
    const Vec3 u{2 * uniform01(engine) - 1, 2 * uniform01(engine) - 1, 2 * uniform01(engine) - 1};
    if (norm2(u) > 1.0) continue;
    ++total;
    if (inside(c + r * u)) ++hits;
  }
  const double p = static_cast<double>(hits) / n;
  return {p * ball_volume(r), std::sqrt(p * (1 - p) / n) * ball_volume(r)};
}

/// Closed box [low, high] as 12 outward triangles.
geometry::TriangleMesh box_mesh(const Vec3& low, const Vec3& high) {
  std::vector<Vec3> v;
  for (std::uint32_t i = 0; i < 8; ++i) {
    v.push_back({(i & 1) ? high.x : low.x, (i & 2) ? high.y : low.y, (i & 4) ? high.z : low.z});
  }
  const Vec3 centre = (low + high) * 0.5;
  std::vector<geometry::TriangleMesh::Face> faces;
  for (int axis = 0; axis < 3; ++axis) {
    for (std::uint32_t side = 0; side < 2; ++side) {
      const std::uint32_t b = 1u << ((axis + 1) % 3);
      const std::uint32_t c = 1u << ((axis + 2) % 3);
      const std::uint32_t base = side << axis;
      for (geometry::TriangleMesh::Face f : {geometry::TriangleMesh::Face{base, base + b, base + b + c},
                                             geometry::TriangleMesh::Face{base, base + b + c, base + c}}) {
        const Vec3 e1 = v[f[1]] - v[f[0]];
        const Vec3 e2 = v[f[2]] - v[f[0]];
        const Vec3 n{e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x};
        if (dot(n, v[f[0]] - centre) < 0) std::swap(f[1], f[2]);
        faces.push_back(f);
      }
    }
  }
  return geometry::TriangleMesh(v, faces);
}

// ---------------------------------------------------------------------------------------------

TEST(PackingFraction, GlobalIsSphereVolumeOverContainerVolume) {
  const geometry::Cylinder cylinder(2.0, 3.0);
  Spheres s{{{0, 0, 1}, {1, 0, 2}}, {0.5, 0.25}};
  EXPECT_NEAR(packing_fraction(s, cylinder),
              (ball_volume(0.5) + ball_volume(0.25)) / (PI * 4.0 * 3.0), 1e-15);
}

TEST(AxialProfile, SingleSphereBinsAreSphericalCapsAndBinVolumesCrossSections) {
  const geometry::Box box({2.0, 3.0, 4.0});
  const Spheres s{{{1.0, 1.5, 1.23}}, {0.4}};
  const Profile p = axial_profile(s, box, ProfileParameters{0.3});
  expect_bins(p, 0.0, 4.0, 0.3);
  EXPECT_EQ(p.coordinate, "z");
  EXPECT_EQ(p.lower.size(), 14u);  // 13 of 0.3 and one of 0.1
  for (std::size_t i = 0; i < p.lower.size(); ++i) {
    const double expected = cap(0.4, p.upper[i] - 0.83) - cap(0.4, p.lower[i] - 0.83);
    EXPECT_NEAR(p.sphere_volume[i], expected, 1e-15);
    EXPECT_NEAR(p.bin_volume[i], 6.0 * (p.upper[i] - p.lower[i]), 1e-14);
  }
  EXPECT_NEAR(sum(p.sphere_volume), ball_volume(0.4), 1e-15);
}

TEST(AxialProfile, SphereContainerBinsAreZonesOfTheBall) {
  const geometry::SphericalContainer ball(1.5);
  const Spheres s{{{0.2, -0.1, 0.3}}, {0.5}};
  const Profile p = axial_profile(s, ball, ProfileParameters{0.2});
  expect_bins(p, -1.5, 1.5, 0.2);
  for (std::size_t i = 0; i < p.lower.size(); ++i) {
    EXPECT_NEAR(p.bin_volume[i], cap(1.5, p.upper[i] + 1.5) - cap(1.5, p.lower[i] + 1.5), 1e-14);
  }
  EXPECT_NEAR(sum(p.bin_volume), ball.volume(), 1e-13);
}

TEST(AxialProfile, PeriodicImagesSplitASphereStraddlingTheEnds) {
  const geometry::PeriodicBox box({1.0, 1.0, 2.0});
  // Centre 0.1 above z = 0 (given as an image one period up): 0.2 of the sphere's height lies
  // below z = 0 and wraps to the top.
  const Spheres s{{{0.5, 0.5, 2.1}}, {0.3}};
  const Profile p = axial_profile(s, box, ProfileParameters{0.1});
  ASSERT_EQ(p.lower.size(), 20u);
  const double below = cap(0.3, 0.2);
  EXPECT_NEAR(p.sphere_volume.back() + p.sphere_volume[p.lower.size() - 2], below, 1e-15);
  EXPECT_NEAR(p.sphere_volume.back(), cap(0.3, 0.2) - cap(0.3, 0.1), 1e-15);
  EXPECT_NEAR(p.sphere_volume[0], cap(0.3, 0.3) - cap(0.3, 0.2), 1e-15);
  EXPECT_NEAR(sum(p.sphere_volume), ball_volume(0.3), 1e-15);

  // The same along a periodic cylinder.
  const geometry::Cylinder tube(1.0, 2.0, true);
  const Spheres t{{{0.0, 0.0, -0.1}}, {0.3}};
  const Profile q = axial_profile(t, tube, ProfileParameters{0.1});
  EXPECT_NEAR(q.sphere_volume.back(), cap(0.3, 0.3) - cap(0.3, 0.2), 1e-15);
  EXPECT_NEAR(q.sphere_volume[0], cap(0.3, 0.2) - cap(0.3, 0.1), 1e-15);
  EXPECT_NEAR(sum(q.sphere_volume), ball_volume(0.3), 1e-15);
}

TEST(AxialProfile, MeshCrossSectionsMatchTheAnalyticBox) {
  const Vec3 low{-0.5, 0.25, -1.0};
  const Vec3 high{1.5, 1.75, 2.0};
  const geometry::TriangleMesh mesh = box_mesh(low, high);
  const Spheres s{{{0.5, 1.0, 0.5}}, {0.5}};
  const Profile p = axial_profile(s, mesh, ProfileParameters{0.07});
  expect_bins(p, -1.0, 2.0, 0.07);
  for (std::size_t i = 0; i < p.lower.size(); ++i) {
    EXPECT_NEAR(p.bin_volume[i], 3.0 * (p.upper[i] - p.lower[i]), 1e-12);
  }
  EXPECT_NEAR(sum(p.bin_volume), mesh.volume(), 1e-12);
}

TEST(RadialProfile, SphereOnTheAxisMatchesTheClosedForm) {
  // A ball of radius r centred on the axis has (4/3) pi (r^3 - (r^2 - rho^2)^{3/2}) within rho.
  // Stated error of the shell quadrature: <= 1e-7 of the sphere's volume per bin (here, with
  // the square-root end at rho = r, measured 1.6e-10).
  const geometry::Cylinder cylinder(3.0, 4.0);
  const double r = 0.7;
  const Spheres s{{{0.0, 0.0, 2.0}}, {r}};
  const Profile p = radial_profile(s, cylinder, ProfileParameters{0.09});
  expect_bins(p, 0.0, 3.0, 0.09);
  const auto within = [r](double rho) {
    if (rho >= r) return ball_volume(r);
    return 4.0 / 3.0 * PI * (r * r * r - std::pow(r * r - rho * rho, 1.5));
  };
  for (std::size_t i = 0; i < p.lower.size(); ++i) {
    EXPECT_NEAR(p.sphere_volume[i], within(p.upper[i]) - within(p.lower[i]), 1e-9 * ball_volume(r));
    const double a = p.lower[i];
    const double b = p.upper[i];
    EXPECT_NEAR(p.bin_volume[i], PI * (b * b - a * a) * 4.0, 1e-12);
  }
}

/// Volume of the ball (radius r, axis distance d) between axis distances rho0 and rho1, by a
/// brute-force midpoint rule in cylindrical coordinates: s ds dphi times the chord length
/// 2 sqrt(r^2 - |x - c|^2) in z. An independent route (the library slices in z).
double shell_by_cylindrical_coordinates(double r, double d, double rho0, double rho1) {
  const int ns = 2000;
  const int nphi = 4000;
  double total = 0.0;
  const double ds = (rho1 - rho0) / ns;
  for (int i = 0; i < ns; ++i) {
    const double s = rho0 + (i + 0.5) * ds;
    double ring = 0.0;
    // phi in [0, pi] by symmetry; the chord vanishes like a square root at its ends, so the
    // midpoint rule converges as n^-1.5 there.
    for (int k = 0; k < nphi; ++k) {
      const double phi = (k + 0.5) * PI / nphi;
      const double q = r * r - (s * s + d * d - 2 * s * d * std::cos(phi));
      if (q > 0) ring += 2.0 * std::sqrt(q);
    }
    total += s * ds * ring * 2.0 * PI / nphi;
  }
  return total;
}

TEST(RadialProfile, OffAxisShellVolumesMatchABruteForceIntegralAndMonteCarlo) {
  // Stated error of the shell quadrature: <= 1e-7 of the sphere's volume per bin. The
  // brute-force oracle is good to about 1e-6 here.
  const geometry::Cylinder cylinder(3.0, 4.0);
  const double r = 0.5;
  const double d = 1.234;
  const Spheres s{{{d * std::cos(0.3), d * std::sin(0.3), 1.7}}, {r}};
  const double width = 0.05;
  const Profile p = radial_profile(s, cylinder, ProfileParameters{width});
  for (std::size_t i = 0; i < p.lower.size(); ++i) {
    if (p.upper[i] <= d - r || p.lower[i] >= d + r) {
      EXPECT_EQ(p.sphere_volume[i], 0.0);
      continue;
    }
    const double oracle = shell_by_cylindrical_coordinates(r, d, p.lower[i], p.upper[i]);
    EXPECT_NEAR(p.sphere_volume[i], oracle, 2e-6 * ball_volume(r)) << "bin " << i;
  }
  EXPECT_NEAR(sum(p.sphere_volume), ball_volume(r), 1e-7 * ball_volume(r));
  // Monte Carlo on one bin that the tangency passes through.
  const std::size_t b = static_cast<std::size_t>((d + 0.13) / width);
  const auto [mc, error] = monte_carlo(
      s.centres[0], r,
      [&](const Vec3& x) {
        const double rho = std::hypot(x.x, x.y);
        return rho >= p.lower[b] && rho < p.upper[b];
      },
      400000, 3);
  EXPECT_NEAR(p.sphere_volume[b], mc, 4 * error);
}

TEST(RadialProfile, QuadratureConvergedAtTangentConfigurations) {
  // Spheres touching the axis, centred on a bin edge, and touching the wall: the bins still
  // sum to the ball and agree with Monte Carlo.
  const geometry::Cylinder cylinder(1.0, 2.0);
  const double r = 0.2;
  for (double d : {0.2, 0.4, 0.8}) {
    const Spheres s{{{0.0, d, 1.0}}, {r}};
    const Profile p = radial_profile(s, cylinder, ProfileParameters{0.1});
    EXPECT_NEAR(sum(p.sphere_volume), ball_volume(r), 1e-7 * ball_volume(r));
    for (std::size_t b = 0; b < p.lower.size(); ++b) {
      EXPECT_GE(p.sphere_volume[b], 0.0);
      if (p.upper[b] <= d - r || p.lower[b] >= d + r) continue;
      const double oracle = shell_by_cylindrical_coordinates(r, d, p.lower[b], p.upper[b]);
      EXPECT_NEAR(p.sphere_volume[b], oracle, 2e-6 * ball_volume(r)) << "d " << d << " bin " << b;
    }
  }
}

TEST(RadialProfile, SphereContainerShellsAreSphereSphereLenses) {
  const geometry::SphericalContainer ball(2.0);
  const double r = 0.6;
  const Vec3 c{0.3, -0.5, 0.7};
  const Spheres s{{c}, {r}};
  const Profile p = radial_profile(s, ball, ProfileParameters{0.15});
  expect_bins(p, 0.0, 2.0, 0.15);
  EXPECT_NEAR(sum(p.bin_volume), ball.volume(), 1e-13);
  EXPECT_NEAR(sum(p.sphere_volume), ball_volume(r), 1e-14);
  for (std::size_t b = 0; b < p.lower.size(); ++b) {
    if (p.sphere_volume[b] == 0.0) continue;
    const auto [mc, error] = monte_carlo(
        c, r,
        [&](const Vec3& x) { return norm(x) >= p.lower[b] && norm(x) < p.upper[b]; }, 200000,
        10 + b);
    EXPECT_NEAR(p.sphere_volume[b], mc, 4 * error + 1e-12) << "bin " << b;
  }
}

TEST(RadialProfile, AnnulusStartsAtTheInnerWall) {
  const geometry::Annulus annulus(1.0, 2.0, 1.5);
  const Spheres s = random_spheres(annulus, 150, 0.08, 0.12, 5);
  ASSERT_GT(s.radii.size(), 100u);
  const Profile p = radial_profile(s, annulus, ProfileParameters{});
  const double width = pebblepack::analysis::mean_diameter(s) / 20.0;
  expect_bins(p, 1.0, 2.0, width);
  EXPECT_NEAR(sum(p.bin_volume), annulus.volume(), 1e-12 * annulus.volume());
  EXPECT_NEAR(integrated_phi(p, annulus.volume()), packing_fraction(s, annulus), 1e-6);
  // Sphere centres keep a radius from the inner wall: its first bin (d/20) holds little material.
  EXPECT_LT(p.packing_fraction(0), 0.2);
}

TEST(Profiles, IntegrateBackToTheGlobalPackingFractionInEveryContainer) {
  const geometry::Cylinder cylinder(1.0, 1.5);
  const geometry::Cylinder tube(1.0, 1.5, true);
  const geometry::Annulus annulus(0.5, 1.2, 1.0);
  const geometry::SphericalContainer ball(1.0);
  const geometry::Box box({1.2, 1.0, 0.9});
  const geometry::Box slab({1.0, 1.0, 0.8}, {true, true, false});
  const geometry::PeriodicBox periodic({1.0, 1.1, 0.9});
  const geometry::TriangleMesh mesh = box_mesh({0, 0, 0}, {1.2, 1.0, 0.9});
  const std::vector<const geometry::Container*> all = {&cylinder, &tube, &annulus, &ball,
                                                       &box,      &slab, &periodic, &mesh};
  for (const geometry::Container* c : all) {
    SCOPED_TRACE(c->shape());
    const Spheres s = random_spheres(*c, 250, 0.05, 0.1, 11);
    ASSERT_GT(s.radii.size(), 150u);
    const double phi = packing_fraction(s, *c);
    const double v = c->volume();
    const Profile z = axial_profile(s, *c, ProfileParameters{});
    EXPECT_NEAR(sum(z.bin_volume), v, 1e-12 * v);
    EXPECT_NEAR(integrated_phi(z, v), phi, 1e-6);
    const std::string shape = c->shape();
    if (shape == "cylinder" || shape == "annulus" || shape == "sphere") {
      const Profile r = radial_profile(s, *c, ProfileParameters{});
      EXPECT_EQ(r.coordinate, "r");
      EXPECT_NEAR(sum(r.bin_volume), v, 1e-12 * v);
      EXPECT_NEAR(integrated_phi(r, v), phi, 1e-6);
    } else {
      EXPECT_THROW(radial_profile(s, *c, ProfileParameters{}), std::invalid_argument);
    }
    if (shape == "periodic_box") {
      EXPECT_THROW(wall_distance_profile(s, *c, ProfileParameters{}), std::invalid_argument);
    } else {
      const Profile w = wall_distance_profile(s, *c, ProfileParameters{});
      EXPECT_EQ(w.coordinate, "wall_distance");
      expect_bins(w, 0.0, c->inradius(), pebblepack::analysis::mean_diameter(s) / 20.0);
      EXPECT_NEAR(sum(w.bin_volume), v, 1e-12 * v);
      EXPECT_NEAR(integrated_phi(w, v), phi, 1e-6);
      // No sphere centre is closer to a wall than its radius: the first bin (d/20) holds
      // little material.
      EXPECT_LT(w.packing_fraction(0), 0.1);
    }
  }
}

TEST(WallDistanceProfile, SingleSphereNearOneWallGivesCaps) {
  // Far from every other wall, the wall distance is the height above z = 0: the bins are
  // spherical zones; the bin volumes are those of the shrinking box.
  const geometry::Box box({4.0, 4.0, 4.0});
  const double r = 0.5;
  const Spheres s{{{2.0, 2.0, 0.6}}, {r}};
  const Profile p = wall_distance_profile(s, box, ProfileParameters{0.06});
  expect_bins(p, 0.0, 2.0, 0.06);
  for (std::size_t b = 0; b < p.lower.size(); ++b) {
    EXPECT_NEAR(p.sphere_volume[b], cap(r, p.upper[b] - 0.1) - cap(r, p.lower[b] - 0.1), 1e-12);
    const auto inner = [](double w) { return std::pow(4.0 - 2.0 * w, 3.0); };
    EXPECT_NEAR(p.bin_volume[b], inner(p.lower[b]) - inner(p.upper[b]), 1e-12);
  }
  // The same in the sphere container (wall distance R - |x|) against the lens.
  const geometry::SphericalContainer ball(2.0);
  const Spheres t{{{0.3, 0.2, -0.9}}, {r}};
  const Profile q = wall_distance_profile(t, ball, ProfileParameters{0.1});
  const Profile radial = radial_profile(t, ball, ProfileParameters{0.1});
  ASSERT_EQ(q.lower.size(), radial.lower.size());
  const std::size_t n = q.lower.size();
  for (std::size_t b = 0; b < n; ++b) {
    EXPECT_NEAR(q.sphere_volume[b], radial.sphere_volume[n - 1 - b], 1e-14);
    EXPECT_NEAR(q.bin_volume[b], radial.bin_volume[n - 1 - b], 1e-13);
  }
}

TEST(WallDistanceProfile, CornersAndCurvedWallsAgreeWithMonteCarlo) {
  // Spheres in a box corner, by the cylinder's rim, in the annulus near both walls: each bin of
  // the exact computation against Monte Carlo of the sphere with wall distance in the bin.
  const geometry::Box box({2.0, 1.5, 1.0});
  const geometry::Cylinder cylinder(1.0, 1.0);
  const geometry::Annulus annulus(0.4, 1.0, 2.0);
  struct Case {
    const geometry::Container* container;
    Vec3 centre;
    double radius;
  };
  const std::vector<Case> cases = {{&box, {0.31, 0.33, 0.35}, 0.3},
                                   {&cylinder, {0.55, 0.2, 0.83}, 0.15},
                                   {&annulus, {0.0, -0.7, 1.0}, 0.28}};
  std::uint64_t seed = 100;
  for (const Case& k : cases) {
    SCOPED_TRACE(k.container->shape());
    const Spheres s{{k.centre}, {k.radius}};
    const Profile p = wall_distance_profile(s, *k.container, ProfileParameters{0.04});
    EXPECT_NEAR(sum(p.sphere_volume), ball_volume(k.radius), 1e-12 * ball_volume(k.radius));
    for (std::size_t b = 0; b < p.lower.size(); ++b) {
      const auto [mc, error] = monte_carlo(
          k.centre, k.radius,
          [&](const Vec3& x) {
            const double w = k.container->signed_distance(x, nullptr);
            return w >= p.lower[b] && w < p.upper[b];
          },
          100000, ++seed);
      EXPECT_NEAR(p.sphere_volume[b], mc, 4.5 * error + 1e-12) << "bin " << b;
    }
  }
}

TEST(WallDistanceProfile, MeshQuadratureMatchesTheAnalyticBox) {
  // Stated error of the mesh wall distance, absolute in phi per bin: <= 1e-4 (the requirement);
  // bin volumes within 1e-6 of the exact ones. Checked on a 12-triangle box against the
  // analytic Box (measured: phi within 2.3e-6, 1.3e-9 in the deepest bins; bin volumes 2.6e-8).
  const Vec3 edges{1.2, 1.0, 0.9};
  const geometry::Box box(edges);
  const geometry::TriangleMesh mesh = box_mesh({0, 0, 0}, edges);
  const Spheres s = random_spheres(box, 300, 0.04, 0.07, 21);
  ASSERT_GT(s.radii.size(), 250u);
  const Profile exact = wall_distance_profile(s, box, ProfileParameters{});
  const Profile quadrature = wall_distance_profile(s, mesh, ProfileParameters{});
  ASSERT_EQ(exact.lower.size(), quadrature.lower.size());
  for (std::size_t b = 0; b < exact.lower.size(); ++b) {
    const double error = std::abs(exact.packing_fraction(b) - quadrature.packing_fraction(b));
    EXPECT_LT(error, 1e-4) << "bin " << b;
    EXPECT_NEAR(quadrature.bin_volume[b], exact.bin_volume[b], 1e-6 * exact.bin_volume[b]);
  }
}

TEST(Profiles, SameResultForAnyThreadCount) {
  const geometry::Cylinder cylinder(1.0, 1.5);
  Spheres s = random_spheres(cylinder, 300, 0.03, 0.06, 4);
  // Replicate to span several chunks of the parallel loop.
  const std::size_t n = s.radii.size();
  for (int copy = 0; copy < 20; ++copy) {
    for (std::size_t i = 0; i < n; ++i) {
      s.centres.push_back(s.centres[i]);
      s.radii.push_back(s.radii[i]);
    }
  }
  omp_set_num_threads(1);
  const Profile one = radial_profile(s, cylinder, ProfileParameters{});
  const Profile wall_one = wall_distance_profile(s, cylinder, ProfileParameters{});
  omp_set_num_threads(3);
  const Profile three = radial_profile(s, cylinder, ProfileParameters{});
  const Profile wall_three = wall_distance_profile(s, cylinder, ProfileParameters{});
  EXPECT_EQ(one.sphere_volume, three.sphere_volume);
  EXPECT_EQ(wall_one.sphere_volume, wall_three.sphere_volume);
}

TEST(Profiles, BadParametersThrow) {
  const geometry::Cylinder cylinder(1.0, 1.0);
  const Spheres s{{{0, 0, 0.5}}, {0.1}};
  EXPECT_THROW(axial_profile(s, cylinder, ProfileParameters{-0.1}), std::invalid_argument);
  EXPECT_THROW(axial_profile(s, cylinder, ProfileParameters{std::nan("")}), std::invalid_argument);
  EXPECT_THROW(axial_profile(s, cylinder, ProfileParameters{INFINITY}), std::invalid_argument);
  EXPECT_THROW(axial_profile(s, cylinder, ProfileParameters{1e-9}), std::invalid_argument);
  EXPECT_THROW(axial_profile(Spheres{}, cylinder, ProfileParameters{}), std::invalid_argument);
  EXPECT_NO_THROW(axial_profile(Spheres{}, cylinder, ProfileParameters{0.1}));
  EXPECT_THROW(axial_profile(Spheres{{{0, 0, 0.5}}, {}}, cylinder, ProfileParameters{0.1}),
               std::invalid_argument);
  EXPECT_THROW(axial_profile(Spheres{{{0, 0, 0.5}}, {-1.0}}, cylinder, ProfileParameters{0.1}),
               std::invalid_argument);
  EXPECT_THROW(radial_profile(s, geometry::Box({1, 1, 1}), ProfileParameters{}),
               std::invalid_argument);
  EXPECT_THROW(wall_distance_profile(s, geometry::Box({1, 1, 1}, {true, true, true}),
                                     ProfileParameters{}),
               std::invalid_argument);
  try {
    axial_profile(s, cylinder, ProfileParameters{-0.1});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bin_width"), std::string::npos) << e.what();
  }
}

}  // namespace
