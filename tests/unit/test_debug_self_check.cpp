// Runs small packings through an engine built without NDEBUG, so that its self-check (the
// tracked minimum of Eq. 2 against brute force, asserted every few iterations) is active: an
// inconsistency in the incremental data structures aborts this test.

#include <cassert>
#include <vector>

#include <gtest/gtest.h>

#include "pebblepack/core/random.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/packing/jodrey_tory.h"
#include "pebblepack/psd/size_distribution.h"

namespace {

using pebblepack::geometry::PeriodicBox;
using pebblepack::packing::JodreyTory;
using pebblepack::packing::JodreyToryParameters;

#ifdef NDEBUG
#error "test_debug_self_check must be compiled without NDEBUG"
#endif

TEST(DebugSelfCheck, EqualAndBinaryRunsPassTheSelfCheckAtEveryIteration) {
  JodreyToryParameters parameters;
  parameters.contraction_rate = 2e-2;
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    parameters.seed = seed;
    JodreyTory equal(PeriodicBox(), pebblepack::psd::equal_diameters(200, 1.0), parameters);
    EXPECT_GT(equal.run().iterations, 0u);
    JodreyTory binary(PeriodicBox(), pebblepack::psd::binary_diameters(200, 3.0, 1.0, 0.7),
                      parameters);
    EXPECT_GT(binary.run().iterations, 0u);
  }
}

TEST(DebugSelfCheck, WalledContainersAndTargetModePassTheSelfCheck) {
  // The wall step moves spheres outside the pair move; walled axes use their own fixed-point
  // mapping and grid cells.
  JodreyToryParameters parameters;
  parameters.contraction_rate = 2e-2;
  const pebblepack::geometry::Cylinder cylinder(4.0, 6.0);
  JodreyTory in_cylinder(cylinder, pebblepack::psd::binary_diameters(250, 1.2, 0.6, 0.6),
                         parameters);
  EXPECT_GT(in_cylinder.run().iterations, 0u);
  const pebblepack::geometry::Box slab({6.0, 6.0, 3.0}, {true, true, false});
  parameters.target_packing_fraction = 0.5;
  JodreyTory in_slab(slab, pebblepack::psd::equal_diameters(200, 0.8), parameters);
  EXPECT_GT(in_slab.run().iterations, 0u);
}

TEST(DebugSelfCheck, WideSizeRatioRunsPassTheSelfCheck) {
  // Size ratio 10 in a walled cube: the large spheres keep long lists across the size-class
  // grids; the tracked minimum is checked against brute force as the run goes.
  JodreyToryParameters parameters;
  parameters.contraction_rate = 2e-2;
  const pebblepack::geometry::Box cube({1.0, 1.0, 1.0});
  JodreyTory wide(cube, pebblepack::psd::binary_diameters(500, 1.0, 0.1, 0.9), parameters);
  EXPECT_GT(wide.run().iterations, 0u);
}

TEST(DebugSelfCheck, WideSizeRatioWithEqualMovesPassesTheSelfCheck) {
  // Size ratio 10 in a walled unit cube, move exponent 0 (a pair's two spheres move alike): the
  // small spheres start deeply overlapped. A brute-force oracle that subtracted absolute
  // coordinates in double precision (each rounded at 1.5 to 2.5 edges from the walled frame's
  // origin) was off by 2.1e-12 (seed 4) and 4e-11 (seed 10) relative within the first hundred
  // iterations, above the self-check's 1e-12; the oracle takes the engine's integer position
  // differences now.
  JodreyToryParameters parameters;
  parameters.move_exponent = 0;
  const pebblepack::geometry::Box cube({1.0, 1.0, 1.0});
  for (const std::uint64_t seed : {4, 10}) {
    parameters.seed = seed;
    JodreyTory wide(cube, pebblepack::psd::binary_diameters(500, 1.0, 0.1, 0.9), parameters);
    EXPECT_TRUE(wide.step(300));
    EXPECT_EQ(wide.iterations(), 300u);
  }
}

TEST(DebugSelfCheck, ContinuousSizesPassTheSelfCheck) {
  // Diameters spread over a factor 8: size classes whose spheres differ in size, so rebuilds
  // apply each candidate's own cutoff (one-size classes skip that pass).
  JodreyToryParameters parameters;
  parameters.contraction_rate = 2e-2;
  pebblepack::core::RandomEngine random = pebblepack::core::make_random_engine(5);
  std::vector<double> diameters;
  for (int k = 0; k < 400; ++k) diameters.push_back(0.02 + 0.14 * pebblepack::core::uniform01(random));
  const pebblepack::geometry::Box cube({1.0, 1.0, 1.0});
  JodreyTory spread(cube, diameters, parameters);
  EXPECT_GT(spread.run().iterations, 0u);
}

TEST(DebugSelfCheck, AssertionsAreLive) {
  // Proves the check can fire: assert is compiled in here.
  EXPECT_DEATH(assert(false && "assertions are live"), "assertions are live");
}

}  // namespace
