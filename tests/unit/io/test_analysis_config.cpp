// The [analysis] section of a config and the config `pebblepack analyze` reads.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>

#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/io/config/config.h"
#include "config_errors.h"
#include "temp_dir.h"

namespace pebblepack::io {
namespace {

using ::testing::HasSubstr;

const std::string& PACK = test::MINIMAL_PACK;
using test::error_of;


AnalysisConfig analysis_of(const std::string& section) {
  return parse_pack_config(PACK + "[analysis]\n" + section, "a.toml").analysis;
}

TEST(AnalysisConfig, DefaultsAreThePapersCriteria) {
  const AnalysisConfig a = parse_pack_config(PACK, "a.toml").analysis;
  EXPECT_TRUE(a.enabled);
  EXPECT_TRUE(a.figures);
  EXPECT_EQ(a.parameters.coordination.contact_shell, 0.025);
  EXPECT_EQ(a.parameters.profiles.bin_width, 0.0);  // mean diameter / 20
  EXPECT_EQ(a.parameters.bond_order.rule, analysis::NeighbourRule::cutoff);
  EXPECT_EQ(a.parameters.bond_order.cutoff, 1.2);
  EXPECT_TRUE(a.parameters.voronoi);
  EXPECT_TRUE(a.parameters.section_heights.empty());
}

TEST(AnalysisConfig, ReadsEveryKey) {
  const AnalysisConfig a = analysis_of(R"(enabled = false
figures = false
bin_width = 1e-4
contact_shell = 0.05
interior_wall_distance = 2
pair_correlation_max_distance = 4
pair_correlation_bin_width = 0.02
bond_order_neighbours = "nearest"
bond_order_cutoff = 1.3
bond_order_nearest = 12
voronoi = false
section_heights = [1e-3, 2e-3]
q6_bin_width = 0.02
local_packing_fraction_bin_width = 0.005
)");
  const analysis::AnalysisParameters& p = a.parameters;
  EXPECT_FALSE(a.enabled);
  EXPECT_FALSE(a.figures);
  EXPECT_EQ(p.profiles.bin_width, 1e-4);
  EXPECT_EQ(p.coordination.contact_shell, 0.05);
  // One key sets the interior criterion of every analysis that has one.
  EXPECT_EQ(p.coordination.interior_wall_distance, 2.0);
  EXPECT_EQ(p.pair_correlation.interior_wall_distance, 2.0);
  EXPECT_EQ(p.bond_order.interior_wall_distance, 2.0);
  EXPECT_EQ(p.pair_correlation.max_distance, 4.0);
  EXPECT_EQ(p.pair_correlation.bin_width, 0.02);
  EXPECT_EQ(p.bond_order.rule, analysis::NeighbourRule::nearest);
  EXPECT_EQ(p.bond_order.cutoff, 1.3);
  EXPECT_EQ(p.bond_order.nearest, 12u);
  EXPECT_FALSE(p.voronoi);
  EXPECT_EQ(p.section_heights, (std::vector<double>{1e-3, 2e-3}));
  EXPECT_EQ(p.q6_bin_width, 0.02);
  EXPECT_EQ(p.local_packing_fraction_bin_width, 0.005);
}

TEST(AnalysisConfig, BadValuesNameTheKeyTheRuleAndTheValue) {
  EXPECT_THAT(error_of([] { analysis_of("contact_shell = -0.1\n"); }),
              HasSubstr("a.toml' line 8: analysis.contact_shell must be a number >= 0 (got -0.1)"));
  EXPECT_THAT(error_of([] { analysis_of("bin_width = \"fine\"\n"); }),
              HasSubstr("analysis.bin_width must be"));
  EXPECT_THAT(error_of([] { analysis_of("bond_order_neighbours = \"voronoi\"\n"); }),
              HasSubstr("analysis.bond_order_neighbours must be \"cutoff\" or \"nearest\" (got "
                        "\"voronoi\")"));
  EXPECT_THAT(error_of([] { analysis_of("bond_order_nearest = 0\n"); }),
              HasSubstr("analysis.bond_order_nearest must be an integer in [1, 64] (got 0)"));
  EXPECT_THAT(error_of([] { analysis_of("figures = 1\n"); }),
              HasSubstr("analysis.figures must be true or false (got 1"));
  EXPECT_THAT(error_of([] { analysis_of("section_heights = []\n"); }),
              HasSubstr("analysis.section_heights must be a non-empty array of numbers"));
  EXPECT_THAT(error_of([] {
                analysis_of("pair_correlation_max_distance = 1\npair_correlation_bin_width = 2\n");
              }),
              HasSubstr("analysis.pair_correlation_bin_width must be a number > 0 below the "
                        "maximum distance (got 2)"));
  EXPECT_THAT(error_of([] { analysis_of("q6_bin_width = 0\n"); }),
              HasSubstr("analysis.q6_bin_width must be a number in (0, 1] (got 0)"));
}

TEST(AnalysisConfig, UnknownKeysGetASuggestion) {
  EXPECT_THAT(error_of([] { analysis_of("contact_shel = 0.1\n"); }),
              HasSubstr("unknown key 'analysis.contact_shel' (did you mean "
                        "'analysis.contact_shell'?)"));
}

TEST(AnalyzeConfig, NeedsOnlyTheContainer) {
  test::TempDir dir;
  const auto file = dir.write("c.toml", R"([container]
shape = "cylinder"
radius = 0.02
height = 0.04

[analysis]
contact_shell = 0.05
)");
  const AnalyzeConfig c = read_analyze_config(file, {"analysis.voronoi=false"});
  ASSERT_NE(dynamic_cast<const geometry::Cylinder*>(c.container.container.get()), nullptr);
  EXPECT_EQ(c.analysis.parameters.coordination.contact_shell, 0.05);
  EXPECT_FALSE(c.analysis.parameters.voronoi);
  EXPECT_EQ(c.overrides, (std::vector<std::string>{"analysis.voronoi=false"}));
}

TEST(AnalyzeConfig, StillChecksEveryKeyName) {
  test::TempDir dir;
  const auto file = dir.write("c.toml", "[container]\nshape = \"sphere\"\nradius = 1\n"
                                        "[particles]\ndiamter = 1\n");
  EXPECT_THAT(error_of([&] { read_analyze_config(file); }),
              HasSubstr("unknown key 'particles.diamter' (did you mean 'particles.diameter'?)"));
  EXPECT_THAT(error_of([&] { read_analyze_config(dir / "missing.toml"); }),
              HasSubstr("missing.toml': cannot open"));
}

}  // namespace
}  // namespace pebblepack::io
