#include "pebblepack/io/config/diameters_file.h"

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

std::vector<double> read(const std::string& text) {
  std::istringstream in(text);
  return read_diameters(in, "d.txt");
}

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument thrown for: " << text;
  return "";
}

TEST(DiametersFile, OnePerLineWithBlankLinesAndComments) {
  EXPECT_EQ(read("# sizes in metres\n\n1.0e-3\n  2.5e-3  # a big one\r\n+3e-3\n\n"),
            (std::vector<double>{1e-3, 2.5e-3, 3e-3}));
}

TEST(DiametersFile, CsvWithDiameterColumnAndExtraColumns) {
  EXPECT_EQ(read("id,diameter,material\n1,1.0e-3,Be\n2, 2.0e-3 ,Li4SiO4\n"),
            (std::vector<double>{1e-3, 2e-3}));
  EXPECT_EQ(read("diameter\n1.5\n2.5\n"), (std::vector<double>{1.5, 2.5}));
}

TEST(DiametersFile, CsvWithRadiusColumnGivesTwiceTheRadius) {
  EXPECT_EQ(read("id,x,y,z,r\n1,0,0,0,0.5e-3\n2,1,1,1,1.25e-3\n"),
            (std::vector<double>{1e-3, 2.5e-3}));
  EXPECT_EQ(read("r\n0.5\n"), std::vector<double>{1.0});
}

TEST(DiametersFile, DiameterColumnIsPreferredOverR) {
  EXPECT_EQ(read("r,diameter\n1,5\n"), std::vector<double>{5.0});
}

TEST(DiametersFile, HeaderWithoutSizeColumnIsAnError) {
  EXPECT_EQ(error_of("id,size\n1,2\n"),
            "diameters file 'd.txt' line 1: header has no 'diameter' or 'r' column (columns: id, "
            "size)");
}

TEST(DiametersFile, BadNumberNamesLineAndText) {
  EXPECT_EQ(error_of("1.0\n2.0\nabc\n"), "diameters file 'd.txt' line 3: not a number ('abc')");
  EXPECT_EQ(error_of("# c\n\n1.0 2.0\n"),
            "diameters file 'd.txt' line 3: not a number ('1.0 2.0')");
  EXPECT_EQ(error_of("diameter\n1e-3\n1e-3x\n"),
            "diameters file 'd.txt' line 3: not a number ('1e-3x')");
}

TEST(DiametersFile, NonPositiveOrNonFiniteIsAnError) {
  EXPECT_EQ(error_of("1.0\n-2.0\n"),
            "diameters file 'd.txt' line 2: diameter must be a finite number > 0 (got -2.0)");
  EXPECT_THAT(error_of("0\n"), HasSubstr("line 1: diameter must be a finite number > 0 (got 0)"));
  EXPECT_THAT(error_of("inf\n"), HasSubstr("(got inf)"));
  EXPECT_THAT(error_of("r\n-1\n"), HasSubstr("line 2: r must be a finite number > 0 (got -1)"));
}

TEST(DiametersFile, WrongFieldCountIsAnError) {
  EXPECT_EQ(error_of("id,diameter\n1,2\n3\n"),
            "diameters file 'd.txt' line 3: expected 2 comma-separated fields, found 1");
}

TEST(DiametersFile, EmptyFileIsAnError) {
  EXPECT_EQ(error_of(""), "diameters file 'd.txt': no diameters found");
  EXPECT_EQ(error_of("# nothing\n\n"), "diameters file 'd.txt': no diameters found");
  EXPECT_EQ(error_of("diameter\n"), "diameters file 'd.txt': no diameters found");
}

TEST(DiametersFile, ReadsFromDiskAndReportsMissingFiles) {
  test::TempDir dir;
  const auto file = dir.write("d.txt", "1\n2\n");
  EXPECT_EQ(read_diameters_file(file), (std::vector<double>{1.0, 2.0}));
  try {
    read_diameters_file(dir / "none.txt");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "diameters file '" + (dir / "none.txt").string() +
                                         "': cannot open (No such file or directory)");
  }
}

TEST(DiametersFile, ReadsNumbersExactly) {
  EXPECT_EQ(read("0.10000000000000001\n"), std::vector<double>{0.1});
}

}  // namespace
}  // namespace pebblepack::io
