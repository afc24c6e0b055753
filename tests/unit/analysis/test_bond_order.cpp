#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "pebblepack/analysis/bond_order.h"
#include "pebblepack/core/random.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/geometry/spherical_container.h"

#include "reference_packing.h"

namespace pa = pebblepack::analysis;
namespace pg = pebblepack::geometry;
using pebblepack::core::Vec3;

namespace {

using pebblepack::test::BARANAU;
using pebblepack::test::BARANAU_EDGE;
using pebblepack::test::read_baranau;

/// A lattice: basis points in a rectangular cell, nearest-neighbour distance 1.
struct Lattice {
  Vec3 cell;
  std::vector<Vec3> basis;
};

const double SQRT2 = std::sqrt(2.0);
const double SQRT3 = std::sqrt(3.0);

Lattice fcc() {
  const double a = SQRT2;
  return {{a, a, a}, {{0, 0, 0}, {a / 2, a / 2, 0}, {a / 2, 0, a / 2}, {0, a / 2, a / 2}}};
}
Lattice hcp() {
  const double c = std::sqrt(8.0 / 3.0);
  return {{1.0, SQRT3, c},
          {{0, 0, 0}, {0.5, SQRT3 / 2, 0}, {0.5, SQRT3 / 6, c / 2}, {0, 2 * SQRT3 / 3, c / 2}}};
}
Lattice bcc() {
  const double a = 2.0 / SQRT3;
  return {{a, a, a}, {{0, 0, 0}, {a / 2, a / 2, a / 2}}};
}
Lattice simple_cubic() { return {{1, 1, 1}, {{0, 0, 0}}}; }

/// `repeats` cells of `lattice` along each axis (radius 0.5), offset by `origin`.
pa::Spheres build(const Lattice& lattice, std::array<int, 3> repeats, Vec3 origin = {}) {
  pa::Spheres s;
  for (int i = 0; i < repeats[0]; ++i) {
    for (int j = 0; j < repeats[1]; ++j) {
      for (int k = 0; k < repeats[2]; ++k) {
        for (const Vec3& b : lattice.basis) {
          s.centres.push_back(origin + Vec3{i * lattice.cell.x + b.x, j * lattice.cell.y + b.y,
                                            k * lattice.cell.z + b.z});
          s.radii.push_back(0.5);
        }
      }
    }
  }
  return s;
}

/// The 12 vertices of an icosahedron at distance 1 from the origin.
std::vector<Vec3> icosahedron() {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> v;
  for (double s1 : {-1.0, 1.0}) {
    for (double s2 : {-phi, phi}) {
      v.push_back({0, s1, s2});
      v.push_back({s1, s2, 0});
      v.push_back({s2, 0, s1});
    }
  }
  for (Vec3& p : v) p *= 1.0 / norm(p);
  return v;
}

/// Rotation of `p` about the unit `axis` by `angle` (Rodrigues).
Vec3 rotate(const Vec3& p, const Vec3& axis, double angle) {
  const Vec3 cross{axis.y * p.z - axis.z * p.y, axis.z * p.x - axis.x * p.z,
                   axis.x * p.y - axis.y * p.x};
  return std::cos(angle) * p + std::sin(angle) * cross +
         (1.0 - std::cos(angle)) * dot(axis, p) * axis;
}

struct Expected {
  double q6;
  double q4;
};
constexpr Expected FCC{0.5745, 0.1909};
constexpr Expected HCP{0.4848, 0.0972};
constexpr Expected BCC{0.6285, 0.5092};
constexpr Expected SC{0.3536, 0.7638};
constexpr Expected ICOSAHEDRON{0.6633, 0.0000};

void expect_periodic_lattice(const Lattice& lattice, std::array<int, 3> repeats,
                             const pa::BondOrderParameters& p, Expected expected,
                             std::size_t bonds) {
  const pa::Spheres s = build(lattice, repeats);
  const pg::PeriodicBox box(
      {repeats[0] * lattice.cell.x, repeats[1] * lattice.cell.y, repeats[2] * lattice.cell.z});
  const pa::BondOrder order = pa::bond_order(s, box, p);
  ASSERT_EQ(order.q6.size(), s.centres.size());
  for (std::size_t i = 0; i < s.centres.size(); ++i) {
    ASSERT_EQ(order.neighbour_count[i], bonds) << "sphere " << i;
    EXPECT_NEAR(order.q6[i], expected.q6, 1e-4) << "sphere " << i;
    EXPECT_NEAR(order.q4[i], expected.q4, 1e-4) << "sphere " << i;
  }
  EXPECT_NEAR(order.mean_q6, expected.q6, 1e-4);
  EXPECT_NEAR(order.mean_q4, expected.q4, 1e-4);
  EXPECT_DOUBLE_EQ(order.mean_neighbours, static_cast<double>(bonds));
  EXPECT_EQ(order.interior_count, s.centres.size());
}

pa::BondOrderParameters nearest(std::size_t k) {
  pa::BondOrderParameters p;
  p.rule = pa::NeighbourRule::nearest;
  p.nearest = k;
  return p;
}

/// A rotated block of `lattice` in a walled box; q of the sphere nearest the box centre.
void expect_rotated_lattice(const Lattice& lattice, const pa::BondOrderParameters& p,
                            Expected expected, std::size_t bonds) {
  const pg::Box box({12.0, 12.0, 12.0});
  const Vec3 centre{6.0, 6.0, 6.0};
  const pa::Spheres block = build(lattice, {6, 4, 5});
  Vec3 mean{};
  for (const Vec3& c : block.centres) mean += c;
  mean *= 1.0 / static_cast<double>(block.centres.size());
  Vec3 axis{0.3, -0.5, 0.8};
  axis *= 1.0 / norm(axis);
  pa::Spheres s;
  std::size_t middle = 0;
  for (const Vec3& c : block.centres) {
    s.centres.push_back(centre + rotate(c - mean, axis, 0.7345));
    s.radii.push_back(0.5);
    if (norm(s.centres.back() - centre) < norm(s.centres[middle] - centre)) {
      middle = s.centres.size() - 1;
    }
  }
  const pa::BondOrder order = pa::bond_order(s, box, p);
  EXPECT_EQ(order.neighbour_count[middle], bonds);
  EXPECT_NEAR(order.q6[middle], expected.q6, 1e-4);
  EXPECT_NEAR(order.q4[middle], expected.q4, 1e-4);
}

/// Y_lm from the standard library (std::sph_legendre), for the brute-force oracle.
std::complex<double> ylm(int l, int m, const Vec3& d) {
  const double theta = std::acos(std::clamp(d.z / norm(d), -1.0, 1.0));
  const double phi = std::atan2(d.y, d.x);
  const int am = std::abs(m);
  std::complex<double> y = std::sph_legendre(l, am, theta) * std::polar(1.0, am * phi);
  if (m < 0) y = std::conj(y) * (am % 2 == 0 ? 1.0 : -1.0);
  return y;
}

double brute_q(int l, const std::vector<Vec3>& bonds) {
  double sum = 0.0;
  for (int m = -l; m <= l; ++m) {
    std::complex<double> q = 0.0;
    for (const Vec3& b : bonds) q += ylm(l, m, b);
    q /= static_cast<double>(bonds.size());
    sum += std::norm(q);
  }
  return std::sqrt(4.0 * std::numbers::pi / (2.0 * l + 1.0) * sum);
}

}  // namespace

TEST(BondOrder, IdealLatticesInPeriodicBoxes) {
  expect_periodic_lattice(fcc(), {4, 4, 4}, {}, FCC, 12);
  expect_periodic_lattice(hcp(), {4, 3, 3}, {}, HCP, 12);
  expect_periodic_lattice(simple_cubic(), {5, 5, 5}, {}, SC, 6);
  expect_periodic_lattice(bcc(), {4, 4, 4}, nearest(8), BCC, 8);
  expect_periodic_lattice(fcc(), {4, 4, 4}, nearest(12), FCC, 12);
  expect_periodic_lattice(simple_cubic(), {5, 5, 5}, nearest(6), SC, 6);
  pa::BondOrderParameters bcc_cutoff;  // between the first (1) and second (1.1547) shells
  bcc_cutoff.cutoff = 1.1;
  expect_periodic_lattice(bcc(), {4, 4, 4}, bcc_cutoff, BCC, 8);
}

TEST(BondOrder, GlobalOrderOfAPerfectCrystalEqualsLocal) {
  const pa::Spheres s = build(fcc(), {4, 4, 4});
  const pg::PeriodicBox box({4 * SQRT2, 4 * SQRT2, 4 * SQRT2});
  const pa::BondOrder order = pa::bond_order(s, box, {});
  EXPECT_NEAR(order.global_q6, FCC.q6, 1e-4);
  EXPECT_NEAR(order.global_q4, FCC.q4, 1e-4);
}

TEST(BondOrder, RotatedLatticesGiveTheSameValues) {
  expect_rotated_lattice(fcc(), {}, FCC, 12);
  expect_rotated_lattice(hcp(), {}, HCP, 12);
  expect_rotated_lattice(simple_cubic(), {}, SC, 6);
  expect_rotated_lattice(bcc(), nearest(8), BCC, 8);
}

TEST(BondOrder, Icosahedron) {
  Vec3 axis{-0.2, 0.9, 0.4};
  axis *= 1.0 / norm(axis);
  for (double angle : {0.0, 1.234}) {
    pa::Spheres s;
    s.centres.push_back({0, 0, 0});
    for (const Vec3& v : icosahedron()) s.centres.push_back(rotate(v, axis, angle));
    s.radii.assign(s.centres.size(), 0.5);
    const pa::BondOrder order = pa::bond_order(s, pg::SphericalContainer(10.0), nearest(12));
    EXPECT_EQ(order.neighbour_count[0], 12u);
    EXPECT_NEAR(order.q6[0], ICOSAHEDRON.q6, 1e-4);
    EXPECT_NEAR(order.q4[0], ICOSAHEDRON.q4, 1e-4);
  }
}

TEST(BondOrder, OneAndTwoBondsFollowTheAdditionTheorem) {
  // One bond: q_l = 1; two bonds at angle gamma: q_l^2 = (1 + P_l(cos gamma)) / 2.
  auto engine = pebblepack::core::make_random_engine(3);
  for (int trial = 0; trial < 20; ++trial) {
    const auto u = [&] { return pebblepack::core::uniform01(engine); };
    const Vec3 a{0.6 + 0.5 * u(), 0.6 + 0.5 * u(), 0.6 + 0.5 * u()};
    pa::Spheres s;
    s.centres = {{5, 5, 5}, Vec3{5, 5, 5} + a};
    s.radii = {0.5, 0.5};
    pa::BondOrderParameters p;
    p.cutoff = 2.5;
    pa::BondOrder order = pa::bond_order(s, pg::Box({10, 10, 10}), p);
    EXPECT_NEAR(order.q4[0], 1.0, 1e-12);
    EXPECT_NEAR(order.q6[1], 1.0, 1e-12);
    const Vec3 b{-0.4 - 0.8 * u(), 1.2 * u() - 0.6, 0.9 - 1.8 * u()};
    s.centres.push_back(Vec3{5, 5, 5} + b);
    s.radii.push_back(0.5);
    p.cutoff = 1.6;  // the two outer spheres at most ~2.9 apart: keep only bonds to sphere 0
    order = pa::bond_order(s, pg::Box({10, 10, 10}), p);
    if (order.neighbour_count[0] != 2 || norm(a - b) < p.cutoff) continue;
    const double cosine = dot(a, b) / (norm(a) * norm(b));
    EXPECT_NEAR(order.q4[0], std::sqrt((1.0 + std::legendre(4, cosine)) / 2.0), 1e-12);
    EXPECT_NEAR(order.q6[0], std::sqrt((1.0 + std::legendre(6, cosine)) / 2.0), 1e-12);
  }
}

TEST(BondOrder, MatchesBruteForceOnRandomSpheres) {
  // Random spheres in a mixed box; bonds and q_l against all pairs and std::sph_legendre.
  const pg::Box box({9.0, 8.0, 7.0}, {true, false, false});
  auto engine = pebblepack::core::make_random_engine(5);
  pa::Spheres s;
  for (int i = 0; i < 600; ++i) {
    s.centres.push_back(box.sample_interior(engine, 0.0));
    s.radii.push_back(0.4 + 0.2 * pebblepack::core::uniform01(engine));
  }
  const double diameter = pa::mean_diameter(s);
  for (const pa::BondOrderParameters& p : {pa::BondOrderParameters{}, nearest(10)}) {
    const pa::BondOrder order = pa::bond_order(s, box, p);
    const std::vector<std::uint8_t> interior = pa::interior_spheres(s, box, diameter);
    double mean6 = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < s.centres.size(); ++i) {
      std::vector<std::pair<double, std::size_t>> all;
      for (std::size_t j = 0; j < s.centres.size(); ++j) {
        if (j != i) all.emplace_back(norm(pa::separation(box, s.centres[i], s.centres[j])), j);
      }
      std::sort(all.begin(), all.end());
      std::vector<Vec3> bonds;
      for (const auto& [d, j] : all) {
        if (p.rule == pa::NeighbourRule::cutoff ? d < p.cutoff * diameter
                                                : bonds.size() < p.nearest) {
          bonds.push_back(pa::separation(box, s.centres[i], s.centres[j]));
        }
      }
      ASSERT_EQ(order.neighbour_count[i], bonds.size()) << "sphere " << i;
      const double q6 = bonds.empty() ? 0.0 : brute_q(6, bonds);
      const double q4 = bonds.empty() ? 0.0 : brute_q(4, bonds);
      EXPECT_NEAR(order.q6[i], q6, 1e-10);
      EXPECT_NEAR(order.q4[i], q4, 1e-10);
      if (interior[i]) {
        mean6 += q6;
        ++count;
      }
    }
    ASSERT_GT(count, 0u);
    EXPECT_EQ(order.interior_count, count);
    EXPECT_NEAR(order.mean_q6, mean6 / count, 1e-10);
  }
}

TEST(BondOrder, RejectsBadParameters) {
  pa::Spheres s;
  s.centres = {{1, 1, 1}, {2, 1, 1}};
  s.radii = {0.5, 0.5};
  pa::BondOrderParameters p;
  p.cutoff = 0.0;
  EXPECT_THROW(pa::bond_order(s, pg::Box({4, 4, 4}), p), std::invalid_argument);
  p.cutoff = 2.5;  // 2.5 diameters: beyond half the periodic edge 4
  EXPECT_THROW(pa::bond_order(s, pg::PeriodicBox({4, 4, 4}), p), std::invalid_argument);
  EXPECT_THROW(pa::bond_order(s, pg::Box({4, 4, 4}), nearest(0)), std::invalid_argument);
}

TEST(BondOrder, BaranauReferencePacking) {
  const pa::Spheres spheres = read_baranau();
  if (spheres.centres.empty()) {
    GTEST_SKIP() << "reference folder " << BARANAU << " is absent";
  }
  const pg::PeriodicBox box({BARANAU_EDGE, BARANAU_EDGE, BARANAU_EDGE});
  const pa::BondOrder cutoff = pa::bond_order(spheres, box, {});
  EXPECT_NEAR(cutoff.global_q6, 0.0150, 0.01 * 0.0150);
  EXPECT_NEAR(cutoff.mean_q6, 0.4440, 0.01 * 0.4440);
  EXPECT_NEAR(cutoff.mean_neighbours, 10.70, 0.01 * 10.70);
  // The generator's own orders.txt (Global 0.015043, Local 0.444016) took the cutoff 1.2 times
  // its nominal diameter, the stored d: with that cutoff the values agree to all their digits.
  std::ifstream in(BARANAU / "packing.xyzd", std::ios::binary);
  double xyzd[4];
  ASSERT_TRUE(in.read(reinterpret_cast<char*>(xyzd), sizeof xyzd));
  pa::BondOrderParameters nominal;
  nominal.cutoff = 1.2 * xyzd[3];
  const pa::BondOrder generator = pa::bond_order(spheres, box, nominal);
  EXPECT_NEAR(generator.global_q6, 0.015043, 5e-7);
  EXPECT_NEAR(generator.mean_q6, 0.444016, 5e-7);
  const pa::BondOrder twelve = pa::bond_order(spheres, box, nearest(12));
  EXPECT_NEAR(twelve.mean_q6, 0.416, 0.01 * 0.416);
  EXPECT_DOUBLE_EQ(twelve.mean_neighbours, 12.0);
}
