#include "pebblepack/io/formats/packing_csv.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "temp_dir.h"

namespace pebblepack::io {
namespace {

using ::testing::HasSubstr;

packing::Packing awkward_packing() {
  packing::Packing p;
  p.centres = {{0.1, 1.0 / 3.0, 2.0 / 3.0},
               {1e-300, 5e-324, 1.7976931348623157e308},
               {-0.0, 0.0, 12345.678901234567},
               {std::nextafter(1.0, 2.0), 0.30000000000000004, 1e-17}};
  p.radii = {0.5e-3, std::nextafter(0.5e-3, 1.0), 1.0 / 7.0, 2.2250738585072014e-308};
  return p;
}

std::string to_csv(const packing::Packing& p) {
  std::ostringstream out;
  write_packing_csv(out, p);
  return out.str();
}

PackingCsv from_csv(const std::string& text) {
  std::istringstream in(text);
  return read_packing_csv(in, "p.csv");
}

std::string error_of(const std::string& text) {
  try {
    from_csv(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument thrown";
  return "";
}

TEST(PackingCsv, WritesHeaderIdsFromOneAndSeventeenDigits) {
  packing::Packing p;
  p.centres = {{0.1, 0.5, 1.0}, {2.0, 1e-5, 0.25}};
  p.radii = {0.001, 0.002};
  EXPECT_EQ(to_csv(p),
            "id,x,y,z,r\n"
            "1,0.10000000000000001,0.5,1,0.001\n"
            "2,2,1.0000000000000001e-05,0.25,0.002\n");
}

TEST(PackingCsv, RoundTripIsExact) {
  const packing::Packing p = awkward_packing();
  const PackingCsv back = from_csv(to_csv(p));
  ASSERT_EQ(back.centres.size(), p.centres.size());
  for (std::size_t i = 0; i < p.centres.size(); ++i) {
    EXPECT_EQ(back.ids[i], static_cast<std::int64_t>(i + 1));
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_EQ(back.centres[i][axis], p.centres[i][axis]) << i << " " << axis;
      EXPECT_EQ(std::signbit(back.centres[i][axis]), std::signbit(p.centres[i][axis]));
    }
    EXPECT_EQ(back.radii[i], p.radii[i]) << i;
  }
}

TEST(PackingCsv, SameInputGivesIdenticalBytes) {
  EXPECT_EQ(to_csv(awkward_packing()), to_csv(awkward_packing()));
}

TEST(PackingCsv, ReaderFindsColumnsByName) {
  const PackingCsv p = from_csv("type, r ,z,y,x,id,extra\n7,0.5,3,2,1,10,q\n\n8,0.25,6,5,4,11,w\n");
  ASSERT_EQ(p.centres.size(), 2u);
  EXPECT_EQ(p.ids, (std::vector<std::int64_t>{10, 11}));
  EXPECT_EQ(p.centres[0].x, 1.0);
  EXPECT_EQ(p.centres[0].y, 2.0);
  EXPECT_EQ(p.centres[0].z, 3.0);
  EXPECT_EQ(p.radii, (std::vector<double>{0.5, 0.25}));
}

TEST(PackingCsv, ReaderAcceptsDiameterAndMissingIds) {
  const PackingCsv p = from_csv("x,y,z,diameter\n0,0,0,2\n1,1,1,3\n");
  EXPECT_EQ(p.ids, (std::vector<std::int64_t>{1, 2}));
  EXPECT_EQ(p.radii, (std::vector<double>{1.0, 1.5}));
}

TEST(PackingCsv, ReaderErrors) {
  EXPECT_EQ(error_of(""), "packing file 'p.csv': empty (no header line)");
  EXPECT_EQ(error_of("id,x,z,r\n"),
            "packing file 'p.csv' line 1: no 'y' column in the header 'id,x,z,r'");
  EXPECT_THAT(error_of("id,x,y,z\n"), HasSubstr("line 1: no 'r' (or 'diameter') column"));
  EXPECT_EQ(error_of("id,x,y,z,r\n1,0,0,0,1\n2,0,zero,0,1\n"),
            "packing file 'p.csv' line 3: column 'y': not a number ('zero')");
  EXPECT_EQ(error_of("id,x,y,z,r\n1,0,0,0\n"),
            "packing file 'p.csv' line 2: expected 5 fields, found 4");
  EXPECT_EQ(error_of("id,x,y,z,r\n1.5,0,0,0,1\n"),
            "packing file 'p.csv' line 2: column 'id': not an integer ('1.5')");
}

TEST(PackingCsv, WritesAFileAtomically) {
  test::TempDir dir;
  const packing::Packing p = awkward_packing();
  write_packing_csv(dir / "packing.csv", p);
  EXPECT_EQ(test::read_text(dir / "packing.csv"), to_csv(p));
  EXPECT_EQ(read_packing_csv(dir / "packing.csv").radii, p.radii);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1u);
}

TEST(PackingCsv, MismatchedPackingIsRejected) {
  packing::Packing p;
  p.centres = {{0, 0, 0}};
  EXPECT_THROW(to_csv(p), std::invalid_argument);
}

}  // namespace
}  // namespace pebblepack::io
