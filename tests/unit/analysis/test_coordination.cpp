#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

#include "pebblepack/analysis/coordination.h"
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

/// Random spheres (radii in [0.3, 0.9]) inside `container`, centres at least their radius from
/// the walls; some overlap, which contact counting does not mind.
pa::Spheres random_spheres(const pg::Container& container, std::size_t count, std::uint64_t seed) {
  auto engine = pebblepack::core::make_random_engine(seed);
  pa::Spheres spheres;
  for (std::size_t i = 0; i < count; ++i) {
    const double r = 0.3 + 0.6 * pebblepack::core::uniform01(engine);
    spheres.radii.push_back(r);
    spheres.centres.push_back(container.sample_interior(engine, r));
  }
  return spheres;
}

/// Brute-force contacts over all pairs, the contact rule written out as the issue states it.
std::vector<std::uint32_t> brute_contacts(const pa::Spheres& s, const pg::Container& container,
                                          double shell) {
  std::vector<std::uint32_t> contacts(s.centres.size(), 0);
  for (std::size_t i = 0; i < s.centres.size(); ++i) {
    for (std::size_t j = i + 1; j < s.centres.size(); ++j) {
      const double distance = norm(pa::separation(container, s.centres[i], s.centres[j]));
      const double gap = distance - s.radii[i] - s.radii[j];
      if (gap < shell * (s.radii[i] + s.radii[j]) / 2.0) {
        ++contacts[i];
        ++contacts[j];
      }
    }
  }
  return contacts;
}

void expect_matches_brute_force(const pg::Container& container, std::size_t count,
                                double shell) {
  const pa::Spheres spheres = random_spheres(container, count, 11);
  pa::CoordinationParameters parameters;
  parameters.contact_shell = shell;
  const pa::Coordination c = pa::coordination(spheres, container, parameters);
  const std::vector<std::uint32_t> brute = brute_contacts(spheres, container, shell);
  ASSERT_EQ(c.contacts.size(), brute.size());
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < brute.size(); ++i) {
    EXPECT_EQ(c.contacts[i], brute[i]) << "sphere " << i;
    pairs += brute[i];
  }
  EXPECT_EQ(c.contact_count * 2, pairs);
  EXPECT_GT(pairs, count) << "the test should see many contacts";
  // Histogram and mean over the interior spheres, against the interior rule itself.
  const std::vector<std::uint8_t> interior =
      pa::interior_spheres(spheres, container, pa::mean_diameter(spheres));
  EXPECT_EQ(c.interior, interior);
  std::vector<std::size_t> histogram;
  std::size_t interior_count = 0;
  double sum = 0.0;
  for (std::size_t i = 0; i < brute.size(); ++i) {
    if (!interior[i]) continue;
    if (histogram.size() <= brute[i]) histogram.resize(brute[i] + 1, 0);
    ++histogram[brute[i]];
    ++interior_count;
    sum += brute[i];
  }
  EXPECT_EQ(c.histogram, histogram);
  EXPECT_EQ(c.interior_count, interior_count);
  ASSERT_GT(interior_count, 0u);
  EXPECT_DOUBLE_EQ(c.mean, sum / static_cast<double>(interior_count));
}

}  // namespace

TEST(Coordination, MatchesBruteForceInWalledBox) {
  expect_matches_brute_force(pg::Box({8.0, 7.0, 9.0}), 700, 0.1);
}

TEST(Coordination, MatchesBruteForceInPeriodicBox) {
  expect_matches_brute_force(pg::PeriodicBox({8.0, 8.5, 9.0}), 800, 0.1);
}

TEST(Coordination, MatchesBruteForceInMixedPeriodicBox) {
  expect_matches_brute_force(pg::Box({8.0, 7.0, 9.0}, {true, false, true}), 700, 0.025);
}

TEST(Coordination, MatchesBruteForceInCylinderAndAnnulus) {
  expect_matches_brute_force(pg::Cylinder(4.5, 8.0), 700, 0.1);
  expect_matches_brute_force(pg::Cylinder(4.5, 8.0, true), 700, 0.05);
  expect_matches_brute_force(pg::Annulus(1.5, 5.5, 8.0, true), 800, 0.1);
}

TEST(Coordination, ContactShellBoundaryForEqualSpheres) {
  // Equal spheres of diameter 1: touching means centre distance < 1 + shell / 2 (1.0125 at 2.5 %).
  const pg::Box box({10.0, 10.0, 10.0});
  pa::Spheres spheres;
  spheres.centres = {{5.0, 5.0, 5.0}, {6.0124, 5.0, 5.0}, {5.0, 6.0126, 5.0}};
  spheres.radii = {0.5, 0.5, 0.5};
  const pa::Coordination c = pa::coordination(spheres, box, {});
  EXPECT_EQ(c.contacts, (std::vector<std::uint32_t>{1, 1, 0}));
  EXPECT_EQ(c.contact_count, 1u);
}

TEST(Coordination, PolydisperseContactShell) {
  // Radii 1 and 0.25: the shell is 0.1 * (1.25) / 2 = 0.0625 of gap at shell = 0.1.
  const pg::Box box({10.0, 10.0, 10.0});
  pa::Spheres spheres;
  spheres.centres = {{5.0, 5.0, 5.0}, {6.31, 5.0, 5.0}, {5.0, 5.0, 3.68}};  // gaps 0.06, 0.07
  spheres.radii = {1.0, 0.25, 0.25};
  pa::CoordinationParameters p;
  p.contact_shell = 0.1;
  const pa::Coordination c = pa::coordination(spheres, box, p);
  EXPECT_EQ(c.contacts, (std::vector<std::uint32_t>{1, 1, 0}));
}

TEST(Coordination, WallContactsOfABox) {
  const pg::Box box({10.0, 10.0, 10.0});
  pa::Spheres spheres;
  spheres.radii = {0.5, 0.5, 0.5, 0.5, 0.5};
  spheres.centres = {{0.5, 0.5, 0.5},      // corner: 3 walls
                     {0.505, 9.5, 5.0},    // edge: 2 walls (gap 0.005 < 0.0125)
                     {5.0, 5.0, 9.49},     // face: 1 wall (overlapping the wall counts)
                     {5.0, 5.0, 0.5130},   // gap 0.013 > 0.0125: none
                     {5.0, 5.0, 5.0}};
  const pa::Coordination c = pa::coordination(spheres, box, {});
  EXPECT_EQ(c.wall_contacts, (std::vector<std::uint32_t>{3, 2, 1, 0, 0}));
  EXPECT_EQ(c.wall_contact_count, 6u);
  EXPECT_EQ(c.contact_count, 0u);  // sphere-wall contacts are not sphere-sphere contacts
}

TEST(Coordination, WallContactsOfPeriodicAxesAndCurvedContainers) {
  pa::Spheres one;
  one.radii = {0.5};
  one.centres = {{0.5, 0.5, 0.5}};
  EXPECT_EQ(pa::coordination(one, pg::Box({10, 10, 10}, {true, false, true}), {}).wall_contacts,
            (std::vector<std::uint32_t>{1}));
  EXPECT_EQ(pa::coordination(one, pg::PeriodicBox({10, 10, 10}), {}).wall_contacts,
            (std::vector<std::uint32_t>{0}));

  pa::Spheres s;
  s.radii = {0.5, 0.5, 0.5};
  s.centres = {{3.5, 0.0, 0.5}, {0.0, -3.505, 5.0}, {0.0, 0.0, 9.5}};
  // Cylinder R = 4, H = 10: side + bottom, side, top.
  EXPECT_EQ(pa::coordination(s, pg::Cylinder(4.0, 10.0), {}).wall_contacts,
            (std::vector<std::uint32_t>{2, 1, 1}));
  // The same cylinder wrapping along z: only the side.
  EXPECT_EQ(pa::coordination(s, pg::Cylinder(4.0, 10.0, true), {}).wall_contacts,
            (std::vector<std::uint32_t>{1, 1, 0}));
  // A gap exactly one diameter wide: inner and outer wall (and the bottom plate).
  pa::Spheres gap;
  gap.radii = {0.5, 0.5};
  gap.centres = {{2.5, 0.0, 0.5}, {0.0, 2.5, 5.0}};
  EXPECT_EQ(pa::coordination(gap, pg::Annulus(2.0, 3.0, 10.0), {}).wall_contacts,
            (std::vector<std::uint32_t>{3, 2}));
  pa::Spheres ball;
  ball.radii = {0.5, 0.5};
  ball.centres = {{0.0, 0.0, 2.5}, {0.0, 0.0, 0.0}};
  EXPECT_EQ(pa::coordination(ball, pg::SphericalContainer(3.0), {}).wall_contacts,
            (std::vector<std::uint32_t>{1, 0}));
}

TEST(Coordination, SimpleCubicLatticeHasSixContacts) {
  pa::Spheres spheres;
  const int n = 6;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        spheres.centres.push_back({i + 0.0, j + 0.0, k + 0.0});  // 0 on the boundary: wraps
        spheres.radii.push_back(0.5);
      }
    }
  }
  const pa::Coordination c = pa::coordination(spheres, pg::PeriodicBox({6.0, 6.0, 6.0}), {});
  EXPECT_DOUBLE_EQ(c.mean, 6.0);
  ASSERT_EQ(c.histogram.size(), 7u);
  EXPECT_EQ(c.histogram[6], spheres.centres.size());
  EXPECT_EQ(c.interior_count, spheres.centres.size());
  EXPECT_EQ(c.contact_count, 3 * spheres.centres.size());
}

TEST(Coordination, RejectsBadParameters) {
  pa::Spheres spheres;
  spheres.centres = {{1.0, 1.0, 1.0}};
  spheres.radii = {0.5};
  const pg::Box box({4.0, 4.0, 4.0});
  pa::CoordinationParameters p;
  p.contact_shell = -0.1;
  EXPECT_THROW(pa::coordination(spheres, box, p), std::invalid_argument);
  p.contact_shell = 0.025;
  spheres.radii = {0.0};
  EXPECT_THROW(pa::coordination(spheres, box, p), std::invalid_argument);
  spheres.radii = {1.5};
  EXPECT_THROW(pa::coordination(spheres, pg::PeriodicBox({4.0, 4.0, 4.0}), p),
               std::invalid_argument);
}

TEST(Coordination, BaranauReferencePacking) {
  const pa::Spheres spheres = read_baranau();
  if (spheres.centres.empty()) {
    GTEST_SKIP() << "reference folder " << BARANAU << " is absent";
  }
  ASSERT_EQ(spheres.centres.size(), 10000u);
  const pg::PeriodicBox box({BARANAU_EDGE, BARANAU_EDGE, BARANAU_EDGE});
  // README table: relative gap g, i.e. centre distance < (1 + g) d, contact_shell = 2 g.
  const std::vector<std::pair<double, double>> table = {
      {0.0005, 6.04}, {0.001, 6.12}, {0.002, 6.23}, {0.005, 6.46}, {0.01, 6.74},
      {0.0125, 6.85}, {0.02, 7.16},  {0.025, 7.34}, {0.05, 8.06},  {0.10, 9.13}};
  for (const auto& [g, mean] : table) {
    pa::CoordinationParameters p;
    p.contact_shell = 2.0 * g;
    const pa::Coordination c = pa::coordination(spheres, box, p);
    EXPECT_EQ(c.interior_count, 10000u);
    EXPECT_NEAR(c.mean, mean, 0.01 * mean) << "g = " << g;
    EXPECT_NEAR(c.mean, mean, 0.01) << "g = " << g << " (table given to 2 decimals)";
  }
  pa::CoordinationParameters p;
  p.contact_shell = 0.025;
  const pa::Coordination c = pa::coordination(spheres, box, p);
  const std::vector<std::size_t> histogram = {6, 4, 12, 14, 255, 1119, 2433, 3050, 2203, 785,
                                              113, 6};
  EXPECT_EQ(c.histogram, histogram);
  EXPECT_EQ(c.wall_contact_count, 0u);
}
