// Tests of the sieve table reader (io/sieve_table.h): header columns, percentages, comments,
// and a line-numbered error for every rule.

#include "pebblepack/io/config/sieve_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "temp_dir.h"

namespace pebblepack::io {
namespace {

using ::testing::HasSubstr;

SieveTable read(const std::string& text) {
  std::istringstream in(text);
  return read_sieve_table(in, "s.csv");
}

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception for:\n" << text;
  return "";
}

TEST(SieveTable, ReadsFractionsWithCommentsAndExtraColumns) {
  const SieveTable t = read(
      "# Li4SiO4, illustrative\n\nsieve,diameter,fraction_passing\n"
      "A,0.25e-3,0\nB,0.355e-3,0.1  # a comment\nC,0.5e-3,0.6\nD,0.63e-3,1\n");
  EXPECT_EQ(t.diameters, (std::vector<double>{0.25e-3, 0.355e-3, 0.5e-3, 0.63e-3}));
  EXPECT_EQ(t.fraction_passing, (std::vector<double>{0.0, 0.1, 0.6, 1.0}));
}

TEST(SieveTable, ReadsPercentages) {
  const SieveTable t = read("percent_passing, diameter\n0, 1.0\n25, 2.0\n100, 3.0\n");
  EXPECT_EQ(t.diameters, (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(t.fraction_passing, (std::vector<double>{0.0, 0.25, 1.0}));
}

TEST(SieveTable, EndsWithinToleranceAreSetExactly) {
  const SieveTable t = read("diameter,fraction_passing\n1,1e-12\n2,0.9999999999\n");
  EXPECT_EQ(t.fraction_passing, (std::vector<double>{0.0, 1.0}));
}

TEST(SieveTable, EveryRuleNamesTheLine) {
  const std::string h = "diameter,fraction_passing\n";
  EXPECT_THAT(error_of("d,f\n1,0\n"),
              HasSubstr("sieve table 's.csv' line 1: header must name a 'diameter' column and a "
                        "'fraction_passing' (or 'percent_passing') column (columns: d, f)"));
  EXPECT_THAT(error_of("diameter,fraction_passing,percent_passing\n"),
              HasSubstr("line 1: header names both"));
  EXPECT_THAT(error_of(h + "1,0\n2\n"),
              HasSubstr("line 3: expected 2 comma-separated fields, found 1"));
  EXPECT_THAT(error_of(h + "1,0\nx,1\n"), HasSubstr("line 3: diameter is not a number ('x')"));
  EXPECT_THAT(error_of(h + "1,0\n2,y\n"),
              HasSubstr("line 3: fraction_passing is not a number ('y')"));
  EXPECT_THAT(error_of(h + "-1,0\n2,1\n"),
              HasSubstr("line 2: diameter must be a finite number > 0 (got -1)"));
  EXPECT_THAT(error_of(h + "1,0\n3,0.5\n2,1\n"),
              HasSubstr("line 4: diameters must increase strictly (got 2 after 3)"));
  EXPECT_THAT(error_of(h + "1,0\n2,0.6\n3,0.5\n4,1\n"),
              HasSubstr("line 4: fraction_passing must not decrease (got 0.5 after 0.6)"));
  EXPECT_THAT(error_of(h + "1,0\n2,50\n"),
              HasSubstr("line 3: fraction_passing must lie in [0, 1] (got 50)"));
  EXPECT_THAT(error_of("diameter,percent_passing\n1,0\n2,150\n"),
              HasSubstr("line 3: percent_passing must lie in [0, 100] (got 150)"));
  EXPECT_THAT(error_of(h + "1,0.1\n2,1\n"),
              HasSubstr("line 2: fraction_passing must be 0 at the first (smallest) diameter "
                        "(got 0.1)"));
  EXPECT_THAT(error_of(h + "1,0\n2,0.5\n\n# end\n"),
              HasSubstr("line 3: fraction_passing must reach 1 at the last (largest) diameter "
                        "(got 0.5)"));
  EXPECT_THAT(error_of("diameter,percent_passing\n1,0\n2,99\n"),
              HasSubstr("percent_passing must reach 100 at the last (largest) diameter (got 99)"));
  EXPECT_THAT(error_of(h + "1,0\n"),
              HasSubstr("sieve table 's.csv': needs at least 2 rows (got 1)"));
  EXPECT_THAT(error_of("# nothing\n"), HasSubstr("sieve table 's.csv': empty"));
}

TEST(SieveTable, ReadsAFileAndReportsAMissingOne) {
  test::TempDir dir;
  const auto file = dir.write("s.csv", "diameter,fraction_passing\n1,0\n2,1\n");
  EXPECT_EQ(read_sieve_table(file).diameters, (std::vector<double>{1.0, 2.0}));
  try {
    read_sieve_table(dir / "none.csv");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("sieve table '" + (dir / "none.csv").string() +
                                    "': cannot open (No such file or directory)"));
  }
}

}  // namespace
}  // namespace pebblepack::io
