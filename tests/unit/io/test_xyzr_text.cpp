// Plain `x y z r` text (Yade): writer, reader, round trip through our CSV, format detection.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "pebblepack/io/formats/packing_csv.h"
#include "pebblepack/io/formats/xyzr_text.h"
#include "pebblepack/packing/packing.h"
#include "temp_dir.h"

namespace pebblepack::io {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

packing::Packing sample() {
  packing::Packing p;
  p.centres = {{0.1, 1.0 / 3.0, -2.5e-7}, {1e-300, 12345.678901234567, 0.0}, {-0.7, 0.2, 0.3}};
  p.radii = {0.05, 1.0 / 7.0, 2.2250738585072014e-308};
  return p;
}

TEST(XyzrText, CsvToXyzrAndBackIsExact) {
  std::ostringstream csv;
  write_packing_csv(csv, sample());
  std::istringstream csv_in(csv.str());
  const PackingCsv from_csv = read_packing_csv(csv_in, "p.csv");
  std::ostringstream text;
  write_xyzr_text(text, from_csv);
  EXPECT_EQ(text.str().substr(0, 10), "# x y z r\n");
  std::istringstream text_in(text.str());
  const PackingCsv back = read_xyzr_text(text_in, "p.xyzr");
  ASSERT_EQ(back.radii.size(), 3u);
  const packing::Packing p = sample();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.ids[i], static_cast<std::int64_t>(i) + 1);
    EXPECT_EQ(back.centres[i], p.centres[i]) << i;
    EXPECT_EQ(back.radii[i], p.radii[i]) << i;
  }
}

TEST(XyzrText, ReaderTakesBlanksCommasAndComments) {
  std::istringstream in("# from elsewhere\n\n1 2 3 0.5\n  4\t5 6   0.25 # a comment\n7,8,9,1\n");
  const PackingCsv p = read_xyzr_text(in, "x.txt");
  ASSERT_EQ(p.radii.size(), 3u);
  EXPECT_EQ(p.centres[1], (core::Vec3{4, 5, 6}));
  EXPECT_EQ(p.radii[1], 0.25);
  EXPECT_EQ(p.centres[2], (core::Vec3{7, 8, 9}));
}

TEST(XyzrText, ReaderErrorsNameSourceLineAndProblem) {
  const auto read = [](const std::string& text) {
    return error_of([&] {
      std::istringstream in(text);
      read_xyzr_text(in, "x.txt");
    });
  };
  EXPECT_THAT(read("1 2 3 0.5\n1 2 3\n"),
              HasSubstr("packing file 'x.txt' line 2: expected 4 numbers x y z r (got 3 fields"));
  EXPECT_THAT(read("1 2 z 0.5\n"), HasSubstr("line 1: 'z' is not a finite number"));
  EXPECT_THAT(read("1 2 3 inf\n"), HasSubstr("'inf' is not a finite number"));
  EXPECT_THAT(read("1 2 3 0\n"), HasSubstr("line 1: radius must be > 0 (got 0)"));
  EXPECT_THAT(read("# nothing\n"), HasSubstr("packing file 'x.txt': no spheres"));
}

TEST(PackingFile, ToldApartByTheFirstLine) {
  test::TempDir dir;
  const auto csv = dir.write("a.csv", "id,x,y,z,r\n7,1,2,3,0.5\n");
  const auto text = dir.write("b.txt", "# x y z r\n1 2 3 0.5\n4 5 6 0.5\n");
  const PackingCsv a = read_packing_file(csv);
  ASSERT_EQ(a.ids.size(), 1u);
  EXPECT_EQ(a.ids[0], 7);
  const PackingCsv b = read_packing_file(text);
  ASSERT_EQ(b.radii.size(), 2u);
  EXPECT_EQ(b.centres[1], (core::Vec3{4, 5, 6}));
  EXPECT_THAT(error_of([&] { read_packing_file(dir / "missing.csv"); }),
              HasSubstr("packing file '"));
  const auto bad = dir.write("c.csv", "x,y,z\n1,2,3\n");
  EXPECT_THAT(error_of([&] { read_packing_file(bad); }), HasSubstr("no 'r' (or 'diameter') column"));
}

}  // namespace
}  // namespace pebblepack::io
