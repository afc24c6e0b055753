#include "pebblepack/io/config/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "pebblepack/core/random.h"
#include "pebblepack/geometry/annulus.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/conical_cylinder.h"
#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/geometry/spherical_container.h"
#include "pebblepack/geometry/triangle_mesh.h"
#include "pebblepack/psd/continuous_distribution.h"
#include "config_test_support.h"
#include "temp_dir.h"

namespace pebblepack::io {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

using namespace testing_support;

TEST(Config, MinimalConfigGetsDefaults) {
  const PackConfig c = parse(BASE);
  EXPECT_EQ(c.container.shape, "periodic_box");
  EXPECT_EQ(c.diameters, std::vector<double>(10, 1e-3));
  EXPECT_EQ(c.size_distribution.kind, "mono");
  EXPECT_EQ(c.size_distribution.count, 10u);
  EXPECT_EQ(c.size_distribution.diameters, std::vector<double>{1e-3});
  EXPECT_EQ(c.size_distribution.volume_fractions, std::vector<double>{1.0});
  EXPECT_EQ(c.jodrey_tory.contraction_rate, 1e-3);
  EXPECT_EQ(c.jodrey_tory.move_exponent, 1);
  EXPECT_EQ(c.jodrey_tory.seed, 1u);
  EXPECT_EQ(c.output_directory, "out");
  EXPECT_EQ(c.source, "cfg/test.toml");
  EXPECT_TRUE(c.overrides.empty());
}

TEST(Config, ReadsEveryKey) {
  const PackConfig c = parse(BASE + R"(
[jodrey_tory]
contraction_rate = 2.5e-4
move_exponent = 3
seed = 12345678901

[output]
directory = "runs/a"
)");
  EXPECT_EQ(c.jodrey_tory.contraction_rate, 2.5e-4);
  EXPECT_EQ(c.jodrey_tory.move_exponent, 3);
  EXPECT_EQ(c.jodrey_tory.seed, 12345678901u);
  EXPECT_EQ(c.output_directory, "runs/a");
}

TEST(Config, AcceptsEveryMoveExponentAndSeedZero) {
  for (int n = 0; n <= 3; ++n) {
    const PackConfig c = parse(BASE, {"jodrey_tory.move_exponent=" + std::to_string(n)});
    EXPECT_EQ(c.jodrey_tory.move_exponent, n);
  }
  EXPECT_EQ(parse(BASE, {"jodrey_tory.seed=0"}).jodrey_tory.seed, 0u);
}

TEST(Config, IntegerIsFineWhereAFloatIsExpected) {
  const PackConfig c = parse(R"([container]
shape = "periodic_box"
[particles]
count = 3
diameter = 2
)");
  EXPECT_EQ(c.diameters, std::vector<double>(3, 2.0));
}

TEST(Config, FloatWhereAnIntegerIsExpectedIsAnError) {
  const std::string e = error_of(R"([container]
shape = "periodic_box"
[particles]
count = 10.0
diameter = 1e-3
)");
  EXPECT_THAT(e, HasSubstr("config 'cfg/test.toml' line 4: particles.count must be an integer"));
  EXPECT_THAT(e, HasSubstr("got 10.0, a float"));
  EXPECT_THAT(error_of(BASE, {"jodrey_tory.move_exponent=1.0"}),
              HasSubstr("jodrey_tory.move_exponent must be one of the integers 0, 1, 2, 3"));
  EXPECT_THAT(error_of(BASE, {"jodrey_tory.seed=1.5"}),
              HasSubstr("jodrey_tory.seed must be an integer >= 0 (got 1.5, a float)"));
}

TEST(Config, CountMustBePositive) {
  EXPECT_EQ(error_of(BASE, {"particles.count=-5"}),
            "config --set 'particles.count=-5': particles.count must be an integer > 0 (got -5)");
  EXPECT_THAT(error_of(BASE, {"particles.count=0"}),
              HasSubstr("particles.count must be an integer > 0 (got 0)"));
  EXPECT_THAT(error_of(BASE, {"particles.count=\"ten\""}),
              HasSubstr("particles.count must be an integer > 0 (got \"ten\", a string)"));
}

TEST(Config, CountMustBeAtLeastTwo) {
  EXPECT_THAT(error_of(BASE, {"particles.count=1"}),
              HasSubstr("particles.count must be at least 2 (got 1)"));
  EXPECT_EQ(parse(BASE, {"particles.count=2"}).diameters.size(), 2u);
  test::TempDir dir;
  dir.write("d.txt", "1.0\n");
  const auto config = dir.write(
      "c.toml", "[container]\nshape = \"periodic_box\"\n[particles]\ndiameters_file = \"d.txt\"\n");
  EXPECT_THAT(error_of([&] { read_pack_config(config); }),
              HasSubstr("holds 1 diameter: the Jodrey-Tory algorithm needs at least 2 spheres"));
}

TEST(Config, CountIsRequiredForMonoAndBinary) {
  EXPECT_THAT(error_of("[container]\nshape = \"periodic_box\"\n[particles]\ndiameter = 1.0\n"),
              HasSubstr("particles.count is missing"));
}

TEST(Config, DiameterMustBeAFinitePositiveNumber) {
  for (const std::string value : {"0", "-0.001", "nan", "inf", "-0.0", "-2.5e-300"}) {
    EXPECT_THAT(error_of(BASE, {"particles.diameter=" + value}),
                HasSubstr("particles.diameter must be a finite number > 0 (got " + value + ")"))
        << value;
  }
  EXPECT_THAT(error_of(BASE, {"particles.diameter=abc"}),
              HasSubstr("particles.diameter must be a number > 0 (got \"abc\", a string)"));
  EXPECT_THAT(error_of(BASE, {"particles.diameter=true"}), HasSubstr("(got true, a boolean)"));
}

TEST(Config, ContractionRateMustLieStrictlyBetweenZeroAndOne) {
  for (const std::string value : {"0", "1", "-1", "1.5", "0.0", "nan"}) {
    EXPECT_THAT(
        error_of(BASE, {"jodrey_tory.contraction_rate=" + value}),
        HasSubstr("jodrey_tory.contraction_rate must be a number in (0, 1) (got " + value + ")"))
        << value;
  }
  EXPECT_THAT(error_of(BASE, {"jodrey_tory.contraction_rate=fast"}),
              HasSubstr("(got \"fast\", a string)"));
  EXPECT_EQ(parse(BASE, {"jodrey_tory.contraction_rate=0.5"}).jodrey_tory.contraction_rate, 0.5);
}

TEST(Config, MoveExponentMustBeZeroToThree) {
  EXPECT_THAT(
      error_of(BASE, {"jodrey_tory.move_exponent=4"}),
      HasSubstr("jodrey_tory.move_exponent must be one of the integers 0, 1, 2, 3 (got 4)"));
  EXPECT_THAT(error_of(BASE, {"jodrey_tory.move_exponent=-1"}), HasSubstr("(got -1)"));
}

TEST(Config, SeedMustBeNonNegative) {
  EXPECT_THAT(error_of(BASE, {"jodrey_tory.seed=-1"}),
              HasSubstr("jodrey_tory.seed must be an integer >= 0 (got -1)"));
}

TEST(Config, OutputDirectoryMustBeANonEmptyString) {
  EXPECT_THAT(error_of(BASE, {"output.directory=\"\""}),
              HasSubstr("output.directory must not be empty"));
  EXPECT_THAT(error_of(BASE, {"output.directory=[1]"}),
              HasSubstr("output.directory must be a string"));
}

TEST(Config, UnknownKeySuggestsTheNearestKey) {
  EXPECT_EQ(error_of("[container]\nshape = \"periodic_box\"\n[particles]\ncount = 3\n"
                     "diamter = 1.0\n"),
            "config 'cfg/test.toml' line 5: unknown key 'particles.diamter' (did you mean "
            "'particles.diameter'?)");
  EXPECT_THAT(error_of(BASE + "[jodrey_tory]\ncontraction_rat = 1e-3\n"),
              HasSubstr("unknown key 'jodrey_tory.contraction_rat' (did you mean "
                        "'jodrey_tory.contraction_rate'?)"));
  EXPECT_THAT(error_of(BASE + "[output]\ndirectroy = \"x\"\n"),
              HasSubstr("(did you mean 'output.directory'?)"));
}

TEST(Config, UnknownKeyInTheWrongSectionSuggestsTheRightSection) {
  EXPECT_THAT(error_of(BASE + "seed = 3\n"),
              HasSubstr("unknown key 'particles.seed' (did you mean 'jodrey_tory.seed'?)"));
  EXPECT_THAT(error_of("seed = 3\n" + BASE),
              HasSubstr("unknown key 'seed' (did you mean 'jodrey_tory.seed'?)"));
}

TEST(Config, UnknownKeyFarFromAnyListsTheValidKeys) {
  EXPECT_THAT(error_of(BASE + "colour = \"red\"\n"),
              HasSubstr("unknown key 'particles.colour' (keys of [particles]: count, diameter, "
                        "distribution, diameters, volume_fractions, number_fractions, "
                        "size_ratio, large_volume_fraction, min_diameter, max_diameter, "
                        "mean_diameter, std_diameter, sieve_file, diameters_file, "
                        "packing_fraction)"));
}

TEST(Config, UnknownSectionSuggestsTheNearestSection) {
  EXPECT_THAT(error_of(BASE + "[jodrey_tori]\nseed = 2\n"),
              HasSubstr("line 7: unknown section 'jodrey_tori' (did you mean 'jodrey_tory'?)"));
  EXPECT_THAT(error_of(BASE + "[visualisation]\nx = 2\n"),
              HasSubstr("unknown section 'visualisation'"));
}

TEST(Config, SectionMustBeATable) {
  EXPECT_THAT(error_of("output = \"x\"\n" + BASE),
              HasSubstr("'output' must be a table ([output]) (got \"x\")"));
}

TEST(Config, ContainerShapeRules) {
  const std::string particles = "[particles]\ncount = 3\ndiameter = 1.0\n";
  EXPECT_THAT(error_of(particles),
              HasSubstr("container.shape is missing (supported: periodic_box, box, cylinder, "
                        "annulus, sphere, mesh, conical_cylinder)"));
  EXPECT_THAT(error_of(particles, {"container.shape=periodic_bx"}),
              HasSubstr("container.shape \"periodic_bx\" is not a known shape (did you mean "
                        "\"periodic_box\"?)"));
  EXPECT_THAT(error_of(particles, {"container.shape=cilinder"}),
              HasSubstr("(did you mean \"cylinder\"?)"));
  EXPECT_THAT(error_of(particles, {"container.shape=anulus"}),
              HasSubstr("(did you mean \"annulus\"?)"));
  EXPECT_THAT(error_of(particles, {"container.shape=torus"}),
              HasSubstr("\"torus\" is not a known shape (supported: periodic_box, box, cylinder, "
                        "annulus, sphere, mesh, conical_cylinder)"));
  EXPECT_THAT(error_of(particles, {"container.shape=3"}),
              HasSubstr("container.shape must be a string (got 3, an integer)"));
}

TEST(Config, PeriodicBoxIsAUnitBox) {
  const PackConfig c = parse(BASE);
  ASSERT_NE(c.container.container, nullptr);
  EXPECT_EQ(c.container.container->shape(), "periodic_box");
  EXPECT_TRUE(c.container.container->scales_with_packing());
  EXPECT_DOUBLE_EQ(c.container.container->volume(), 1.0);
}

TEST(Config, KeysThatDoNotApplyGetSpecificMessages) {
  EXPECT_EQ(error_of(BASE, {"container.radius=0.1"}),
            "config --set 'container.radius=0.1': container.radius does not apply to "
            "container.shape = \"periodic_box\" (a periodic box is dimensionless: its edges "
            "follow from the final packing fraction)");
  EXPECT_THAT(error_of(BASE, {"container.periodic=[\"x\"]"}),
              HasSubstr("container.periodic does not apply to container.shape = "
                        "\"periodic_box\""));
  EXPECT_THAT(error_of(BASE, {"output.formats=[\"vtp\"]"}),
              HasSubstr("unknown format \"vtp\" (did you mean \"vtk\"?)"));
}

// ---------------------------------------------------------------------------------------------
// Containers with walls.

const std::string PARTICLES = "[particles]\ncount = 10\ndiameter = 1e-3\n";

std::string container(const std::string& keys) { return "[container]\n" + keys + PARTICLES; }

const std::string CYLINDER = container("shape = \"cylinder\"\nradius = 0.02\nheight = 0.04\n");

TEST(Config, Cylinder) {
  const PackConfig c = parse(CYLINDER);
  EXPECT_EQ(c.container.shape, "cylinder");
  const auto* cylinder = dynamic_cast<const geometry::Cylinder*>(c.container.container.get());
  ASSERT_NE(cylinder, nullptr);
  EXPECT_EQ(cylinder->radius(), 0.02);
  EXPECT_EQ(cylinder->height(), 0.04);
  EXPECT_EQ(cylinder->periodic_axes(), (std::array<bool, 3>{false, false, false}));
  EXPECT_NEAR(cylinder->volume(), M_PI * 0.02 * 0.02 * 0.04, 1e-15);
  EXPECT_EQ(c.diameters.size(), 10u);

  const PackConfig tube = parse(CYLINDER, {"container.periodic=[\"z\"]"});
  EXPECT_EQ(tube.container.container->periodic_axes(), (std::array<bool, 3>{false, false, true}));
  const PackConfig closed = parse(CYLINDER, {"container.periodic=[]"});
  EXPECT_EQ(closed.container.container->periodic_axes(),
            (std::array<bool, 3>{false, false, false}));
}

TEST(Config, Box) {
  const PackConfig c = parse(container("shape = \"box\"\nsize = [0.01, 0.02, 3]\n"));
  const auto* box = dynamic_cast<const geometry::Box*>(c.container.container.get());
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->edges(), (core::Vec3{0.01, 0.02, 3.0}));
  EXPECT_EQ(box->periodic_axes(), (std::array<bool, 3>{false, false, false}));
  EXPECT_FALSE(box->scales_with_packing());

  const PackConfig slab =
      parse(container("shape = \"box\"\nsize = [0.01, 0.02, 3]\nperiodic = [\"y\", \"x\"]\n"));
  EXPECT_EQ(slab.container.container->periodic_axes(), (std::array<bool, 3>{true, true, false}));
  const PackConfig all =
      parse(container("shape = \"box\"\nsize = [1, 1, 1]\nperiodic = [\"x\", \"y\", \"z\"]\n"));
  EXPECT_EQ(all.container.container->periodic_axes(), (std::array<bool, 3>{true, true, true}));
  EXPECT_FALSE(all.container.container->scales_with_packing());
}

TEST(Config, Annulus) {
  const PackConfig c = parse(
      container("shape = \"annulus\"\ninner_radius = 0.01\nouter_radius = 0.03\nheight = 0.05\n"
                "periodic = [\"z\"]\n"));
  const auto* annulus = dynamic_cast<const geometry::Annulus*>(c.container.container.get());
  ASSERT_NE(annulus, nullptr);
  EXPECT_EQ(annulus->inner_radius(), 0.01);
  EXPECT_EQ(annulus->outer_radius(), 0.03);
  EXPECT_EQ(annulus->height(), 0.05);
  EXPECT_EQ(annulus->periodic_axes(), (std::array<bool, 3>{false, false, true}));
}

TEST(Config, Sphere) {
  const PackConfig c = parse(container("shape = \"sphere\"\nradius = 0.5\n"));
  const auto* sphere = dynamic_cast<const geometry::SphericalContainer*>(c.container.container.get());
  ASSERT_NE(sphere, nullptr);
  EXPECT_EQ(sphere->radius(), 0.5);
}

TEST(Config, ConicalCylinder) {
  const PackConfig c = parse(container(
      "shape = \"conical_cylinder\"\nradius = 0.05\nheight = 0.06\ncone_half_angle = 30\n"
      "outlet_radius = 0.01\n"));
  const auto* vessel =
      dynamic_cast<const geometry::ConicalCylinder*>(c.container.container.get());
  ASSERT_NE(vessel, nullptr);
  EXPECT_EQ(vessel->radius(), 0.05);
  EXPECT_EQ(vessel->height(), 0.06);
  EXPECT_DOUBLE_EQ(vessel->cone_half_angle(), std::numbers::pi / 6.0);
  EXPECT_EQ(vessel->outlet_radius(), 0.01);
  EXPECT_NEAR(vessel->cone_height(), 0.04 * std::sqrt(3.0), 1e-15);
  // A pointed cone: outlet radius 0.
  EXPECT_NO_THROW(parse(container("shape = \"conical_cylinder\"\nradius = 1\nheight = 1\n"
                                  "cone_half_angle = 45\noutlet_radius = 0\n")));
}

TEST(Config, ConicalCylinderKeysAreRequiredAndChecked) {
  const std::string base = "shape = \"conical_cylinder\"\nradius = 0.05\nheight = 0.06\n";
  EXPECT_THAT(error_of(container(base + "cone_half_angle = 30\n")),
              HasSubstr("container.outlet_radius is missing (container.shape = "
                        "\"conical_cylinder\" needs radius, height, cone_half_angle, "
                        "outlet_radius)"));
  EXPECT_THAT(error_of(container(base + "cone_half_angle = 90\noutlet_radius = 0.01\n")),
              HasSubstr("container.cone_half_angle must be a number of degrees in (0, 90)"));
  EXPECT_THAT(error_of(container(base + "cone_half_angle = 0\noutlet_radius = 0.01\n")),
              HasSubstr("got 0)"));
  EXPECT_THAT(error_of(container(base + "cone_half_angle = 30\noutlet_radius = 0.05\n")),
              HasSubstr("container.outlet_radius must be >= 0 and < container.radius (got 0.05 "
                        "and 0.05)"));
  EXPECT_THAT(error_of(container(base + "cone_half_angle = 30\noutlet_radius = -1\n")),
              HasSubstr("line 6: container.outlet_radius must be >= 0"));
  EXPECT_THAT(error_of(container(base + "cone_half_angle = \"steep\"\noutlet_radius = 0\n")),
              HasSubstr("container.cone_half_angle must be a number of degrees in (0, 90) (got "
                        "\"steep\", a string)"));
  EXPECT_THAT(error_of(container(base + "cone_half_angle = 30\noutlet_radius = 0\nperiodic = "
                                        "[\"z\"]\n")),
              HasSubstr("container.periodic does not apply to container.shape = "
                        "\"conical_cylinder\""));
}

TEST(Config, KeyNotForTheShapeIsNamedWithTheShapeAndItsKeys) {
  EXPECT_EQ(error_of(CYLINDER, {"container.size=[1, 1, 1]"}),
            "config --set 'container.size=[1, 1, 1]': container.size does not apply to "
            "container.shape = \"cylinder\" (its keys: radius, height, periodic)");
  EXPECT_EQ(error_of(container("shape = \"box\"\nsize = [1, 1, 1]\nradius = 2\n")),
            "config 'cfg/test.toml' line 4: container.radius does not apply to container.shape = "
            "\"box\" (its keys: size, periodic)");
  EXPECT_THAT(error_of(container("shape = \"sphere\"\nradius = 1\nperiodic = [\"z\"]\n")),
              HasSubstr("container.periodic does not apply to container.shape = \"sphere\" (its "
                        "keys: radius)"));
  EXPECT_THAT(error_of(container("shape = \"annulus\"\ninner_radius = 1\nouter_radius = 2\n"
                                 "height = 1\nradius = 1.5\n")),
              HasSubstr("container.radius does not apply to container.shape = \"annulus\" (its "
                        "keys: inner_radius, outer_radius, height, periodic)"));
  EXPECT_THAT(error_of(container("shape = \"mesh\"\nfile = \"m.stl\"\nheight = 1\n")),
              HasSubstr("container.height does not apply to container.shape = \"mesh\" (its "
                        "keys: file, scale)"));
  EXPECT_THAT(error_of(CYLINDER, {"container.scale=2"}),
              HasSubstr("container.scale does not apply to container.shape = \"cylinder\""));
}

TEST(Config, MissingContainerKeyIsNamed) {
  EXPECT_EQ(error_of(container("shape = \"cylinder\"\nradius = 0.02\n")),
            "config 'cfg/test.toml': container.height is missing (container.shape = "
            "\"cylinder\" needs radius, height)");
  EXPECT_THAT(error_of(container("shape = \"box\"\n")),
              HasSubstr("container.size is missing (container.shape = \"box\" needs size)"));
  EXPECT_THAT(error_of(container("shape = \"annulus\"\ninner_radius = 1\nheight = 1\n")),
              HasSubstr("container.outer_radius is missing (container.shape = \"annulus\" needs "
                        "inner_radius, outer_radius, height)"));
  EXPECT_THAT(error_of(container("shape = \"sphere\"\n")),
              HasSubstr("container.radius is missing (container.shape = \"sphere\" needs "
                        "radius)"));
  EXPECT_THAT(error_of(container("shape = \"mesh\"\n")),
              HasSubstr("container.file is missing (container.shape = \"mesh\" needs file)"));
}

TEST(Config, ContainerLengthsMustBeFinitePositiveNumbers) {
  EXPECT_EQ(error_of(container("shape = \"cylinder\"\nradius = -1\nheight = 0.04\n")),
            "config 'cfg/test.toml' line 3: container.radius must be a finite number > 0 (got -1)");
  for (const std::string value : {"0", "-0.5", "nan", "inf", "-0.0"}) {
    EXPECT_THAT(error_of(CYLINDER, {"container.height=" + value}),
                HasSubstr("container.height must be a finite number > 0 (got " + value + ")"))
        << value;
  }
  EXPECT_THAT(error_of(CYLINDER, {"container.radius=wide"}),
              HasSubstr("container.radius must be a number > 0 (got \"wide\", a string)"));
  EXPECT_THAT(error_of(container("shape = \"sphere\"\nradius = 0\n")),
              HasSubstr("container.radius must be a finite number > 0 (got 0)"));
  const std::string annulus =
      container("shape = \"annulus\"\ninner_radius = 0.01\nouter_radius = 0.03\nheight = 0.05\n");
  EXPECT_THAT(error_of(annulus, {"container.inner_radius=-0.01"}),
              HasSubstr("container.inner_radius must be a finite number > 0 (got -0.01)"));
  EXPECT_THAT(error_of(annulus, {"container.outer_radius=inf"}),
              HasSubstr("container.outer_radius must be a finite number > 0 (got inf)"));
}

TEST(Config, AnnulusInnerRadiusMustBeBelowTheOuter) {
  const std::string annulus =
      container("shape = \"annulus\"\ninner_radius = 0.03\nouter_radius = 0.02\nheight = 0.05\n");
  EXPECT_EQ(error_of(annulus),
            "config 'cfg/test.toml' line 3: container.inner_radius must be < "
            "container.outer_radius (got 0.03 and 0.02)");
  EXPECT_THAT(error_of(annulus, {"container.inner_radius=0.02"}),
              HasSubstr("container.inner_radius must be < container.outer_radius (got 0.02 and "
                        "0.02)"));
}

TEST(Config, BoxSizeRules) {
  const std::string box = container("shape = \"box\"\nsize = [1, 1, 1]\n");
  EXPECT_THAT(error_of(box, {"container.size=[1, 2]"}),
              HasSubstr("container.size must be an array of 3 numbers (got [1, 2])"));
  EXPECT_THAT(error_of(box, {"container.size=2.0"}),
              HasSubstr("container.size must be an array of 3 numbers (got 2.0)"));
  EXPECT_THAT(error_of(box, {"container.size=[1, \"a\", 1]"}),
              HasSubstr("container.size must be an array of 3 numbers (got [1, \"a\", 1])"));
  EXPECT_THAT(error_of(box, {"container.size=[1, -1, 1]"}),
              HasSubstr("container.size must hold 3 finite numbers > 0 (got [1, -1, 1])"));
  EXPECT_THAT(error_of(box, {"container.size=[1, 1, nan]"}),
              HasSubstr("container.size must hold 3 finite numbers > 0 (got [1, 1, nan])"));
}

TEST(Config, PeriodicAxesRules) {
  const std::string box = container("shape = \"box\"\nsize = [1, 1, 1]\n");
  const std::string rule =
      "container.periodic must be an array of distinct axis names \"x\", \"y\", \"z\" (got ";
  EXPECT_THAT(error_of(box, {"container.periodic=[\"x\", \"x\"]"}),
              HasSubstr(rule + "[\"x\", \"x\"])"));
  EXPECT_THAT(error_of(box, {"container.periodic=[\"w\"]"}), HasSubstr(rule + "[\"w\"])"));
  EXPECT_THAT(error_of(box, {"container.periodic=[\"X\"]"}), HasSubstr(rule + "[\"X\"])"));
  EXPECT_THAT(error_of(box, {"container.periodic=\"x\""}), HasSubstr(rule + "\"x\")"));
  EXPECT_THAT(error_of(box, {"container.periodic=[1]"}), HasSubstr(rule + "[1])"));
  EXPECT_THAT(error_of(CYLINDER, {"container.periodic=[\"x\"]"}),
              HasSubstr("container.periodic must be [] or [\"z\"] for container.shape = "
                        "\"cylinder\" (got [\"x\"])"));
  EXPECT_THAT(error_of(CYLINDER, {"container.periodic=[\"z\", \"z\"]"}),
              HasSubstr("must be [] or [\"z\"] for container.shape = \"cylinder\""));
  EXPECT_THAT(
      error_of(container("shape = \"annulus\"\ninner_radius = 1\nouter_radius = 2\nheight = 1\n"
                         "periodic = [\"x\", \"y\"]\n")),
      HasSubstr("container.periodic must be [] or [\"z\"] for container.shape = \"annulus\" (got "
                "[\"x\", \"y\"])"));
}

TEST(Config, ContainerKeyTyposGetSuggestions) {
  EXPECT_THAT(error_of(container("shape = \"cylinder\"\nradious = 0.02\nheight = 0.04\n")),
              HasSubstr("unknown key 'container.radious' (did you mean 'container.radius'?)"));
  EXPECT_THAT(error_of(CYLINDER, {"container.heigth=1"}),
              HasSubstr("(did you mean 'container.height'?)"));
  EXPECT_THAT(error_of(CYLINDER, {"container.periodc=[]"}),
              HasSubstr("(did you mean 'container.periodic'?)"));
}

// A closed unit cube [0,1]^3 in ASCII STL, faces counter-clockwise seen from outside.
const std::string CUBE_STL = [] {
  const double v[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                          {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                        {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
  std::string text = "solid cube\n";
  for (const auto& face : f) {
    text += "facet normal 0 0 0\nouter loop\n";
    for (int k : face) {
      text += "vertex " + std::to_string(v[k][0]) + " " + std::to_string(v[k][1]) + " " +
              std::to_string(v[k][2]) + "\n";
    }
    text += "endloop\nendfacet\n";
  }
  return text + "endsolid cube\n";
}();

TEST(Config, MeshIsReadRelativeToTheConfigFolderAndScaled) {
  test::TempDir dir;
  dir.write("sub/bed.stl", CUBE_STL);
  const auto config =
      dir.write("sub/c.toml", container("shape = \"mesh\"\nfile = \"bed.stl\"\nscale = 2\n"));
  const PackConfig c = read_pack_config(config);
  EXPECT_EQ(c.container.shape, "mesh");
  EXPECT_EQ(c.container.file, dir.path() / "sub" / "bed.stl");
  EXPECT_EQ(c.container.scale, 2.0);
  const auto* mesh = dynamic_cast<const geometry::TriangleMesh*>(c.container.container.get());
  ASSERT_NE(mesh, nullptr);
  EXPECT_EQ(mesh->faces().size(), 12u);
  EXPECT_NEAR(mesh->volume(), 8.0, 1e-12);

  const PackConfig unscaled = read_pack_config(config, {"container.scale=1"});
  EXPECT_NEAR(unscaled.container.container->volume(), 1.0, 1e-12);
}

TEST(Config, MeshRules) {
  test::TempDir dir;
  dir.write("bed.stl", CUBE_STL);
  dir.write("open.stl", CUBE_STL.substr(0, CUBE_STL.find("facet", 300)) + "endsolid cube\n");
  const auto config = dir.write("c.toml", container("shape = \"mesh\"\nfile = \"bed.stl\"\n"));
  EXPECT_EQ(read_pack_config(config).container.scale, 1.0);
  for (const std::string value : {"0", "-0.001", "nan"}) {
    EXPECT_THAT(error_of([&] { read_pack_config(config, {"container.scale=" + value}); }),
                HasSubstr("container.scale must be a finite number > 0 (got " + value + ")"))
        << value;
  }
  EXPECT_THAT(error_of([&] { read_pack_config(config, {"container.file=\"\""}); }),
              HasSubstr("container.file must not be empty"));
  EXPECT_THAT(error_of([&] { read_pack_config(config, {"container.file=3"}); }),
              HasSubstr("container.file must be a string (got 3, an integer)"));

  const std::string missing =
      error_of([&] { read_pack_config(config, {"container.file=nope.stl"}); });
  EXPECT_THAT(missing, HasSubstr("config --set 'container.file=nope.stl': container.file: "));
  EXPECT_THAT(missing, HasSubstr((dir.path() / "nope.stl").string()));
  EXPECT_EQ(missing.find('\n'), std::string::npos) << missing;

  const std::string open = error_of([&] { read_pack_config(config, {"container.file=open.stl"}); });
  EXPECT_THAT(open, HasSubstr("container.file: "));
  EXPECT_THAT(open, HasSubstr("open.stl"));
}

// ---------------------------------------------------------------------------------------------
// particles.packing_fraction and jodrey_tory.target_packing_fraction.

TEST(Config, PackingFractionGivesThePapersCount) {
  // Gan et al. 2010, section 4.1: D = 48.9 mm, H = 46.3 mm, d = 2.3 mm, phi = 0.617, N = 8421.
  const PackConfig c = parse(R"([container]
shape = "cylinder"
radius = 24.45e-3
height = 46.3e-3
[particles]
diameter = 2.3e-3
packing_fraction = 0.617
[jodrey_tory]
target_packing_fraction = 0.617
)");
  EXPECT_EQ(c.size_distribution.count, 8421u);
  EXPECT_EQ(c.diameters.size(), 8421u);
  EXPECT_EQ(c.size_distribution.counts, std::vector<std::size_t>{8421});
  EXPECT_EQ(c.size_distribution.requested_packing_fraction, 0.617);
  EXPECT_EQ(c.jodrey_tory.target_packing_fraction, 0.617);
  // N whole spheres of the requested diameter fill slightly less than phi: below by < 1/N.
  const double phi = 8421 * M_PI * std::pow(2.3e-3, 3) / 6 / c.container.container->volume();
  EXPECT_NEAR(phi, 0.61696, 5e-6);
  EXPECT_LT(phi, 0.617);
  EXPECT_GT(phi, 0.617 * (1 - 1.0 / 8421));
}

TEST(Config, PackingFractionCountIsWholeWhenExact) {
  // A box of 1000 unit-volume spheres at phi = 0.5: exactly 500.
  const double d = std::cbrt(6 / M_PI);
  const PackConfig c = parse(
      "[container]\nshape = \"box\"\nsize = [10, 10, 10]\n[particles]\npacking_fraction = 0.5\n",
      {"particles.diameter=" + fmt_double(d)});
  EXPECT_EQ(c.size_distribution.count, 500u);
}

TEST(Config, PackingFractionOfABinaryMixture) {
  // Volume shares phi_k of spheres of volume v_k: N = phi V sum_k(phi_k / v_k).
  const PackConfig c = parse(R"([container]
shape = "box"
size = [0.02, 0.02, 0.02]
[particles]
distribution = "binary"
diameters = [1.0e-3, 3.0e-3]
volume_fractions = [0.3, 0.7]
packing_fraction = 0.6
)");
  const double v_small = M_PI * 1e-9 / 6;
  const double v_large = M_PI * 27e-9 / 6;
  const double exact = 0.6 * 8e-6 * (0.7 / v_large + 0.3 / v_small);
  EXPECT_EQ(c.size_distribution.count, static_cast<std::size_t>(std::floor(exact)));
  EXPECT_EQ(c.diameters.size(), c.size_distribution.count);
  EXPECT_EQ(c.size_distribution.requested_packing_fraction, 0.6);
  EXPECT_EQ(c.size_distribution.counts[0] + c.size_distribution.counts[1],
            c.size_distribution.count);
  EXPECT_NEAR(c.size_distribution.volume_fractions[0], 0.7, 1e-3);
}

TEST(Config, CountGivenLeavesNoRequestedPackingFraction) {
  EXPECT_EQ(parse(CYLINDER).size_distribution.requested_packing_fraction, 0.0);
  EXPECT_EQ(parse(CYLINDER).jodrey_tory.target_packing_fraction, 0.0);
}

TEST(Config, PackingFractionRules) {
  for (const std::string value : {"0", "1", "-0.1", "1.5", "nan", "0.0"}) {
    EXPECT_THAT(
        error_of(CYLINDER_BY_FRACTION, {"particles.packing_fraction=" + value}),
        HasSubstr("particles.packing_fraction must be a number in (0, 1) (got " + value + ")"))
        << value;
  }
  EXPECT_THAT(error_of(CYLINDER_BY_FRACTION, {"particles.packing_fraction=dense"}),
              HasSubstr("particles.packing_fraction must be a number in (0, 1) (got \"dense\", "
                        "a string)"));
  EXPECT_EQ(error_of(CYLINDER_BY_FRACTION, {"particles.count=100"}),
            "config 'cfg/test.toml' line 7: particles.packing_fraction cannot be combined with "
            "particles.count (give one of them: the count follows from the packing fraction)");
  EXPECT_THAT(error_of(BASE, {"particles.packing_fraction=0.6"}),
              HasSubstr("particles.packing_fraction does not apply to container.shape = "
                        "\"periodic_box\" (a periodic box is dimensionless"));
  EXPECT_THAT(
      error_of("[container]\nshape = \"periodic_box\"\n[particles]\ndiameter = 1\n"
               "packing_fraction = 0.6\n"),
      HasSubstr("particles.packing_fraction does not apply to container.shape = \"periodic_box\""));
}

TEST(Config, PackingFractionWithADiametersFileIsAnError) {
  test::TempDir dir;
  dir.write("d.txt", "1.0e-3\n2.0e-3\n");
  const auto config = dir.write("c.toml",
                                "[container]\nshape = \"sphere\"\nradius = 0.01\n[particles]\n"
                                "diameters_file = \"d.txt\"\npacking_fraction = 0.5\n");
  EXPECT_THAT(error_of([&] { read_pack_config(config); }),
              HasSubstr("particles.packing_fraction cannot be combined with "
                        "particles.diameters_file"));
}

TEST(Config, PackingFractionMustGiveAtLeastTwoSpheres) {
  EXPECT_THAT(error_of(CYLINDER_BY_FRACTION, {"particles.diameter=0.035"}),
              HasSubstr("config 'cfg/test.toml' line 7: particles.packing_fraction = 0.6 gives 1 "
                        "sphere in the container (volume 5.02655e-05, 1.34344 spheres exactly)"));
  EXPECT_THAT(error_of(CYLINDER_BY_FRACTION, {"particles.diameter=0.1"}),
              HasSubstr("gives 0 spheres in the container"));
  EXPECT_THAT(error_of(CYLINDER_BY_FRACTION, {"particles.diameter=0.1"}),
              HasSubstr("the Jodrey-Tory algorithm needs at least 2"));
}

TEST(Config, PackingFractionMustNotGiveTooManySpheres) {
  EXPECT_THAT(error_of(CYLINDER_BY_FRACTION, {"particles.diameter=1e-6"}),
              HasSubstr("particles.packing_fraction = 0.6 gives 5.76e+13 spheres in the container "
                        "(volume 5.02655e-05), more than the 4294967294 supported"));
}

TEST(Config, CountMissingSuggestsPackingFractionForFixedContainers) {
  EXPECT_THAT(
      error_of("[container]\nshape = \"sphere\"\nradius = 1\n[particles]\ndiameter = 0.1\n"),
      HasSubstr("particles.count is missing (the number of spheres, an integer > 0; or "
                "give particles.packing_fraction"));
  EXPECT_THAT(error_of("[container]\nshape = \"periodic_box\"\n[particles]\ndiameter = 0.1\n"),
              Not(HasSubstr("packing_fraction")));
}

TEST(Config, TargetPackingFraction) {
  EXPECT_EQ(parse(CYLINDER, {"jodrey_tory.target_packing_fraction=0.6"})
                .jodrey_tory.target_packing_fraction,
            0.6);
  // A periodic box takes a target too: the engine contracts towards it the same way.
  EXPECT_EQ(
      parse(BASE, {"jodrey_tory.target_packing_fraction=0.5"}).jodrey_tory.target_packing_fraction,
      0.5);
  for (const std::string value : {"0", "1", "-0.5", "2", "nan", "inf"}) {
    EXPECT_THAT(error_of(CYLINDER, {"jodrey_tory.target_packing_fraction=" + value}),
                HasSubstr("jodrey_tory.target_packing_fraction must be a number in (0, 1) (got " +
                          value + ")"))
        << value;
  }
  EXPECT_THAT(error_of(CYLINDER, {"jodrey_tory.target_packing_fraction=true"}),
              HasSubstr("(got true, a boolean)"));
}

TEST(Config, BinaryMixtureIsSortedLargeFirstWithFractionsAligned) {
  const PackConfig c = parse(BINARY);
  const SizeDistributionConfig& psd = c.size_distribution;
  EXPECT_EQ(psd.kind, "binary");
  EXPECT_EQ(psd.diameters, (std::vector<double>{3e-3, 1e-3}));
  EXPECT_EQ(psd.requested_volume_fractions, (std::vector<double>{0.7, 0.3}));
  ASSERT_EQ(c.diameters.size(), 1000u);
  const auto large =
      static_cast<std::size_t>(std::count(c.diameters.begin(), c.diameters.end(), 3e-3));
  ASSERT_EQ(psd.counts, (std::vector<std::size_t>{large, 1000 - large}));
  // N_L = round(0.7 * 1000 * 1 / (0.3 * 27 + 0.7 * 1)) = round(79.5...) = 80.
  EXPECT_EQ(large, 80u);
  const double realised = 80.0 * 27.0 / (80.0 * 27.0 + 920.0);
  EXPECT_NEAR(psd.volume_fractions[0], realised, 1e-12);
  EXPECT_NEAR(psd.volume_fractions[0] + psd.volume_fractions[1], 1.0, 1e-12);
  EXPECT_EQ(c.diameters.front(), 3e-3);
  EXPECT_EQ(c.diameters.back(), 1e-3);
}

TEST(Config, BinaryFractionsMaySumToOneWithinTolerance) {
  EXPECT_NO_THROW(parse(BINARY, {"particles.volume_fractions=[0.3, 0.70000000001]"}));
  EXPECT_THAT(error_of(BINARY, {"particles.volume_fractions=[0.3, 0.6]"}),
              HasSubstr("particles.volume_fractions must sum to 1 (got [0.3, 0.6], sum 0.9)"));
  EXPECT_NO_THROW(parse(BINARY, {"particles.volume_fractions=[0, 1]"}));
}

TEST(Config, BinaryRules) {
  EXPECT_THAT(error_of(BINARY, {"particles.volume_fractions=[1.2, -0.2]"}),
              HasSubstr("particles.volume_fractions must each lie in [0, 1]"));
  EXPECT_THAT(error_of(BINARY, {"particles.diameters=[1.0, 2.0, 3.0]"}),
              HasSubstr("particles.diameters must be an array of 2 numbers (got [1.0, 2.0, 3.0])"));
  EXPECT_THAT(error_of(BINARY, {"particles.diameters=[1.0, \"x\"]"}),
              HasSubstr("particles.diameters must be an array of 2 numbers"));
  EXPECT_THAT(error_of(BINARY, {"particles.diameters=[1.0, -2.0]"}),
              HasSubstr("particles.diameters must hold finite numbers > 0 (got [1.0, -2.0])"));
  EXPECT_THAT(error_of(BINARY, {"particles.diameters=[2.0, 2.0]"}),
              HasSubstr("particles.diameters must be two different diameters"));
  EXPECT_THAT(error_of(BINARY, {"particles.diameter=1.0"}),
              HasSubstr("particles.diameter cannot be combined with particles.distribution = "
                        "\"binary\""));
  EXPECT_THAT(error_of(BINARY, {"particles.count=-1"}), HasSubstr("particles.count must be"));
  EXPECT_THAT(error_of("[container]\nshape = \"periodic_box\"\n[particles]\ncount = 3\n"
                       "distribution = \"binary\"\ndiameters = [1.0, 2.0]\n"),
              HasSubstr("needs particles.diameters = [d_large, d_small] and "
                        "particles.volume_fractions"));
}

TEST(Config, DistributionNames) {
  EXPECT_EQ(parse(BASE, {"particles.distribution=mono"}).size_distribution.kind, "mono");
  EXPECT_THAT(error_of(BINARY, {"particles.distribution=binery"}),
              HasSubstr("particles.distribution \"binery\" is not a known distribution (did you "
                        "mean \"binary\"?)"));
  EXPECT_THAT(error_of(BINARY, {"particles.distribution=continuous"}),
              HasSubstr("particles.distribution \"continuous\" is not a distribution name: give "
                        "\"uniform\", \"normal\" or \"lognormal\""));
  EXPECT_THAT(error_of(BINARY, {"particles.distribution=tabulated"}), HasSubstr("give \"sieve\""));
  EXPECT_THAT(error_of(BINARY, {"particles.distribution=lognormel"}),
              HasSubstr("(did you mean \"lognormal\"?)"));
  EXPECT_THAT(error_of(BINARY, {"particles.distribution=mono"}),
              HasSubstr("particles.distribution = \"mono\" needs particles.diameter"));
  EXPECT_THAT(error_of(BASE, {"particles.diameters=[1.0, 2.0]"}),
              HasSubstr("particles.diameters needs particles.distribution = \"binary\""));
}

TEST(Config, ParticlesNeedASize) {
  EXPECT_THAT(error_of("[container]\nshape = \"periodic_box\"\n[particles]\ncount = 3\n"),
              HasSubstr("[particles] needs the sphere sizes"));
  EXPECT_THAT(error_of("[container]\nshape = \"periodic_box\"\n"),
              HasSubstr("[particles] needs the sphere sizes"));
}

TEST(Config, SyntaxErrorNamesFileLineAndColumn) {
  const std::string e =
      error_of("[container]\nshape = \"periodic_box\"\n[particles]\ncount = = 3\n");
  EXPECT_THAT(e, HasSubstr("config 'cfg/test.toml' line 4, column"));
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(Config, SetOverridesAndIsRecorded) {
  const PackConfig c = parse(BASE, {"jodrey_tory.seed=7", "particles.count=20",
                                    "jodrey_tory.contraction_rate=1e-2", "output.directory=o/x"});
  EXPECT_EQ(c.jodrey_tory.seed, 7u);
  EXPECT_EQ(c.diameters.size(), 20u);
  EXPECT_EQ(c.jodrey_tory.contraction_rate, 1e-2);
  EXPECT_EQ(c.output_directory, "o/x");
  EXPECT_EQ(c.overrides.size(), 4u);
}

TEST(Config, SetValuesThatAreNotTomlAreStrings) {
  const std::string no_shape = "[particles]\ncount = 3\ndiameter = 1.0\n";
  EXPECT_EQ(parse(no_shape, {"container.shape=periodic_box"}).container.shape, "periodic_box");
  EXPECT_EQ(parse(no_shape, {"container.shape=\"periodic_box\""}).container.shape, "periodic_box");
  EXPECT_EQ(parse(no_shape, {"container.shape = periodic_box "}).container.shape, "periodic_box");
}

TEST(Config, LaterSetWins) {
  EXPECT_EQ(parse(BASE, {"jodrey_tory.seed=7", "jodrey_tory.seed=9"}).jodrey_tory.seed, 9u);
}

TEST(Config, SetKeysObeyTheSameRules) {
  EXPECT_EQ(error_of(BASE, {"particles.diamter=1"}),
            "config --set 'particles.diamter=1': unknown key 'particles.diamter' (did you mean "
            "'particles.diameter'?)");
  EXPECT_THAT(error_of(BASE, {"partcles.count=1"}),
              HasSubstr("config --set 'partcles.count=1': unknown section 'partcles' (did you "
                        "mean 'particles'?)"));
}

TEST(Config, SetNeedsSectionDotKeyEqualsValue) {
  for (const std::string bad :
       {"seed=1", "jodrey_tory.seed", "=1", "a.b.c=1", ".seed=1", "jodrey_tory.=1"}) {
    EXPECT_THAT(error_of(BASE, {bad}),
                HasSubstr("--set '" + bad + "' must have the form section.key=value"))
        << bad;
  }
}

TEST(Config, SetOntoANonTableSectionIsAnError) {
  EXPECT_THAT(error_of("output = 3\n" + BASE, {"output.directory=x"}),
              HasSubstr("'output' in 'cfg/test.toml' is not a table"));
}

TEST(Config, EditDistance) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("diamter", "diameter"), 1u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("seed", "seed"), 0u);
}

TEST(Config, ReadsAFileAndReportsAMissingOne) {
  test::TempDir dir;
  const auto file = dir.write("a.toml", BASE);
  EXPECT_EQ(read_pack_config(file).diameters.size(), 10u);
  const auto missing = dir / "missing.toml";
  EXPECT_EQ(error_of([&] { read_pack_config(missing); }),
            "config '" + missing.string() + "': cannot open (No such file or directory)");
  EXPECT_THAT(error_of([&] { read_pack_config(dir.path()); }),
              HasSubstr("cannot open (is a directory)"));
}

TEST(Config, DiametersFileIsRelativeToTheConfigFolder) {
  test::TempDir dir;
  dir.write("sub/d.txt", "# diameters\n1.0e-3\n2.0e-3\n\n2.0e-3\n");
  const auto config = dir.write("sub/c.toml",
                                "[container]\nshape = \"periodic_box\"\n[particles]\n"
                                "diameters_file = \"d.txt\"\n");
  const PackConfig c = read_pack_config(config);
  EXPECT_EQ(c.diameters, (std::vector<double>{1e-3, 2e-3, 2e-3}));
  EXPECT_EQ(c.size_distribution.kind, "file");
  EXPECT_EQ(c.size_distribution.file, dir.path() / "sub" / "d.txt");
  EXPECT_EQ(c.size_distribution.count, 3u);
  EXPECT_EQ(c.size_distribution.diameters, (std::vector<double>{2e-3, 1e-3}));
  EXPECT_EQ(c.size_distribution.counts, (std::vector<std::size_t>{2, 1}));
  EXPECT_NEAR(c.size_distribution.volume_fractions[0], 16.0 / 17.0, 1e-12);

  EXPECT_EQ(read_pack_config(config, {"particles.count=3"}).diameters.size(), 3u);
  EXPECT_THAT(error_of([&] { read_pack_config(config, {"particles.count=4"}); }),
              HasSubstr("particles.count = 4 does not match the 3 diameters in"));
  EXPECT_THAT(error_of([&] { read_pack_config(config, {"particles.diameter=1.0"}); }),
              HasSubstr("particles.diameter cannot be combined with particles.diameters_file"));
  EXPECT_THAT(error_of([&] { read_pack_config(config, {"particles.diameters_file=nope.txt"}); }),
              HasSubstr("diameters file '" + (dir.path() / "sub" / "nope.txt").string() +
                        "': cannot open (No such file or directory)"));
}

TEST(Config, ManyDistinctFileDiametersAreNotListed) {
  test::TempDir dir;
  std::string lines;
  for (int i = 1; i <= 100; ++i) lines += std::to_string(1.0 + 0.01 * i) + "\n";
  dir.write("d.txt", lines);
  const auto config = dir.write(
      "c.toml", "[container]\nshape = \"periodic_box\"\n[particles]\ndiameters_file = \"d.txt\"\n");
  const PackConfig c = read_pack_config(config);
  EXPECT_EQ(c.diameters.size(), 100u);
  EXPECT_TRUE(c.size_distribution.diameters.empty());
}

}  // namespace
}  // namespace pebblepack::io
