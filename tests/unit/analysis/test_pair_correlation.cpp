#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pebblepack/analysis/pair_correlation.h"
#include "pebblepack/core/random.h"
#include "pebblepack/geometry/annulus.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/cylinder.h"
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

/// An ideal gas: `count` uniform random points in `container` (no exclusion), radius 0.5 so that
/// the length unit is 1.
pa::Spheres ideal_gas(const pg::Container& container, std::size_t count, std::uint64_t seed) {
  auto engine = pebblepack::core::make_random_engine(seed);
  pa::Spheres s;
  for (std::size_t i = 0; i < count; ++i) {
    s.centres.push_back(container.sample_interior(engine, 0.0));
    s.radii.push_back(0.5);
  }
  return s;
}

/// For an ideal gas every bin of g must be 1 within five standard deviations. Each reference's
/// shell count is Poisson with mean rho V f (f its inside fraction) and is weighted by 1/f, and
/// every pair is counted from both ends, so the relative variance of a bin is at most
/// 2 / (f_min rho V N_ref), f_min a lower bound of the inside fractions (1 without walls).
void expect_ideal_gas(const pg::Container& container, double density, double min_fraction,
                      std::uint64_t seed) {
  const auto count = static_cast<std::size_t>(density * container.volume());
  const pa::Spheres s = ideal_gas(container, count, seed);
  pa::PairCorrelationParameters p;
  p.bin_width = 0.1;
  const pa::PairCorrelation g = pa::pair_correlation(s, container, p);
  ASSERT_EQ(g.g.size(), 30u);
  EXPECT_NEAR(g.number_density, count / container.volume(), 1e-12);
  ASSERT_GT(g.reference_count, 1000u);
  double worst = 0.0;
  for (std::size_t b = 0; b < g.g.size(); ++b) {
    const double volume =
        4.0 / 3.0 * std::numbers::pi * (std::pow(g.upper[b], 3) - std::pow(g.lower[b], 3));
    const double sigma = std::sqrt(
        2.0 / (min_fraction * g.number_density * volume * static_cast<double>(g.reference_count)));
    EXPECT_NEAR(g.g[b], 1.0, 5.0 * sigma) << container.shape() << " bin " << b;
    worst = std::max(worst, std::abs(g.g[b] - 1.0) / sigma);
  }
  // N(r) of an ideal gas: rho 4/3 pi r^3.
  const double expected = g.number_density * 4.0 / 3.0 * std::numbers::pi * 27.0;
  EXPECT_NEAR(g.cumulative.back(), expected,
              5.0 * std::sqrt(2.0 * expected / (min_fraction * g.reference_count)));
  testing::Test::RecordProperty("worst_sigma_" + container.shape(), std::to_string(worst));
}

/// Independent oracle of the inside fraction of a sphere: a fine midpoint rule over
/// (w = cos theta, psi), uniform measure on the sphere, 1500 x 3000 points.
double fine_inside_fraction(const pg::Container& container, const Vec3& c, double r) {
  const int nw = 1500;
  const int npsi = 3000;
  long inside = 0;
  for (int i = 0; i < nw; ++i) {
    const double w = -1.0 + (i + 0.5) * 2.0 / nw;
    const double s = std::sqrt(1.0 - w * w);
    for (int k = 0; k < npsi; ++k) {
      const double psi = (k + 0.5) * 2.0 * std::numbers::pi / npsi;
      const Vec3 p = c + r * Vec3{s * std::cos(psi), s * std::sin(psi), w};
      if (container.signed_distance(p, nullptr) > 0.0) ++inside;
    }
  }
  return static_cast<double>(inside) / (static_cast<double>(nw) * npsi);
}

}  // namespace

TEST(PairCorrelation, ShellInsideFractionAgainstClosedForms) {
  // One flat wall: the cap fraction (1 + h / r) / 2; a sphere container of radius R, centre at
  // distance a: (1 + mu0) / 2 with mu0 = (R^2 - a^2 - r^2) / (2 a r). Both exact to 1/512.
  const pg::Box box({10.0, 10.0, 10.0});
  const pg::SphericalContainer ball(5.0);
  double worst = 0.0;
  for (double h : {0.5, 1.0, 1.7, 2.5}) {
    for (double r = h + 0.013; r < 4.9; r += 0.0731) {
      const double plane = pa::shell_inside_fraction(box, {5.0, 5.0, h}, r);
      EXPECT_NEAR(plane, 0.5 * (1.0 + h / r), 1.0 / 512.0 + 1e-12) << "h " << h << " r " << r;
      const double a = 5.0 - h;
      const double mu0 = std::clamp((25.0 - a * a - r * r) / (2.0 * a * r), -1.0, 1.0);
      const double sphere = pa::shell_inside_fraction(ball, {0.0, a, 0.0}, r);
      EXPECT_NEAR(sphere, 0.5 * (1.0 + mu0), 1.0 / 512.0 + 1e-12) << "a " << a << " r " << r;
      worst = std::max({worst, std::abs(plane - 0.5 * (1.0 + h / r)),
                        std::abs(sphere - 0.5 * (1.0 + mu0))});
    }
  }
  testing::Test::RecordProperty("worst_plane_sphere_error", std::to_string(worst));
  EXPECT_DOUBLE_EQ(pa::shell_inside_fraction(box, {5.0, 5.0, 5.0}, 4.0), 1.0);
}

TEST(PairCorrelation, ShellInsideFractionAtCurvedWallsEdgesAndCorners) {
  // Against a fine midpoint rule (itself good to about 1e-4): curved walls, edges and corners,
  // where no single cap describes the cut. Measured errors up to 0.005 (a box corner); the
  // documented bound is 0.0075.
  const pg::Cylinder tube(4.0, 10.0, true);
  const pg::Cylinder cylinder(4.0, 10.0);
  const pg::Box box({10.0, 10.0, 10.0});
  const pg::Annulus annulus(2.0, 6.0, 10.0, true);
  struct Case {
    const pg::Container* container;
    Vec3 centre;
    double r;
  };
  const std::vector<Case> cases = {
      {&tube, {2.9, 0.0, 5.0}, 1.5},      {&tube, {0.0, -2.0, 5.0}, 2.9},
      {&tube, {2.1, 1.4, 3.0}, 3.0},      {&cylinder, {2.8, 0.0, 1.0}, 2.0},
      {&cylinder, {0.0, 3.0, 1.0}, 3.0},  {&box, {1.0, 1.0, 1.0}, 3.0},
      {&box, {1.0, 1.3, 5.0}, 2.5},       {&box, {1.5, 1.2, 1.1}, 1.9},
      {&annulus, {3.0, 0.0, 5.0}, 1.5},   {&annulus, {0.0, 3.2, 5.0}, 3.0},
      {&annulus, {2.3, 2.3, 5.0}, 2.6},
  };
  double worst = 0.0;
  for (const Case& k : cases) {
    const double fraction = pa::shell_inside_fraction(*k.container, k.centre, k.r);
    const double oracle = fine_inside_fraction(*k.container, k.centre, k.r);
    EXPECT_NEAR(fraction, oracle, 0.0075)
        << k.container->shape() << " at " << k.centre.x << "," << k.centre.y << "," << k.centre.z;
    worst = std::max(worst, std::abs(fraction - oracle));
  }
  testing::Test::RecordProperty("worst_curved_corner_error", std::to_string(worst));
}

TEST(PairCorrelation, IdealGasInPeriodicBox) {
  expect_ideal_gas(pg::PeriodicBox({16.0, 16.0, 16.0}), 3.0, 1.0, 1);
}

// Inside fractions at r <= 3 of centres >= 1 from the walls: >= 2/3 for one flat wall, about
// 0.45 at an edge of two walls, about 0.3 at a corner of three; 0.25 bounds them all.
TEST(PairCorrelation, IdealGasInCylinder) {
  expect_ideal_gas(pg::Cylinder(6.0, 12.0), 4.0, 0.25, 2);
}

TEST(PairCorrelation, IdealGasInWalledBoxAndAnnulus) {
  expect_ideal_gas(pg::Box({11.0, 10.0, 12.0}), 4.0, 0.25, 3);
  expect_ideal_gas(pg::Annulus(3.0, 9.0, 8.0, true), 3.0, 0.25, 4);
}

TEST(PairCorrelation, SimpleCubicShells) {
  // Shells of the simple cubic lattice (spacing 1): 6 at 1, 12 at sqrt 2, 8 at sqrt 3, 6 at 2,
  // 24 at sqrt 5: N(r) is a staircase, g zero between the shells.
  pa::Spheres s;
  const int n = 8;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        s.centres.push_back({i + 0.5, j + 0.5, k + 0.5});
        s.radii.push_back(0.5);
      }
    }
  }
  pa::PairCorrelationParameters p;
  p.bin_width = 0.01;
  const pa::PairCorrelation g = pa::pair_correlation(s, pg::PeriodicBox({8.0, 8.0, 8.0}), p);
  ASSERT_EQ(g.g.size(), 300u);
  EXPECT_EQ(g.reference_count, s.centres.size());
  const auto at = [&](double r) {
    return g.cumulative[static_cast<std::size_t>(std::lround(r / 0.01)) - 1];
  };
  EXPECT_NEAR(at(0.99), 0.0, 1e-9);
  EXPECT_NEAR(at(1.2), 6.0, 1e-9);
  EXPECT_NEAR(at(1.5), 18.0, 1e-9);
  EXPECT_NEAR(at(1.9), 26.0, 1e-9);
  EXPECT_NEAR(at(2.1), 32.0, 1e-9);
  EXPECT_NEAR(at(2.3), 56.0, 1e-9);
  // The bin holding r = 1: 6 centres in a shell of volume V at density 1: g = 6 / V.
  const double volume = 4.0 / 3.0 * std::numbers::pi * (std::pow(1.01, 3) - 1.0);
  EXPECT_NEAR(g.g[100], 6.0 / volume, 1e-9 * 6.0 / volume);
  EXPECT_DOUBLE_EQ(g.g[150], 0.0);
}

TEST(PairCorrelation, RejectsBadParameters) {
  pa::Spheres s;
  s.centres = {{1, 1, 1}, {2, 1, 1}};
  s.radii = {0.5, 0.5};
  pa::PairCorrelationParameters p;
  p.bin_width = 0.0;
  EXPECT_THROW(pa::pair_correlation(s, pg::Box({5, 5, 5}), p), std::invalid_argument);
  p.bin_width = 0.01;
  p.max_distance = -1.0;
  EXPECT_THROW(pa::pair_correlation(s, pg::Box({5, 5, 5}), p), std::invalid_argument);
  p.max_distance = 3.0;  // half the periodic edge is 2.5
  EXPECT_THROW(pa::pair_correlation(s, pg::PeriodicBox({5, 5, 5}), p), std::invalid_argument);
}

TEST(PairCorrelation, BaranauReferencePacking) {
  const pa::Spheres spheres = read_baranau();
  if (spheres.centres.empty()) {
    GTEST_SKIP() << "reference folder " << BARANAU << " is absent";
  }
  const pg::PeriodicBox box({BARANAU_EDGE, BARANAU_EDGE, BARANAU_EDGE});
  pa::PairCorrelationParameters p;
  p.bin_width = 0.01;
  const pa::PairCorrelation fine = pa::pair_correlation(spheres, box, p);
  EXPECT_EQ(fine.reference_count, 10000u);
  // N(r) = 12 is reached at r = 1.30 d (linear interpolation within the crossing bin).
  std::size_t twelve = 0;
  while (fine.cumulative[twelve] < 12.0) ++twelve;
  ASSERT_GT(twelve, 0u);
  const double crossing =
      fine.upper[twelve - 1] + 0.01 * (12.0 - fine.cumulative[twelve - 1]) /
                                   (fine.cumulative[twelve] - fine.cumulative[twelve - 1]);
  EXPECT_NEAR(crossing, 1.30, 0.005);

  p.bin_width = 0.02;
  const pa::PairCorrelation g = pa::pair_correlation(spheres, box, p);
  const auto bin_of = [&](double r) { return static_cast<std::size_t>(r / 0.02); };
  const auto mid = [&](std::size_t b) { return 0.5 * (g.lower[b] + g.upper[b]); };
  const auto argmax = [&](double from, double to) {
    std::size_t best = bin_of(from);
    for (std::size_t b = bin_of(from); b <= bin_of(to); ++b) {
      if (g.g[b] > g.g[best]) best = b;
    }
    return best;
  };
  // First minimum at 1.33-1.40 d. The README's value there, g = 0.56-0.60, is on the scale of
  // the generator's file, whose g column is the properly normalised g times the number density
  // (1.2346 here: it tends to 1.23, not 1, at r = 5-6 d); on our scale that is 0.45-0.49.
  std::size_t minimum = bin_of(1.2);
  for (std::size_t b = bin_of(1.2); b <= bin_of(1.6); ++b) {
    if (g.g[b] < g.g[minimum]) minimum = b;
  }
  EXPECT_GE(mid(minimum), 1.30);
  EXPECT_LE(mid(minimum), 1.42);
  EXPECT_GT(g.g[minimum] * g.number_density, 0.52);
  EXPECT_LT(g.g[minimum] * g.number_density, 0.62);
  // Split second peak: sub-peaks at 1.72-1.73 d and 1.99-2.00 d, a dip between them.
  const std::size_t first_peak = argmax(1.6, 1.86);
  const std::size_t second_peak = argmax(1.9, 2.1);
  EXPECT_NEAR(mid(first_peak), 1.725, 0.03);
  EXPECT_NEAR(mid(second_peak), 1.995, 0.03);
  double dip = g.g[first_peak];
  for (std::size_t b = first_peak; b <= second_peak; ++b) dip = std::min(dip, g.g[b]);
  EXPECT_LT(dip, 0.9 * std::min(g.g[first_peak], g.g[second_peak]));

  // The generator's own pair counts (bins of 0.001 d), summed over our 0.02 bins where their
  // left edges fall; from 1.06 d on, away from the contact spike at 1.0000 d where the bins'
  // offset of 2e-5 d decides which side a contact falls.
  std::ifstream in(BARANAU / "pair_correlation_function.txt");
  ASSERT_TRUE(in) << "pair_correlation_function.txt";
  std::string header;
  std::getline(in, header);
  std::vector<double> reference_count(g.g.size(), 0.0);
  double left = 0.0;
  double pairs = 0.0;
  double value = 0.0;
  double reference_width = 0.0;
  double previous_left = -1.0;
  while (in >> left >> pairs >> value) {
    if (previous_left >= 0.0) reference_width = left - previous_left;
    previous_left = left;
    const auto b = static_cast<std::size_t>((left + 0.0005) / 0.02);
    if (b < reference_count.size()) reference_count[b] += pairs;
  }
  ASSERT_GT(reference_width, 0.0);
  // Their counts are of ordered pairs (each pair from both ends); converted to g with our
  // normalisation; their edges are within 1e-4 of ours up to r = 3.
  std::size_t compared = 0;
  for (std::size_t b = bin_of(1.06); b < bin_of(2.9); ++b) {
    if (g.g[b] < 0.3) continue;
    const double volume =
        4.0 / 3.0 * std::numbers::pi * (std::pow(g.upper[b], 3) - std::pow(g.lower[b], 3));
    const double theirs = reference_count[b] / (10000.0 * g.number_density * volume);
    EXPECT_NEAR(g.g[b], theirs, 0.03 * theirs) << "r = " << mid(b);
    ++compared;
  }
  EXPECT_GT(compared, 70u);
}
