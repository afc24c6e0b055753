// Tests of the [particles] distributions beyond mono and binary lists (binary by size ratio,
// discrete, uniform, normal, lognormal, sieve, file) and the memory guard on the count:
// sampled sizes against their distributions, and the messages of bad keys.
#include "pebblepack/io/config/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "pebblepack/core/random.h"
#include "pebblepack/psd/continuous_distribution.h"
#include "config_test_support.h"
#include "temp_dir.h"

namespace pebblepack::io {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using namespace testing_support;

// ---------------------------------------------------------------------------------------------
// Size distributions beyond mono and binary lists (docs/size_distributions.md).

const std::string PERIODIC = "[container]\nshape = \"periodic_box\"\n[particles]\n";

TEST(Config, BinaryBySizeRatioIsTheSameMixtureAsByDiameters) {
  const PackConfig by_ratio = parse(PERIODIC + R"(count = 1000
distribution = "binary"
diameter = 3.0e-3
size_ratio = 3
large_volume_fraction = 0.7
)");
  const PackConfig by_list = parse(BINARY);
  EXPECT_EQ(by_ratio.diameters, by_list.diameters);
  const SizeDistributionConfig& psd = by_ratio.size_distribution;
  EXPECT_EQ(psd.kind, "binary");
  EXPECT_EQ(psd.diameters, (std::vector<double>{3e-3, 1e-3}));
  EXPECT_EQ(psd.counts, (std::vector<std::size_t>{80, 920}));
  EXPECT_EQ(psd.size_ratio, 3.0);
  EXPECT_NEAR(psd.requested_volume_fractions[1], 0.3, 1e-15);
}

TEST(Config, BinaryBySizeRatioRules) {
  const std::string cfg = PERIODIC +
                          "count = 100\ndistribution = \"binary\"\ndiameter = 3e-3\n"
                          "size_ratio = 3\nlarge_volume_fraction = 0.7\n";
  for (const std::string value : {"1", "0.5", "-3", "inf", "nan"}) {
    EXPECT_THAT(error_of(cfg, {"particles.size_ratio=" + value}),
                HasSubstr("particles.size_ratio must be a finite number > 1 (r_L / r_S, the "
                          "large over the small diameter) (got " +
                          value + ")"))
        << value;
  }
  EXPECT_THAT(error_of(cfg, {"particles.large_volume_fraction=1.5"}),
              HasSubstr("particles.large_volume_fraction must be a number in [0, 1] (got 1.5)"));
  EXPECT_THAT(error_of(cfg, {"particles.diameters=[3e-3, 1e-3]"}),
              HasSubstr("particles.diameters does not apply to particles.distribution = "
                        "\"binary\" (its keys: diameter, size_ratio, large_volume_fraction (or "
                        "diameters, volume_fractions))"));
  EXPECT_THAT(error_of(PERIODIC + "count = 100\ndistribution = \"binary\"\ndiameter = 3e-3\n"
                                  "size_ratio = 3\n"),
              HasSubstr("particles.distribution = \"binary\" by size ratio needs "
                        "particles.diameter (the large diameter), particles.size_ratio"));
}

const std::string DISCRETE = PERIODIC + R"(count = 20
distribution = "discrete"
diameters = [0.5e-3, 2.0e-3, 1.0e-3]
volume_fractions = [0.25, 0.5, 0.25]
)";

TEST(Config, DiscreteByVolumeFractions) {
  // Hand-computed (see test_discrete_distribution.cpp): 20 spheres split 1, 4, 15.
  const PackConfig c = parse(DISCRETE);
  const SizeDistributionConfig& psd = c.size_distribution;
  EXPECT_EQ(psd.kind, "discrete");
  EXPECT_EQ(psd.diameters, (std::vector<double>{2e-3, 1e-3, 0.5e-3}));
  EXPECT_EQ(psd.counts, (std::vector<std::size_t>{1, 4, 15}));
  EXPECT_EQ(psd.requested_volume_fractions, (std::vector<double>{0.5, 0.25, 0.25}));
  ASSERT_EQ(c.diameters.size(), 20u);
  EXPECT_EQ(std::count(c.diameters.begin(), c.diameters.end(), 1e-3), 4);
  // Volumes 8, 4, 15/8 (in units of (0.5 mm)^3 / 8...): shares 8/13.875, 4/13.875, 1.875/13.875.
  EXPECT_NEAR(psd.volume_fractions[0], 8.0 / 13.875, 1e-12);
  EXPECT_NEAR(psd.volume_fractions[1], 4.0 / 13.875, 1e-12);
  EXPECT_NEAR(psd.volume_fractions[2], 1.875 / 13.875, 1e-12);
}

TEST(Config, DiscreteByNumberFractions) {
  // 7 spheres at 0.5, 0.3, 0.2: quotas 3.5, 2.1, 1.4 give 4, 2, 1 (largest remainder).
  const PackConfig c = parse(PERIODIC + R"(count = 7
distribution = "discrete"
diameters = [3.0, 2.0, 1.0]
number_fractions = [0.5, 0.3, 0.2]
)");
  EXPECT_EQ(c.size_distribution.counts, (std::vector<std::size_t>{4, 2, 1}));
  EXPECT_EQ(c.diameters, (std::vector<double>{3, 3, 3, 3, 2, 2, 1}));
  EXPECT_EQ(c.size_distribution.requested_number_fractions, (std::vector<double>{0.5, 0.3, 0.2}));
  EXPECT_TRUE(c.size_distribution.requested_volume_fractions.empty());
  EXPECT_NEAR(c.size_distribution.volume_fractions[0], 108.0 / (108 + 16 + 1), 1e-12);
}

TEST(Config, DiscreteRules) {
  EXPECT_THAT(error_of(DISCRETE, {"particles.volume_fractions=[0.25, 0.5, 0.2]"}),
              HasSubstr("particles.volume_fractions must sum to 1 (got [0.25, 0.5, 0.2], sum "
                        "0.95)"));
  EXPECT_NO_THROW(parse(DISCRETE, {"particles.volume_fractions=[0.25, 0.5, 0.2500000000001]"}));
  EXPECT_THAT(error_of(DISCRETE, {"particles.volume_fractions=[0.5, 0.5]"}),
              HasSubstr("particles.volume_fractions must have one entry per diameter (3 in "
                        "particles.diameters, got [0.5, 0.5])"));
  EXPECT_THAT(error_of(DISCRETE, {"particles.volume_fractions=[1.25, 0.0, -0.25]"}),
              HasSubstr("particles.volume_fractions must each lie in [0, 1]"));
  EXPECT_THAT(error_of(DISCRETE, {"particles.number_fractions=[0.2, 0.3, 0.5]"}),
              HasSubstr("particles.number_fractions cannot be combined with "
                        "particles.volume_fractions"));
  EXPECT_THAT(error_of(DISCRETE, {"particles.diameters=[1e-3, -2e-3, 3e-3]"}),
              HasSubstr("particles.diameters must hold finite numbers > 0 (got [0.001, -0.002, "
                        "0.003])"));
  EXPECT_THAT(error_of(DISCRETE, {"particles.diameters=[1e-3, 2e-3, 1e-3]"}),
              HasSubstr("particles.diameters must be distinct (got 0.001 twice"));
  EXPECT_THAT(error_of(DISCRETE, {"particles.diameters=[]"}),
              HasSubstr("particles.diameters must be a non-empty array of numbers (got [])"));
  EXPECT_THAT(error_of(PERIODIC + "count = 3\ndistribution = \"discrete\"\ndiameters = [1, 2]\n"),
              HasSubstr("particles.distribution = \"discrete\" needs particles.diameters = "
                        "[d_1, d_2, ...] and particles.volume_fractions or "
                        "particles.number_fractions"));
  EXPECT_THAT(error_of(DISCRETE, {"particles.min_diameter=1e-3"}),
              HasSubstr("particles.min_diameter does not apply to particles.distribution = "
                        "\"discrete\" (its keys: diameters, and volume_fractions or "
                        "number_fractions)"));
}

const std::string UNIFORM = PERIODIC + R"(count = 2000
distribution = "uniform"
min_diameter = 1.0e-3
max_diameter = 2.0e-3
)";

TEST(Config, UniformIsSampledFromTheSeedOnItsOwnStream) {
  const PackConfig c = parse(UNIFORM);
  EXPECT_EQ(c.size_distribution.kind, "uniform");
  ASSERT_EQ(c.diameters.size(), 2000u);
  double mean = 0.0;
  for (double d : c.diameters) {
    ASSERT_GE(d, 1e-3);
    ASSERT_LE(d, 2e-3);
    mean += d / 2000;
  }
  EXPECT_NEAR(mean, 1.5e-3, 1e-6);  // stratified: far inside one standard error (6.5e-6)
  EXPECT_TRUE(c.size_distribution.diameters.empty());
  EXPECT_EQ(c.size_distribution.min_diameter, 1e-3);
  EXPECT_EQ(c.size_distribution.max_diameter, 2e-3);
  // Same seed: the same diameters; another seed: others; drawn from a stream of their own.
  EXPECT_EQ(parse(UNIFORM).diameters, c.diameters);
  EXPECT_EQ(parse(UNIFORM, {"jodrey_tory.seed=1"}).diameters, c.diameters);
  EXPECT_NE(parse(UNIFORM, {"jodrey_tory.seed=2"}).diameters, c.diameters);
  auto engine = core::make_random_engine(1, SIZE_DISTRIBUTION_STREAM);
  EXPECT_EQ(psd::ContinuousDistribution::uniform(1e-3, 2e-3).sample(2000, engine), c.diameters);
}

TEST(Config, PackingFractionGivesTheCountOfAnyDistribution) {
  // Uniform on [1, 2] mm: E[d^3] = (2^4 - 1) / 4 mm^3 = 3.75 mm^3, v = pi/6 * 3.75 mm^3.
  const std::string box =
      "[container]\nshape = \"box\"\nsize = [0.02, 0.02, 0.02]\n[particles]\n"
      "distribution = \"uniform\"\nmin_diameter = 1e-3\nmax_diameter = 2e-3\n"
      "packing_fraction = 0.6\n";
  const PackConfig c = parse(box);
  const double exact = 0.6 * 8e-6 / (M_PI / 6 * 3.75e-9);
  EXPECT_EQ(c.size_distribution.count, static_cast<std::size_t>(std::floor(exact)));
  EXPECT_EQ(c.diameters.size(), c.size_distribution.count);
  EXPECT_NEAR(c.size_distribution.mean_volume, M_PI / 6 * 3.75e-9, 1e-22);
}

TEST(Config, UniformRules) {
  EXPECT_THAT(error_of(UNIFORM, {"particles.min_diameter=3e-3"}),
              HasSubstr("line 7: particles.max_diameter must be > particles.min_diameter (got "
                        "0.002 and 0.003)"));
  EXPECT_THAT(error_of(UNIFORM, {"particles.min_diameter=0"}),
              HasSubstr("particles.min_diameter must be a finite number > 0 (got 0)"));
  EXPECT_THAT(error_of(UNIFORM, {"particles.max_diameter=-1"}),
              HasSubstr("particles.max_diameter must be a finite number > 0 (got -1)"));
  EXPECT_THAT(error_of(PERIODIC + "count = 10\ndistribution = \"uniform\"\nmax_diameter = 2\n"),
              HasSubstr("particles.min_diameter is missing (particles.distribution = "
                        "\"uniform\" needs particles.min_diameter and particles.max_diameter)"));
  EXPECT_THAT(error_of(UNIFORM, {"particles.mean_diameter=1.5e-3"}),
              HasSubstr("particles.mean_diameter does not apply to particles.distribution = "
                        "\"uniform\" (its keys: min_diameter, max_diameter)"));
  EXPECT_THAT(error_of(UNIFORM, {"particles.diameter=1.5e-3"}),
              HasSubstr("particles.diameter does not apply to particles.distribution = "
                        "\"uniform\""));
}

const std::string NORMAL = PERIODIC + R"(count = 1000
distribution = "normal"
mean_diameter = 1.0e-3
std_diameter = 0.1e-3
min_diameter = 0.8e-3
max_diameter = 1.3e-3
)";

TEST(Config, NormalAndLognormal) {
  const PackConfig c = parse(NORMAL);
  EXPECT_EQ(c.size_distribution.kind, "normal");
  EXPECT_EQ(c.size_distribution.mean_diameter, 1e-3);
  EXPECT_EQ(c.size_distribution.std_diameter, 0.1e-3);
  for (double d : c.diameters) {
    ASSERT_GE(d, 0.8e-3);
    ASSERT_LE(d, 1.3e-3);
  }
  // Without bounds: truncated at 0 only.
  const PackConfig open = parse(PERIODIC +
                                "count = 500\ndistribution = \"lognormal\"\n"
                                "mean_diameter = 1e-3\nstd_diameter = 0.2e-3\n");
  EXPECT_EQ(open.size_distribution.kind, "lognormal");
  EXPECT_EQ(open.size_distribution.min_diameter, 0.0);
  EXPECT_EQ(open.size_distribution.max_diameter, std::numeric_limits<double>::infinity());
  double mean = 0.0;
  for (double d : open.diameters) mean += d / 500;
  EXPECT_NEAR(mean, 1e-3, 3 * 0.2e-3 / std::sqrt(500.0));
}

TEST(Config, NormalRules) {
  for (const std::string value : {"0", "-0.5", "nan"}) {
    EXPECT_THAT(
        error_of(NORMAL, {"particles.std_diameter=" + value}),
        HasSubstr("particles.std_diameter must be a finite number > 0 (got " + value + ")"));
  }
  EXPECT_THAT(error_of(NORMAL, {"particles.mean_diameter=1.5e-3"}),
              HasSubstr("particles.mean_diameter must lie in [particles.min_diameter, "
                        "particles.max_diameter] = [0.0008, 0.0013] (got 0.0015)"));
  EXPECT_THAT(error_of(NORMAL, {"particles.min_diameter=-1e-3"}),
              HasSubstr("particles.min_diameter must be a finite number >= 0 (got -0.001)"));
  EXPECT_THAT(error_of(NORMAL, {"particles.max_diameter=0.5e-3"}),
              HasSubstr("particles.max_diameter must be > particles.min_diameter (got 0.0005 and "
                        "0.0008)"));
  EXPECT_THAT(error_of(PERIODIC + "count = 10\ndistribution = \"normal\"\nmean_diameter = 1\n"),
              HasSubstr("particles.std_diameter is missing (particles.distribution = \"normal\" "
                        "needs particles.mean_diameter and particles.std_diameter"));
  EXPECT_THAT(error_of(NORMAL, {"particles.sieve_file=\"s.csv\""}),
              HasSubstr("particles.sieve_file does not apply to particles.distribution = "
                        "\"normal\" (its keys: mean_diameter, std_diameter, min_diameter, "
                        "max_diameter)"));
}

TEST(Config, KeysOfOtherDistributionsWithEqualSpheresNameWhoTakesThem) {
  EXPECT_THAT(error_of(BASE, {"particles.min_diameter=1e-3"}),
              HasSubstr("particles.min_diameter needs particles.distribution = \"uniform\" or "
                        "\"normal\" or \"lognormal\""));
  EXPECT_THAT(error_of(BASE, {"particles.number_fractions=[1]"}),
              HasSubstr("particles.number_fractions needs particles.distribution = "
                        "\"discrete\""));
  EXPECT_THAT(error_of(BASE, {"particles.size_ratio=3"}),
              HasSubstr("particles.size_ratio needs particles.distribution = \"binary\""));
}

const std::string SIEVE_CSV =
    "# illustrative\ndiameter,fraction_passing\n1.0e-3,0\n2.0e-3,0.5\n"
    "3.0e-3,1\n";

TEST(Config, SieveTableIsReadRelativeToTheConfigFolder) {
  test::TempDir dir;
  dir.write("sub/s.csv", SIEVE_CSV);
  const auto config = dir.write("sub/c.toml", PERIODIC +
                                                  "count = 3000\ndistribution = \"sieve\"\n"
                                                  "sieve_file = \"s.csv\"\n");
  const PackConfig c = read_pack_config(config);
  const SizeDistributionConfig& psd = c.size_distribution;
  EXPECT_EQ(psd.kind, "sieve");
  EXPECT_EQ(psd.file, dir.path() / "sub" / "s.csv");
  EXPECT_EQ(psd.sieve_diameters, (std::vector<double>{1e-3, 2e-3, 3e-3}));
  EXPECT_EQ(psd.sieve_fraction_passing, (std::vector<double>{0, 0.5, 1}));
  // E[d^3] = 4.5 mm^3 (test_sieve_distribution.cpp).
  EXPECT_NEAR(psd.mean_volume, M_PI / 6 * 4.5e-9, 1e-21);
  ASSERT_EQ(c.diameters.size(), 3000u);
  double total = 0.0, below = 0.0;
  for (double d : c.diameters) {
    total += d * d * d;
    if (d < 2e-3) below += d * d * d;
  }
  EXPECT_NEAR(below / total, 0.5, 3 * 27 / (4.5 * 3000));
  EXPECT_EQ(read_pack_config(config).diameters, c.diameters);
}

TEST(Config, SieveRules) {
  test::TempDir dir;
  dir.write("bad.csv", "diameter,fraction_passing\n1.0e-3,0\n0.9e-3,0.5\n3.0e-3,1\n");
  dir.write("short.csv", "diameter,fraction_passing\n1.0e-3,0\n3.0e-3,0.8\n");
  dir.write("one.csv", "diameter,fraction_passing\n1.0e-3,0\n");
  const auto config = dir.write("c.toml", PERIODIC +
                                              "count = 30\ndistribution = \"sieve\"\n"
                                              "sieve_file = \"bad.csv\"\n");
  const std::string bad = error_of([&] { read_pack_config(config); });
  EXPECT_THAT(bad, HasSubstr("line 6: particles.sieve_file: sieve table '" +
                             (dir.path() / "bad.csv").string() +
                             "' line 3: diameters must increase strictly (got 0.9e-3 after "
                             "0.001)"));
  EXPECT_THAT(error_of([&] { read_pack_config(config, {"particles.sieve_file=short.csv"}); }),
              HasSubstr("line 3: fraction_passing must reach 1 at the last (largest) diameter "
                        "(got 0.8)"));
  EXPECT_THAT(error_of([&] { read_pack_config(config, {"particles.sieve_file=one.csv"}); }),
              HasSubstr("needs at least 2 rows (got 1)"));
  EXPECT_THAT(error_of([&] { read_pack_config(config, {"particles.sieve_file=none.csv"}); }),
              HasSubstr("cannot open (No such file or directory)"));
  EXPECT_THAT(error_of([&] { read_pack_config(config, {"particles.sieve_file=\"\""}); }),
              HasSubstr("particles.sieve_file must not be empty"));
  EXPECT_THAT(error_of(PERIODIC + "count = 30\ndistribution = \"sieve\"\n"),
              HasSubstr("particles.sieve_file is missing (particles.distribution = \"sieve\" "
                        "needs particles.sieve_file = \"PATH\")"));
}

TEST(Config, FileIsTheExplicitNameForADiametersFile) {
  test::TempDir dir;
  dir.write("d.txt", "1.0e-3\n2.0e-3\n");
  const auto config = dir.write("c.toml", PERIODIC +
                                              "distribution = \"file\"\n"
                                              "diameters_file = \"d.txt\"\n");
  const PackConfig c = read_pack_config(config);
  EXPECT_EQ(c.size_distribution.kind, "file");
  EXPECT_EQ(c.diameters, (std::vector<double>{1e-3, 2e-3}));
  EXPECT_THAT(error_of(PERIODIC + "distribution = \"file\"\n"),
              HasSubstr("particles.distribution = \"file\" needs particles.diameters_file"));
  EXPECT_THAT(error_of([&] { read_pack_config(config, {"particles.distribution=binary"}); }),
              HasSubstr("particles.diameters_file does not apply to particles.distribution = "
                        "\"binary\""));
}

TEST(Config, CountBeyondThePhysicalMemoryIsRefused) {
  // 4e9 spheres at 400 bytes each: about 1.5 TiB.
  const std::string e = error_of(BASE, {"particles.count=4000000000"});
  EXPECT_THAT(e, HasSubstr("config --set 'particles.count=4000000000': particles.count = "
                           "4000000000 needs about 1.49e+03 GiB; this machine has "));
  EXPECT_THAT(e, HasSubstr(" GiB"));
  // 0.6 V / v = 9e8 spheres of 40 micrometres in the cylinder: about 335 GiB.
  EXPECT_THAT(error_of(CYLINDER_BY_FRACTION, {"particles.diameter=4e-5"}),
              HasSubstr("line 7: particles.packing_fraction = 0.6 gives particles.count = "
                        "900000000, which needs about 335 GiB; this machine has"));
}

}  // namespace
}  // namespace pebblepack::io
