// Tests of single Jodrey-Tory iterations (docs/design.md §1) on small systems in the unit
// periodic box with explicit start centres: the worst pair against a brute-force argmin of
// Eq. 2, the move split of Eq. 3, the contraction of Eq. 1, the start radius, the tracked
// minimum against brute force over whole runs, and independence of the result from the Verlet
// skin.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "pebblepack/core/random.h"
#include "pebblepack/geometry/container.h"
#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/packing/jodrey_tory.h"
#include "pebblepack/packing/jodrey_tory_parameters.h"
#include "pebblepack/psd/size_distribution.h"

namespace {

using pebblepack::core::make_random_engine;
using pebblepack::core::RandomEngine;
using pebblepack::core::uniform01;
using pebblepack::core::Vec3;
using pebblepack::geometry::PeriodicBox;
using pebblepack::packing::JodreyTory;
using pebblepack::packing::JodreyToryParameters;

constexpr double PI = std::numbers::pi;

/// Minimum image of b - a in the unit box, per axis d - round(d).
Vec3 unit_box_image(const Vec3& a, const Vec3& b) {
  Vec3 d = b - a;
  for (int ax = 0; ax < 3; ++ax) d[ax] -= std::floor(d[ax] + 0.5);
  return d;
}

double unit_box_distance(const Vec3& a, const Vec3& b) {
  return pebblepack::core::norm(unit_box_image(a, b));
}

std::vector<Vec3> random_centres(std::size_t n, std::uint64_t seed) {
  RandomEngine engine = make_random_engine(seed, 17);
  std::vector<Vec3> c(n);
  for (Vec3& p : c) p = {uniform01(engine), uniform01(engine), uniform01(engine)};
  return c;
}

/// A binary mix of diameters 1 and 0.5 (size factors 1 and 1/2), alternating.
std::vector<double> alternating_binary(std::size_t n, double large, double small) {
  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i) d[i] = i % 2 == 0 ? large : small;
  return d;
}

std::pair<std::size_t, std::size_t> sorted_pair(std::size_t a, std::size_t b) {
  return {std::min(a, b), std::max(a, b)};
}

std::vector<Vec3> centres_of(const JodreyTory& jt) {
  std::vector<Vec3> c(jt.size());
  for (std::size_t i = 0; i < jt.size(); ++i) c[i] = jt.centre(i);
  return c;
}

std::vector<double> size_factors_of(const JodreyTory& jt) {
  std::vector<double> f(jt.size());
  for (std::size_t i = 0; i < jt.size(); ++i) f[i] = jt.size_factor(i);
  return f;
}

double sum_f3(const std::vector<double>& f) {
  double s = 0.0;
  for (double x : f) s += x * x * x;
  return s;
}

/// Brute-force Eq. 2: the pair (i < j) minimising delta(i,j) / (f_i + f_j), its value, and the
/// second smallest value (to tell whether the minimum is unambiguous).
struct BruteWorst {
  std::size_t i = 0;
  std::size_t j = 0;
  double value = INFINITY;
  double second = INFINITY;
};

BruteWorst brute_force_worst(const std::vector<Vec3>& c, const std::vector<double>& f) {
  BruteWorst w;
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (std::size_t j = i + 1; j < c.size(); ++j) {
      const double s = unit_box_distance(c[i], c[j]) / (f[i] + f[j]);
      if (s < w.value) {
        w.second = w.value;
        w = {i, j, s, w.second};
      } else if (s < w.second) {
        w.second = s;
      }
    }
  }
  return w;
}

/// Checks one iteration in full: the state before it, the move and the contraction. Sets
/// `exponent` to the j of Eq. 1 used (-1 if there was no contraction).
void check_one_step(JodreyTory& jt, double contraction_rate, int n, double initial_outer,
                    const std::vector<double>& f, int& exponent) {
  exponent = -1;
  const std::size_t count = jt.size();
  const std::vector<Vec3> before = centres_of(jt);
  const double outer_before = jt.outer_radius_scale();
  const double nominal_before = jt.nominal_packing_fraction();
  ASSERT_FALSE(jt.finished());

  // phi_n = sum (4/3) pi (f r_out)^3 / V with V = 1.
  ASSERT_NEAR(nominal_before, 4.0 / 3.0 * PI * sum_f3(f) * std::pow(outer_before, 3),
              1e-12 * nominal_before);

  // Worst pair: brute-force argmin of Eq. 2.
  const BruteWorst brute = brute_force_worst(before, f);
  auto [p, q] = jt.worst_pair();
  ASSERT_NE(p, q);
  ASSERT_LT(p, count);
  ASSERT_LT(q, count);
  const std::size_t I = std::min(p, q);
  const std::size_t J = std::max(p, q);
  const double worst_value = unit_box_distance(before[I], before[J]) / (f[I] + f[J]);
  ASSERT_NEAR(worst_value, brute.value, 1e-12 * brute.value + 1e-300);
  if (brute.second > brute.value * (1.0 + 1e-9)) {
    ASSERT_EQ(I, brute.i) << "worst pair (" << I << "," << J << ") but brute force (" << brute.i
                          << "," << brute.j << ")";
    ASSERT_EQ(J, brute.j);
  }
  ASSERT_NEAR(jt.inner_radius_scale(), brute.value, 1e-12 * brute.value + 1e-300);
  ASSERT_LT(jt.inner_radius_scale(), outer_before);

  const bool more = jt.step();
  EXPECT_EQ(more, !jt.finished());
  const std::vector<Vec3> after = centres_of(jt);

  // No other sphere moved, not even by one bit.
  for (std::size_t k = 0; k < count; ++k) {
    if (k == I || k == J) continue;
    ASSERT_EQ(after[k], before[k]) << "sphere " << k << " moved";
  }

  // Eq. 3: I moves by omega f_J^n / (f_I^n + f_J^n) away from J, J by the rest away from I,
  // along the line of centres.
  const Vec3 line = unit_box_image(before[I], before[J]);
  const double delta = pebblepack::core::norm(line);
  const double omega = (f[I] + f[J]) * outer_before - delta;
  ASSERT_GT(omega, 0.0);
  const double wI = std::pow(f[J], n);
  const double wJ = std::pow(f[I], n);
  const double dI = omega * wI / (wI + wJ);
  const double dJ = omega - dI;
  const Vec3 moveI = unit_box_image(before[I], after[I]);  // centres may wrap
  const Vec3 moveJ = unit_box_image(before[J], after[J]);
  if (delta > 0.0) {
    const Vec3 u = line * (1.0 / delta);
    for (int ax = 0; ax < 3; ++ax) {
      ASSERT_NEAR(moveI[ax], -dI * u[ax], 1e-13) << "sphere " << I << " axis " << ax;
      ASSERT_NEAR(moveJ[ax], dJ * u[ax], 1e-13) << "sphere " << J << " axis " << ax;
    }
  }
  ASSERT_NEAR(pebblepack::core::norm(moveI), dI, 1e-13);
  ASSERT_NEAR(pebblepack::core::norm(moveJ), dJ, 1e-13);
  // The pair now just touches at the outer radii used for the move.
  const double touching = (f[I] + f[J]) * outer_before;
  ASSERT_NEAR(unit_box_distance(after[I], after[J]), touching, 1e-12 * touching);
  if (n == 3) {
    // n = 3 keeps the pair's centre of mass (masses f^3).
    const Vec3 mass_shift = moveI * std::pow(f[I], 3) + moveJ * std::pow(f[J], 3);
    ASSERT_NEAR(pebblepack::core::norm(mass_shift), 0.0, 1e-14);
  }

  // Eq. 1 with phi_n from r_out before the contraction and phi_t after the move.
  const double true_after = jt.true_packing_fraction();
  const double gap = nominal_before - true_after;
  const double outer_after = jt.outer_radius_scale();
  if (gap > 0.0) {
    const double j = std::max(0.0, std::floor(-std::log10(gap)));
    exponent = static_cast<int>(j);
    const double tau_before = outer_before / initial_outer;
    const double expected = initial_outer * (tau_before - std::pow(0.5, j) * contraction_rate /
                                                              static_cast<double>(count));
    ASSERT_NEAR(outer_after, expected, 1e-12 * expected)
        << "gap " << gap << ", j " << j << ", r_out before " << outer_before;
  } else {
    ASSERT_EQ(outer_after, outer_before);
    ASSERT_TRUE(jt.finished());
  }
  ASSERT_EQ(jt.nominal_packing_fraction() > 0.0, true);
}

struct StepCase {
  int move_exponent;
  std::size_t count;
};

void PrintTo(const StepCase& c, std::ostream* os) {
  *os << "n = " << c.move_exponent << ", N = " << c.count;
}

class JodreyToryStep : public ::testing::TestWithParam<StepCase> {};

TEST_P(JodreyToryStep, EachIterationFollowsEquations1To3) {
  const StepCase c = GetParam();
  JodreyToryParameters params;
  params.contraction_rate = 1e-2;
  params.move_exponent = c.move_exponent;
  const PeriodicBox box;
  const auto diameters = alternating_binary(c.count, 1.0, 0.5);
  const auto start = random_centres(c.count, 1000 + c.move_exponent);
  JodreyTory jt(box, diameters, params, start);

  // Start: no renumbering, f = d / d_max, phi_n = 1 with r_out(0) = (3V / (4 pi sum f^3))^(1/3).
  ASSERT_EQ(jt.size(), c.count);
  const std::vector<double> f = size_factors_of(jt);
  for (std::size_t i = 0; i < c.count; ++i) {
    // The engine may store positions at a finite resolution: equal to ~1e-16 of the edge.
    for (int ax = 0; ax < 3; ++ax) ASSERT_NEAR(jt.centre(i)[ax], start[i][ax], 1e-15) << i;
    ASSERT_EQ(f[i], diameters[i] / 1.0);
  }
  const double initial_outer = std::cbrt(3.0 * 1.0 / (4.0 * PI * sum_f3(f)));
  EXPECT_NEAR(jt.outer_radius_scale(), initial_outer, 1e-12 * initial_outer);
  EXPECT_NEAR(jt.nominal_packing_fraction(), 1.0, 1e-12);
  EXPECT_EQ(jt.iterations(), 0u);

  // The whole run, so that Eq. 1 is seen with j = 0, 1, 2, ... as phi_n - phi_t shrinks.
  int largest_exponent = -1;
  for (int s = 0; s < 100'000 && !jt.finished(); ++s) {
    int exponent = -1;
    check_one_step(jt, params.contraction_rate, c.move_exponent, initial_outer, f, exponent);
    if (::testing::Test::HasFatalFailure()) {
      ADD_FAILURE() << "at step " << s << ", n = " << c.move_exponent;
      return;
    }
    ASSERT_EQ(jt.iterations(), static_cast<std::uint64_t>(s) + 1);
    largest_exponent = std::max(largest_exponent, exponent);
  }
  EXPECT_TRUE(jt.finished());
  EXPECT_GE(largest_exponent, 2);
}

INSTANTIATE_TEST_SUITE_P(MoveExponents, JodreyToryStep,
                         ::testing::Values(StepCase{0, 120}, StepCase{1, 120}, StepCase{2, 160},
                                           StepCase{3, 200}),
                         [](const ::testing::TestParamInfo<StepCase>& info) {
                           // (Not "n" + to_string: GCC 12 warns falsely there, bug 105329.)
                           std::string name = std::to_string(info.param.move_exponent);
                           name.insert(name.begin(), 'n');
                           return name;
                         });

TEST(JodreyToryStart, GivenOuterRadiusIsTheContractionReference) {
  // With r_out(0) fixed by the caller, phi_n(0) follows from it and Eq. 1 contracts relative to
  // it.
  const std::size_t count = 150;
  JodreyToryParameters params;
  params.contraction_rate = 5e-3;
  const PeriodicBox box;
  const auto diameters = alternating_binary(count, 2.0, 1.0);
  std::vector<double> f(count);
  for (std::size_t i = 0; i < count; ++i) f[i] = diameters[i] / 2.0;
  const double natural = std::cbrt(3.0 / (4.0 * PI * sum_f3(f)));
  const double given = 0.9 * natural;
  JodreyTory jt(box, diameters, params, random_centres(count, 5), given);
  EXPECT_EQ(jt.outer_radius_scale(), given);
  EXPECT_NEAR(jt.nominal_packing_fraction(), 0.9 * 0.9 * 0.9, 1e-12);
  int largest_exponent = -1;
  for (int s = 0; s < 100'000 && !jt.finished(); ++s) {
    int exponent = -1;
    check_one_step(jt, params.contraction_rate, params.move_exponent, given, f, exponent);
    if (::testing::Test::HasFatalFailure()) return;
    largest_exponent = std::max(largest_exponent, exponent);
  }
  EXPECT_TRUE(jt.finished());
  EXPECT_GE(largest_exponent, 2);
}

TEST(JodreyToryStart, NonCubicBoxUsesItsVolume) {
  // r_out(0) = (3 V / (4 pi sum f^3))^(1/3) with V = Lx Ly Lz.
  const std::size_t count = 300;
  const PeriodicBox box({1.0, 1.25, 0.8});
  const auto diameters = alternating_binary(count, 1.0, 0.5);
  RandomEngine engine = make_random_engine(6);
  std::vector<Vec3> start(count);
  for (Vec3& p : start) p = {uniform01(engine), 1.25 * uniform01(engine), 0.8 * uniform01(engine)};
  JodreyTory jt(box, diameters, JodreyToryParameters{}, start);
  const double s3 = count / 2 * (1.0 + 0.125);
  EXPECT_NEAR(jt.outer_radius_scale(), std::cbrt(3.0 * box.volume() / (4.0 * PI * s3)), 1e-14);
  EXPECT_NEAR(jt.nominal_packing_fraction(), 1.0, 1e-12);
}

/// Runs to the end, checking after every iteration that the tracked r_in is the brute-force one
/// whenever r_out > r_in.
std::uint64_t run_checking_inner(JodreyTory& jt, std::uint64_t max_steps) {
  std::uint64_t checked = 0;
  while (jt.iterations() < max_steps) {
    const double outer = jt.outer_radius_scale();
    const double inner = jt.inner_radius_scale();
    if (outer > inner) {
      const double brute = jt.brute_force_inner_radius_scale();
      EXPECT_NEAR(inner, brute, 1e-12 * brute) << "after " << jt.iterations() << " iterations";
      if (::testing::Test::HasFailure()) return checked;
      ++checked;
    }
    if (!jt.step()) break;
  }
  return checked;
}

TEST(JodreyToryTrackedMinimum, EqualsBruteForceThroughAWholeRunOfEqualSpheres) {
  const std::size_t count = 200;
  JodreyToryParameters params;
  params.contraction_rate = 1e-2;
  const PeriodicBox box;
  JodreyTory jt(box, pebblepack::psd::equal_diameters(count, 1.0), params,
                random_centres(count, 7));
  const std::uint64_t checked = run_checking_inner(jt, 200'000);
  EXPECT_TRUE(jt.finished());
  EXPECT_GT(checked, 1000u);
  EXPECT_GE(jt.inner_radius_scale() * (1.0 + 1e-12), jt.outer_radius_scale());  // the stopping rule
}

TEST(JodreyToryTrackedMinimum, EqualsBruteForceThroughAWholeRunOfARatio3Mixture) {
  // Ratio 3 at a large-sphere volume share of 0.7 (the paper's best mixture).
  const std::size_t count = 300;
  JodreyToryParameters params;
  params.contraction_rate = 1e-2;
  params.move_exponent = 1;
  const PeriodicBox box;
  const auto diameters = pebblepack::psd::binary_diameters(count, 3.0, 1.0, 0.7);
  JodreyTory jt(box, diameters, params, random_centres(count, 8));
  const std::uint64_t checked = run_checking_inner(jt, 200'000);
  EXPECT_TRUE(jt.finished());
  EXPECT_GT(checked, 1000u);
}

TEST(JodreyToryTrackedMinimum, EqualsBruteForceWithATinySkinAndEveryMoveExponent) {
  // A skin of 1 % of a diameter forces a list rebuild at nearly every move.
  for (int n = 0; n <= 3; ++n) {
    const std::size_t count = 150;
    JodreyToryParameters params;
    params.contraction_rate = 2e-2;
    params.move_exponent = n;
    params.verlet_skin = 0.01;
    const PeriodicBox box({1.0, 1.2, 0.9});
    RandomEngine engine = make_random_engine(9 + n);
    std::vector<Vec3> start(count);
    for (Vec3& p : start) p = {uniform01(engine), 1.2 * uniform01(engine), 0.9 * uniform01(engine)};
    JodreyTory jt(box, alternating_binary(count, 1.0, 0.5), params, start);
    // Brute force in a non-cubic box through the engine's own oracle.
    std::uint64_t checked = 0;
    while (jt.iterations() < 100'000) {
      if (jt.outer_radius_scale() > jt.inner_radius_scale()) {
        const double brute = jt.brute_force_inner_radius_scale();
        ASSERT_NEAR(jt.inner_radius_scale(), brute, 1e-12 * brute)
            << "n = " << n << ", after " << jt.iterations() << " iterations";
        ++checked;
      }
      if (!jt.step()) break;
    }
    EXPECT_GT(checked, 500u);
  }
}

/// Steps two engines in lockstep, expecting identical worst pairs, centres and radii.
/// Every `brute_force_every` iterations (0: never) also checks both tracked minima against brute
/// force.
void expect_identical_runs(JodreyTory& a, JodreyTory& b, int brute_force_every) {
  std::uint64_t steps = 0;
  for (;;) {
    ASSERT_EQ(a.finished(), b.finished()) << "after " << steps << " iterations";
    if (a.finished()) break;
    auto [pa, qa] = a.worst_pair();
    auto [pb, qb] = b.worst_pair();
    ASSERT_EQ(sorted_pair(pa, qa), sorted_pair(pb, qb)) << "worst pair at iteration " << steps;
    if (brute_force_every > 0 && steps % brute_force_every == 0 &&
        a.outer_radius_scale() > a.inner_radius_scale()) {
      const double brute = a.brute_force_inner_radius_scale();
      ASSERT_NEAR(a.inner_radius_scale(), brute, 1e-12 * brute) << "iteration " << steps;
      ASSERT_NEAR(b.inner_radius_scale(), brute, 1e-12 * brute) << "iteration " << steps;
    }
    const bool more_a = a.step();
    const bool more_b = b.step();
    ASSERT_EQ(more_a, more_b);
    ++steps;
    const auto [i, j] = sorted_pair(pa, qa);
    ASSERT_EQ(a.centre(i), b.centre(i)) << "iteration " << steps;
    ASSERT_EQ(a.centre(j), b.centre(j)) << "iteration " << steps;
    ASSERT_EQ(a.outer_radius_scale(), b.outer_radius_scale()) << "iteration " << steps;
    ASSERT_LT(steps, 500'000u) << "run does not finish";
  }
  ASSERT_EQ(a.iterations(), b.iterations());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a.centre(k), b.centre(k)) << "sphere " << k;
  const auto pa = a.run();
  const auto pb = b.run();
  ASSERT_EQ(pa.centres.size(), pb.centres.size());
  for (std::size_t k = 0; k < pa.centres.size(); ++k) {
    ASSERT_EQ(pa.centres[k], pb.centres[k]) << "sphere " << k;
    ASSERT_EQ(pa.radii[k], pb.radii[k]);
  }
  EXPECT_EQ(pa.box_edges, pb.box_edges);
  EXPECT_EQ(pa.packing_fraction, pb.packing_fraction);
  EXPECT_EQ(pa.iterations, pb.iterations);
}

TEST(JodreyToryVerletSkin, SkinNeverChangesTheRunOfEqualSpheres) {
  const std::size_t count = 200;  // skin 1.0 needs N > ~125 in the unit box
  const PeriodicBox box;
  JodreyToryParameters thin;
  thin.contraction_rate = 1e-2;
  thin.verlet_skin = 0.05;
  JodreyToryParameters thick = thin;
  thick.verlet_skin = 1.0;
  const auto d = pebblepack::psd::equal_diameters(count, 1.0);
  const auto start = random_centres(count, 10);
  JodreyTory a(box, d, thin, start);
  JodreyTory b(box, d, thick, start);
  expect_identical_runs(a, b, 1);
}

TEST(JodreyToryVerletSkin, SkinNeverChangesTheRunOfARatio3Mixture) {
  // Ratio 3, phi_L = 0.7: the thick skin needs N > ~360 spheres in the unit box.
  const std::size_t count = 400;
  const PeriodicBox box;
  JodreyToryParameters thin;
  thin.contraction_rate = 1e-2;
  thin.verlet_skin = 0.05;
  JodreyToryParameters thick = thin;
  thick.verlet_skin = 1.0;
  const auto d = pebblepack::psd::binary_diameters(count, 3.0, 1.0, 0.7);
  const auto start = random_centres(count, 11);
  JodreyTory a(box, d, thin, start);
  JodreyTory b(box, d, thick, start);
  expect_identical_runs(a, b, 10);
}

TEST(JodreyToryCoincident, CoincidentStartCentresSeparate) {
  const std::size_t count = 150;
  JodreyToryParameters params;
  params.contraction_rate = 1e-2;
  const PeriodicBox box;
  const auto diameters = alternating_binary(count, 1.0, 0.5);
  auto start = random_centres(count, 12);
  start[17] = start[4];  // f = 0.5 on top of f = 1
  JodreyTory jt(box, diameters, params, start);
  const std::vector<double> f = size_factors_of(jt);
  EXPECT_EQ(jt.inner_radius_scale(), 0.0);
  EXPECT_EQ(jt.brute_force_inner_radius_scale(), 0.0);
  auto [p, q] = jt.worst_pair();
  EXPECT_EQ(sorted_pair(p, q), sorted_pair(4, 17));

  const double outer = jt.outer_radius_scale();
  ASSERT_TRUE(jt.step());
  const Vec3 a = jt.centre(4);
  const Vec3 b = jt.centre(17);
  for (int ax = 0; ax < 3; ++ax) {
    ASSERT_TRUE(std::isfinite(a[ax]));
    ASSERT_TRUE(std::isfinite(b[ax]));
  }
  // They now touch at the outer radii, moved in opposite directions by Eq. 3 (n = 1).
  const double touching = (f[4] + f[17]) * outer;
  EXPECT_NEAR(unit_box_distance(a, b), touching, 1e-12 * touching);
  const Vec3 moveI = unit_box_image(start[4], a);
  const Vec3 moveJ = unit_box_image(start[17], b);
  EXPECT_NEAR(pebblepack::core::norm(moveI), touching * f[17] / (f[4] + f[17]), 1e-13);
  EXPECT_NEAR(pebblepack::core::norm(moveJ), touching * f[4] / (f[4] + f[17]), 1e-13);
  EXPECT_NEAR(pebblepack::core::dot(moveI, moveJ),
              -pebblepack::core::norm(moveI) * pebblepack::core::norm(moveJ), 1e-13);
  for (std::size_t k = 0; k < count; ++k) {
    if (k == 4 || k == 17) continue;
    for (int ax = 0; ax < 3; ++ax) ASSERT_NEAR(jt.centre(k)[ax], start[k][ax], 1e-15) << k;
  }
  // The run goes on to a valid, finite packing, the tracked minimum staying exact.
  run_checking_inner(jt, 100'000);
  ASSERT_TRUE(jt.finished());
  const auto packing = jt.run();
  for (const Vec3& c : packing.centres) {
    for (int ax = 0; ax < 3; ++ax) ASSERT_TRUE(std::isfinite(c[ax]));
  }
  EXPECT_TRUE(std::isfinite(packing.packing_fraction));
  EXPECT_GT(packing.packing_fraction, 0.3);
}

TEST(JodreyToryTermination, EveryRunFinishes) {
  // docs/design.md §1.7: a run never hangs. Sixty small fast runs (N = 150, sizes 1 and 0.5, delta = 2e-2,
  // about 1600 iterations each) must each finish within 30 times that. Seed 2 once stalled:
  // r_out was a few ulp above r_in, phi_n - phi_t rounded to 0, so Eq. 1 was skipped while
  // r_out <= r_in never came true.
  const std::size_t count = 150;
  JodreyToryParameters params;
  params.contraction_rate = 2e-2;
  const PeriodicBox box;
  const auto diameters = alternating_binary(count, 1.0, 0.5);
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    JodreyTory jt(box, diameters, params, random_centres(count, seed));
    while (jt.step() && jt.iterations() < 50'000) {
    }
    EXPECT_TRUE(jt.finished()) << std::setprecision(17) << "seed " << seed << ": no progress after "
                               << jt.iterations()
                               << " iterations; r_out = " << jt.outer_radius_scale()
                               << ", r_in = " << jt.inner_radius_scale() << ", phi_n - phi_t = "
                               << jt.nominal_packing_fraction() - jt.true_packing_fraction();
  }
}

TEST(JodreyToryStep, FinishedEngineDoesNothing) {
  const std::size_t count = 130;
  JodreyToryParameters params;
  params.contraction_rate = 5e-2;
  JodreyTory jt(PeriodicBox(), pebblepack::psd::equal_diameters(count, 1.0), params,
                random_centres(count, 13));
  std::uint64_t guard = 0;
  while (jt.step()) ASSERT_LT(++guard, 100'000u);
  ASSERT_TRUE(jt.finished());
  EXPECT_GE(jt.inner_radius_scale() * (1.0 + 1e-12), jt.outer_radius_scale());  // the stopping rule
  const auto before = centres_of(jt);
  const auto iterations = jt.iterations();
  EXPECT_FALSE(jt.step());
  EXPECT_EQ(jt.iterations(), iterations);
  EXPECT_EQ(centres_of(jt), before);
}

TEST(JodreyToryInput, RejectsBadSetups) {
  const PeriodicBox box;
  const JodreyToryParameters ok;
  const auto d = pebblepack::psd::equal_diameters(200, 1.0);
  // Too few spheres for the box: the contact range would reach half an edge.
  EXPECT_THROW(
      (void)JodreyTory(box, pebblepack::psd::equal_diameters(10, 1.0), ok, random_centres(10, 1)),
      std::invalid_argument);
  EXPECT_THROW((void)JodreyTory(box, {1.0}, ok, random_centres(1, 1)), std::invalid_argument);
  // Start centres: wrong count, none.
  EXPECT_THROW((void)JodreyTory(box, d, ok, random_centres(199, 1)), std::invalid_argument);
  EXPECT_THROW((void)JodreyTory(box, d, ok, std::vector<Vec3>{}), std::invalid_argument);
  // Bad diameters.
  auto bad = d;
  bad[5] = -1.0;
  EXPECT_THROW((void)JodreyTory(box, bad, ok, random_centres(200, 1)), std::invalid_argument);
  bad[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)JodreyTory(box, bad, ok), std::invalid_argument);
  // Bad parameters, each named in the message.
  struct Bad {
    JodreyToryParameters p;
    const char* name;
  };
  std::vector<Bad> cases;
  for (const double rate : {0.0, 1.0, -1e-3, std::numeric_limits<double>::quiet_NaN()}) {
    JodreyToryParameters p;
    p.contraction_rate = rate;
    cases.push_back({p, "contraction_rate"});
  }
  for (const int n : {-1, 4}) {
    JodreyToryParameters p;
    p.move_exponent = n;
    cases.push_back({p, "move_exponent"});
  }
  for (const double skin : {0.0, 2.5, -0.1}) {
    JodreyToryParameters p;
    p.verlet_skin = skin;
    cases.push_back({p, "verlet_skin"});
  }
  for (const Bad& c : cases) {
    try {
      JodreyTory jt(box, d, c.p, random_centres(200, 1));
      ADD_FAILURE() << "no exception for bad " << c.name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
    }
  }
}

}  // namespace
