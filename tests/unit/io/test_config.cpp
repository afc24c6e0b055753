#include "pebblepack/io/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "temp_dir.h"

namespace pebblepack::io {
namespace {

using ::testing::HasSubstr;

const std::string BASE = R"([container]
shape = "periodic_box"

[particles]
count = 10
diameter = 1e-3
)";

PackConfig parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return parse_pack_config(text, "cfg/test.toml", overrides);
}

/// The message of the std::invalid_argument that `f` throws ("" and a failure if none).
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument thrown";
  return "";
}

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return error_of([&] { parse(text, overrides); });
}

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
                        "distribution, diameters, volume_fractions, diameters_file)"));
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
  EXPECT_THAT(error_of(particles), HasSubstr("container.shape is missing"));
  for (const std::string shape : {"box", "cylinder", "annulus", "sphere", "mesh"}) {
    EXPECT_THAT(error_of(particles, {"container.shape=" + shape}),
                HasSubstr("container.shape \"" + shape +
                          "\" is not supported yet (supported: periodic_box)"))
        << shape;
  }
  EXPECT_THAT(error_of(particles, {"container.shape=periodic_bx"}),
              HasSubstr("container.shape \"periodic_bx\" is not a known shape (did you mean "
                        "\"periodic_box\"?)"));
  EXPECT_THAT(error_of(particles, {"container.shape=cilinder"}),
              HasSubstr("(did you mean \"cylinder\"?)"));
  EXPECT_THAT(error_of(particles, {"container.shape=torus"}),
              HasSubstr("\"torus\" is not a known shape (supported: periodic_box)"));
  EXPECT_THAT(error_of(particles, {"container.shape=3"}),
              HasSubstr("container.shape must be a string (got 3, an integer)"));
}

TEST(Config, CylinderIsReportedBeforeItsKeys) {
  EXPECT_THAT(error_of("[container]\nshape = \"cylinder\"\nradius = 0.02\nheight = 0.04\n"
                       "[particles]\ncount = 3\ndiameter = 1.0\n"),
              HasSubstr("container.shape \"cylinder\" is not supported yet"));
}

TEST(Config, ReservedKeysGetSpecificMessages) {
  EXPECT_THAT(error_of(BASE, {"container.radius=0.1"}),
              HasSubstr("container.radius does not apply to container.shape = \"periodic_box\""));
  EXPECT_THAT(error_of(BASE, {"particles.packing_fraction=0.6"}),
              HasSubstr("particles.packing_fraction is not supported yet"));
  EXPECT_THAT(error_of(BASE, {"jodrey_tory.target_packing_fraction=0.6"}),
              HasSubstr("jodrey_tory.target_packing_fraction is not supported yet"));
  EXPECT_THAT(error_of(BASE, {"output.formats=[\"vtk\"]"}),
              HasSubstr("output.formats is not supported yet"));
}

const std::string BINARY = R"([container]
shape = "periodic_box"
[particles]
count = 1000
distribution = "binary"
diameters = [1.0e-3, 3.0e-3]
volume_fractions = [0.3, 0.7]
)";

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
              HasSubstr("particles.distribution \"continuous\" is not supported yet"));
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
