// analyze(): every analysis of one packing, checked on an ideal FCC crystal (exact answers) and
// on spheres in a cylinder.

#include "pebblepack/analysis/analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/geometry/periodic_box.h"

namespace pebblepack::analysis {
namespace {

/// n^3 cubic FCC cells of edge a, spheres touching (d = a / sqrt 2), offset off the cell
/// corners so that no centre sits on a bin edge or a periodic boundary.
Spheres fcc(int n, double a) {
  Spheres s;
  const core::Vec3 basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        for (const core::Vec3& b : basis) {
          s.centres.push_back(core::Vec3{i + b.x + 0.1, j + b.y + 0.2, k + b.z + 0.15} * a);
          s.radii.push_back(0.5 * a / std::numbers::sqrt2);
        }
      }
    }
  }
  return s;
}

TEST(Analyze, AnIdealFccCrystalGivesItsExactFigures) {
  const double a = 2.0;
  const Spheres s = fcc(4, a);
  const geometry::PeriodicBox box({4 * a, 4 * a, 4 * a});
  const Analysis r = analyze(s, box, AnalysisParameters{});
  EXPECT_EQ(r.sphere_count, 256u);
  EXPECT_NEAR(r.packing_fraction, std::numbers::pi / (3 * std::numbers::sqrt2), 1e-12);
  EXPECT_FALSE(r.radial_profile.has_value());
  EXPECT_FALSE(r.wall_distance_profile.has_value());  // no walls
  EXPECT_EQ(r.coordination.interior_count, 256u);
  EXPECT_DOUBLE_EQ(r.coordination.mean, 12.0);
  EXPECT_EQ(r.coordination.wall_contact_count, 0u);
  EXPECT_NEAR(r.bond_order.mean_q6, 0.5745, 1e-4);
  EXPECT_NEAR(r.bond_order.mean_q4, 0.1909, 1e-4);
  EXPECT_NEAR(r.bond_order.mean_neighbours, 12.0, 1e-12);
  // Every local q6 falls into the one bin holding 0.5745.
  std::size_t full_bins = 0;
  for (std::size_t c : r.q6_histogram.count) full_bins += c == 256u ? 1 : 0;
  EXPECT_EQ(full_bins, 1u);
  ASSERT_TRUE(r.voronoi.has_value());
  EXPECT_NEAR(r.voronoi->total_volume, box.volume(), 1e-9 * box.volume());
  for (double cell : r.voronoi->cell_volume) EXPECT_NEAR(cell, a * a * a / 4, 1e-9);
  // Half the box edge is 2.83 d: g(r) is cut below it, and says so.
  ASSERT_FALSE(r.pair_correlation.upper.empty());
  EXPECT_LT(r.pair_correlation.upper.back(), 2 * a);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("g(r) cut"), std::string::npos);
  // Profile volumes integrate back to the global phi.
  double sphere_volume = 0.0, bin_volume = 0.0;
  for (std::size_t i = 0; i < r.axial_profile.lower.size(); ++i) {
    sphere_volume += r.axial_profile.sphere_volume[i];
    bin_volume += r.axial_profile.bin_volume[i];
  }
  EXPECT_NEAR(sphere_volume / bin_volume, r.packing_fraction, 1e-6);
}

TEST(Analyze, SectionsAndProjectionsFollowTheCentres) {
  const Spheres s{{{1.0, 0.0, 2.0}, {0.0, -2.0, 5.0}}, {1.0, 1.0}};
  const geometry::Cylinder cylinder(4.0, 10.0);
  AnalysisParameters p;
  p.section_heights = {2.5, 5.0, 9.0};
  p.voronoi = false;
  const Analysis r = analyze(s, cylinder, p);
  ASSERT_EQ(r.sections.size(), 3u);
  ASSERT_EQ(r.sections[0].circles.size(), 1u);
  EXPECT_EQ(r.sections[0].circles[0].sphere, 0u);
  EXPECT_NEAR(r.sections[0].circles[0].radius, std::sqrt(1.0 - 0.25), 1e-12);
  ASSERT_EQ(r.sections[1].circles.size(), 1u);
  EXPECT_EQ(r.sections[1].circles[0].sphere, 1u);
  EXPECT_TRUE(r.sections[2].circles.empty());
  EXPECT_NEAR(r.projections[1].r, 2.0, 1e-15);
  EXPECT_NEAR(r.projections[1].theta, -std::numbers::pi / 2, 1e-15);
  EXPECT_EQ(r.projections[1].z, 5.0);
  EXPECT_TRUE(r.radial_profile.has_value());
  EXPECT_TRUE(r.wall_distance_profile.has_value());
  EXPECT_FALSE(r.voronoi.has_value());
  // Default sections: the first layer (half a mean diameter up) and mid-height.
  p.section_heights.clear();
  const Analysis d = analyze(s, cylinder, p);
  ASSERT_EQ(d.sections.size(), 2u);
  EXPECT_DOUBLE_EQ(d.sections[0].height, 1.0);
  EXPECT_DOUBLE_EQ(d.sections[1].height, 5.0);
}

TEST(Analyze, RejectsCentresOutsideTheContainerAndEmptyPackings) {
  const geometry::Cylinder cylinder(4.0, 10.0);
  const Spheres outside{{{1.0, 0.0, 2.0}, {4.5, 0.0, 5.0}}, {1.0, 1.0}};
  try {
    analyze(outside, cylinder, AnalysisParameters{});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "analysis: sphere 2 (index from 1) has its centre outside the cylinder (by 0.5)");
  }
  EXPECT_THROW(analyze(Spheres{}, cylinder, AnalysisParameters{}), std::invalid_argument);
  AnalysisParameters bad;
  bad.coordination.contact_shell = -1.0;
  EXPECT_THROW(analyze(Spheres{{{0, 0, 1}}, {1.0}}, cylinder, bad), std::invalid_argument);
}

}  // namespace
}  // namespace pebblepack::analysis
