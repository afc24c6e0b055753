// The LIGGGHTS input script: its commands for each container, the material and the time step.
// (Run in LIGGGHTS itself by tests/dem.)

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "pebblepack/geometry/annulus.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/geometry/spherical_container.h"
#include "pebblepack/io/formats/liggghts_script.h"

namespace pebblepack::io {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

PackingCsv spheres() {
  PackingCsv s;
  s.centres = {{0.0, 0.0, 0.002}, {0.0, 0.0021, 0.002}};
  s.radii = {0.001, 0.0005};
  s.ids = {1, 2};
  return s;
}

std::string script(const geometry::Container& c, const DemConfig& dem = {}) {
  std::ostringstream out;
  write_liggghts_script(out, spheres(), c, dem, "packing.data", "packing_wall.stl");
  return out.str();
}

TEST(LiggghtsScript, CylinderHasHertzMaterialAndWalls) {
  DemConfig dem;
  dem.youngs_modulus = 5e9;
  dem.friction = 0.3;
  const std::string s = script(geometry::Cylinder(0.005, 0.006), dem);
  EXPECT_THAT(s, HasSubstr("atom_style granular\n"));
  EXPECT_THAT(s, HasSubstr("units si\n"));
  EXPECT_THAT(s, HasSubstr("hard_particles yes\n"));
  EXPECT_THAT(s, HasSubstr("boundary f f f\n"));
  EXPECT_THAT(s, HasSubstr("read_data packing.data\n"));
  EXPECT_THAT(s, HasSubstr("pair_style gran model hertz tangential history\n"));
  // Two atom types: per-type values twice, per-pair values four times.
  EXPECT_THAT(s, HasSubstr("youngsModulus peratomtype 5000000000 5000000000\n"));
  EXPECT_THAT(s, HasSubstr("poissonsRatio peratomtype 0.24 0.24\n"));
  EXPECT_THAT(s, HasSubstr("coefficientRestitution peratomtypepair 2 0.9 0.9 0.9 0.9\n"));
  EXPECT_THAT(s, HasSubstr("coefficientFriction peratomtypepair 2 0.3 0.3 0.3 0.3\n"));
  EXPECT_THAT(s, HasSubstr("primitive type 1 zcylinder 0.0050000000000000001 0.0 0.0\n"));
  EXPECT_THAT(s, HasSubstr("primitive type 1 zplane 0.0\n"));
  EXPECT_THAT(s, HasSubstr("primitive type 1 zplane 0.0060000000000000001\n"));
  EXPECT_THAT(s, HasSubstr("fix integr all nve/sphere\n"));
  EXPECT_THAT(s, Not(HasSubstr("all gravity")));
  EXPECT_THAT(s, HasSubstr("run ${nsteps}\n"));
}

TEST(LiggghtsScript, PeriodicCylinderAnnulusBoxAndMeshWalls) {
  const std::string periodic = script(geometry::Cylinder(0.005, 0.006, true));
  EXPECT_THAT(periodic, HasSubstr("boundary f f p\n"));
  EXPECT_THAT(periodic, Not(HasSubstr("zplane")));

  const std::string annulus = script(geometry::Annulus(0.002, 0.005, 0.006));
  EXPECT_THAT(annulus, HasSubstr("zcylinder 0.0050000000000000001 0.0 0.0\n"));
  EXPECT_THAT(annulus, HasSubstr("zcylinder 0.002 0.0 0.0\n"));

  const std::string box = script(geometry::Box({0.01, 0.02, 0.03}, {true, false, false}));
  EXPECT_THAT(box, HasSubstr("boundary p f f\n"));
  EXPECT_THAT(box, Not(HasSubstr("xplane")));
  EXPECT_THAT(box, HasSubstr("yplane 0.0\n"));
  EXPECT_THAT(box, HasSubstr("yplane 0.02\n"));
  EXPECT_THAT(box, HasSubstr("zplane 0.029999999999999999\n"));

  const std::string cube = script(geometry::PeriodicBox({0.01, 0.01, 0.01}));
  EXPECT_THAT(cube, HasSubstr("boundary p p p\n"));
  EXPECT_THAT(cube, Not(HasSubstr("wall/gran")));

  const std::string sphere = script(geometry::SphericalContainer(0.005));
  EXPECT_THAT(sphere, HasSubstr("fix cad all mesh/surface file packing_wall.stl type 1\n"));
  EXPECT_THAT(sphere, HasSubstr("mesh n_meshes 1 meshes cad\n"));
  EXPECT_TRUE(liggghts_wall_is_mesh(geometry::SphericalContainer(0.005)));
  EXPECT_FALSE(liggghts_wall_is_mesh(geometry::Cylinder(0.005, 0.006)));
}

TEST(DemTimestep, TenthOfTheRayleighTimeOfTheSmallestSphere) {
  DemConfig dem;  // 2400 kg/m^3, 90 GPa, nu 0.24
  // T_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)), r = 0.5 mm.
  const double g = 90e9 / 2.48;
  const double rayleigh = std::numbers::pi * 0.0005 * std::sqrt(2400.0 / g) / (0.1631 * 0.24 + 0.8766);
  EXPECT_NEAR(dem_timestep({0.001, 0.0005, 0.002}, dem), 0.1 * rayleigh, 1e-12 * rayleigh);
  EXPECT_NEAR(rayleigh, 4.4e-7, 0.1e-7);  // order of magnitude check: 0.44 microseconds
  dem.timestep = 3e-8;
  EXPECT_EQ(dem_timestep({0.001}, dem), 3e-8);
  EXPECT_THAT(script(geometry::Cylinder(0.005, 0.006), dem), HasSubstr("timestep 3e-08\n"));
}

}  // namespace
}  // namespace pebblepack::io
