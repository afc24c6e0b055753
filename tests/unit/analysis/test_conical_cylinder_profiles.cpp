// The profiles of the cylinder with a conical bottom against oracles independent of the code
// under test: the axial bin volumes against the frustum's closed form, the radial bin volumes
// against a numerical integral of 2 pi rho h(rho), the wall-distance bin volumes against Monte
// Carlo of the vessel's own signed distance, and single spheres' material per bin against Monte
// Carlo of the ball (near the outlet plate, on the cone, at the rim, under the lid); whole
// packings integrate back to their global packing fraction; the coordination counts the walls a
// sphere touches at the cone's edges.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "pebblepack/analysis/coordination.h"
#include "pebblepack/analysis/packing_fraction_profile.h"
#include "pebblepack/core/random.h"
#include "pebblepack/geometry/conical_cylinder.h"

namespace {

using pebblepack::analysis::Profile;
using pebblepack::analysis::ProfileParameters;
using pebblepack::analysis::Spheres;
using pebblepack::core::RandomEngine;
using pebblepack::core::uniform01;
using pebblepack::core::Vec3;
using pebblepack::geometry::ConicalCylinder;

constexpr double PI = std::numbers::pi;
constexpr double DEG = PI / 180.0;

double ball_volume(double r) { return 4.0 / 3.0 * PI * r * r * r; }

double sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

/// The vessels of the tests: a blunt and a steep cone, an outlet and a pointed tip.
std::vector<ConicalCylinder> vessels() {
  return {ConicalCylinder(1.0, 1.2, 30.0 * DEG, 0.25), ConicalCylinder(0.8, 0.5, 60.0 * DEG, 0.0),
          ConicalCylinder(1.5, 2.0, 15.0 * DEG, 0.6)};
}

/// A uniform point of the vessel's bounding box.
Vec3 in_box(const ConicalCylinder& v, RandomEngine& engine) {
  const double r = v.radius();
  return {(2.0 * uniform01(engine) - 1.0) * r, (2.0 * uniform01(engine) - 1.0) * r,
          uniform01(engine) * v.total_height()};
}

TEST(ConicalCylinderProfiles, AxialBinVolumesAreFrustaAndCylinderSlices) {
  for (const ConicalCylinder& v : vessels()) {
    const Profile p = pebblepack::analysis::axial_profile({{}, {}}, v, ProfileParameters{0.07});
    const double tan_alpha = std::tan(v.cone_half_angle());
    // The cross-section at height z is a disc of radius min(R, r_o + z tan(alpha)): integrate
    // pi rho(z)^2 over each bin by Simpson's rule on many points (an independent route).
    for (std::size_t b = 0; b < p.lower.size(); ++b) {
      const int n = 2000;
      const double h = (p.upper[b] - p.lower[b]) / n;
      double integral = 0.0;
      for (int k = 0; k <= n; ++k) {
        const double z = p.lower[b] + k * h;
        const double rho = std::min(v.radius(), v.outlet_radius() + z * tan_alpha);
        const double weight = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
        integral += weight * PI * rho * rho;
      }
      integral *= h / 3.0;
      EXPECT_NEAR(p.bin_volume[b], integral, 1e-6 * integral) << "bin " << b;
    }
    EXPECT_NEAR(sum(p.bin_volume), v.volume(), 1e-12 * v.volume());
  }
}

TEST(ConicalCylinderProfiles, RadialBinVolumesIntegrateTheHeightAboveTheCone) {
  for (const ConicalCylinder& v : vessels()) {
    const Profile p = pebblepack::analysis::radial_profile({{}, {}}, v, ProfileParameters{0.05});
    const double tan_alpha = std::tan(v.cone_half_angle());
    for (std::size_t b = 0; b < p.lower.size(); ++b) {
      // Midpoint rule on 2 pi rho (T - z_cone(rho)), z_cone = max(0, rho - r_o) / tan(alpha).
      const int n = 20000;
      const double h = (p.upper[b] - p.lower[b]) / n;
      double integral = 0.0;
      for (int k = 0; k < n; ++k) {
        const double rho = p.lower[b] + (k + 0.5) * h;
        const double floor_z = std::max(0.0, rho - v.outlet_radius()) / tan_alpha;
        integral += 2.0 * PI * rho * (v.total_height() - floor_z) * h;
      }
      EXPECT_NEAR(p.bin_volume[b], integral, 1e-6 * integral) << "bin " << b;
    }
    EXPECT_NEAR(sum(p.bin_volume), v.volume(), 1e-12 * v.volume());
  }
}

TEST(ConicalCylinderProfiles, WallDistanceBinVolumesMatchMonteCarloOfTheSignedDistance) {
  RandomEngine engine = pebblepack::core::make_random_engine(11, 3);
  for (const ConicalCylinder& v : vessels()) {
    const Profile p =
        pebblepack::analysis::wall_distance_profile({{}, {}}, v, ProfileParameters{0.04});
    EXPECT_NEAR(sum(p.bin_volume), v.volume(), 1e-12 * v.volume());
    const int n = 400000;
    std::vector<int> hits(p.lower.size(), 0);
    const double box = 4.0 * v.radius() * v.radius() * v.total_height();
    for (int k = 0; k < n; ++k) {
      const double w = v.signed_distance(in_box(v, engine), nullptr);
      if (w < 0.0) continue;
      std::size_t b = 0;
      while (b + 1 < p.lower.size() && w >= p.upper[b]) ++b;
      ++hits[b];
    }
    for (std::size_t b = 0; b < p.lower.size(); ++b) {
      // The binomial error of the count the computed volume predicts (a bin too thin to be hit
      // has an error of its own, not zero).
      const double q = static_cast<double>(hits[b]) / n;
      const double expected = p.bin_volume[b] / box;
      const double error = box * std::sqrt(expected * (1.0 - expected) / n);
      EXPECT_NEAR(p.bin_volume[b], q * box, 4.5 * error + 1e-12) << "bin " << b;
    }
  }
}

TEST(ConicalCylinderProfiles, SingleSpheresAtEveryWallAgreeWithMonteCarlo) {
  const ConicalCylinder v(1.0, 1.2, 30.0 * DEG, 0.25);
  const double tan_alpha = std::tan(30.0 * DEG);
  const double h_c = v.cone_height();
  const double r = 0.16;
  // On the outlet plate by the cone, on the cone's surface, at the rim between cone and side,
  // under the lid by the side, and in the open middle.
  const std::vector<Vec3> centres = {
      {0.12, 0.05, 0.17},
      {(0.25 + 0.7 * tan_alpha) - 0.2, 0.0, 0.7},
      {0.0, 0.8, h_c + 0.02},
      {-0.55, 0.55, v.total_height() - 0.17},
      {0.1, -0.1, h_c + 0.4}};
  std::uint64_t seed = 500;
  for (const Vec3& c : centres) {
    ASSERT_GE(v.signed_distance(c, nullptr), r) << "test sphere must lie inside";
    const Profile p = pebblepack::analysis::wall_distance_profile({{c}, {r}}, v,
                                                                  ProfileParameters{0.035});
    EXPECT_NEAR(sum(p.sphere_volume), ball_volume(r), 1e-9 * ball_volume(r));
    RandomEngine engine = pebblepack::core::make_random_engine(++seed, 9);
    const int n = 200000;
    std::vector<int> hits(p.lower.size(), 0);
    int total = 0;
    while (total < n) {
      const Vec3 u{2 * uniform01(engine) - 1, 2 * uniform01(engine) - 1, 2 * uniform01(engine) - 1};
      if (norm2(u) > 1.0) continue;
      ++total;
      const double w = v.signed_distance(c + r * u, nullptr);
      std::size_t b = 0;
      while (b + 1 < p.lower.size() && w >= p.upper[b]) ++b;
      ++hits[b];
    }
    for (std::size_t b = 0; b < p.lower.size(); ++b) {
      const double q = static_cast<double>(hits[b]) / n;
      const double expected = p.sphere_volume[b] / ball_volume(r);
      const double error = ball_volume(r) * std::sqrt(expected * (1.0 - expected) / n);
      EXPECT_NEAR(p.sphere_volume[b], q * ball_volume(r), 4.5 * error + 1e-12)
          << "centre (" << c.x << ", " << c.y << ", " << c.z << ") bin " << b;
    }
  }
}

TEST(ConicalCylinderProfiles, PackingsIntegrateBackToTheirPackingFraction) {
  // Spheres sampled inside the vessel (clear of the walls): every profile's material sums to the
  // sphere volume and sum(phi_i V_i) / V to the global packing fraction.
  const ConicalCylinder v(1.0, 1.2, 30.0 * DEG, 0.25);
  RandomEngine engine = pebblepack::core::make_random_engine(3, 1);
  Spheres s;
  for (int i = 0; i < 300; ++i) {
    s.centres.push_back(v.sample_interior(engine, 0.05));
    s.radii.push_back(0.05);
  }
  const double phi = pebblepack::analysis::packing_fraction(s, v);
  const double material = 300 * ball_volume(0.05);
  for (const Profile& p : {pebblepack::analysis::axial_profile(s, v, {}),
                           pebblepack::analysis::radial_profile(s, v, {}),
                           pebblepack::analysis::wall_distance_profile(s, v, {})}) {
    SCOPED_TRACE(p.coordinate);
    EXPECT_NEAR(sum(p.sphere_volume), material, 1e-9 * material);
    double integrated = 0.0;
    for (std::size_t b = 0; b < p.lower.size(); ++b) {
      integrated += p.packing_fraction(b) * p.bin_volume[b];
    }
    EXPECT_NEAR(integrated / v.volume(), phi, 1e-9 * phi);
  }
  EXPECT_TRUE(pebblepack::analysis::has_radial_profile(v));
}

TEST(ConicalCylinderProfiles, CoordinationCountsEachWallTouched) {
  // A sphere in the corner between the outlet plate and the cone touches both; one on the cone
  // alone one; one at the rim the cone and the side; one in the middle none.
  const ConicalCylinder v(1.0, 1.2, 45.0 * DEG, 0.3);  // h_c = 0.7
  const double r = 0.1;
  const double s2 = std::sqrt(2.0);
  // The cone is the line z = rho - 0.3; a centre r from it has z - rho + 0.3 = r sqrt 2.
  const std::vector<std::pair<Vec3, std::uint32_t>> cases = {
      {{0.3 + r - r * s2, 0.0, r}, 2},
      {{0.6 - r / s2, 0.0, 0.3 + r / s2}, 1},
      {{1.0 - r, 0.0, 0.6 + r * s2}, 2},
      {{0.0, 0.0, 1.0}, 0}};
  for (const auto& [c, walls] : cases) {
    const auto result = pebblepack::analysis::coordination({{c}, {r}}, v, {});
    EXPECT_EQ(result.wall_contacts[0], walls) << c.x << " " << c.z;
  }
}

}  // namespace
