// End-to-end tests of output.formats in `pebblepack pack` and of `pebblepack convert`.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "pebblepack/io/formats/packing_csv.h"
#include "pebblepack/io/formats/xyzr_text.h"
#include "sandbox.h"

namespace {

namespace fs = std::filesystem;
using pebblepack::test::read_text;
using pebblepack::test::RunResult;
using pebblepack::test::Sandbox;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string CYLINDER = R"([container]
shape = "cylinder"
radius = 6e-3
height = 8e-3

[particles]
count = 60
diameter = 2e-3

[jodrey_tory]
seed = 3
)";

const std::string PERIODIC = R"([container]
shape = "periodic_box"

[particles]
count = 50
diameter = 1e-3
)";

TEST(CliConvert, PackWritesTheFormatsOfOutputFormats) {
  Sandbox box;
  box.write("c.toml", CYLINDER + "[output]\nformats = [\"vtk\", \"liggghts\", \"yade\"]\n");
  const RunResult r = box.run({"pack", "c.toml"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(box.contents(),
              ElementsAre("c.toml", "out", "out/packing.csv", "out/packing.data",
                          "out/packing.liggghts", "out/packing.vtp", "out/packing.xyzr",
                          "out/packing_container.vtp", "out/summary.json"));
  EXPECT_THAT(r.out, HasSubstr("out/packing.liggghts"));
  EXPECT_THAT(read_text(box.work() / "out/packing.liggghts"), HasSubstr("read_data packing.data"));
  // The Yade text holds the same spheres as packing.csv, exactly.
  const auto csv = pebblepack::io::read_packing_csv(box.work() / "out/packing.csv");
  const auto text = pebblepack::io::read_packing_file(box.work() / "out/packing.xyzr");
  EXPECT_EQ(text.centres, csv.centres);
  EXPECT_EQ(text.radii, csv.radii);
}

TEST(CliConvert, UnknownFormatIsOneLineExitTwoNothingWritten) {
  Sandbox box;
  box.write("c.toml", CYLINDER + "[output]\nformats = [\"paraview\"]\n");
  const RunResult r = box.run({"pack", "c.toml"});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, StartsWith("error: config 'c.toml' line "));
  EXPECT_THAT(r.err, HasSubstr("unknown format \"paraview\""));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_THAT(box.contents(), ElementsAre("c.toml"));
}

TEST(CliConvert, ConvertsCsvToEachFormatAndBack) {
  Sandbox box;
  box.write("c.toml", CYLINDER);
  ASSERT_EQ(box.run({"pack", "c.toml", "-q"}).code, 0);
  const fs::path packing = "out/packing.csv";
  RunResult r = box.run({"convert", packing.string(), "--to", "yade", "-o", "p.txt"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("converted 60 spheres to yade"));
  // x y z r text back to CSV: the same spheres, exactly.
  r = box.run({"convert", "p.txt", "--to", "csv", "-o", "back.csv"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto original = pebblepack::io::read_packing_csv(box.work() / packing);
  const auto back = pebblepack::io::read_packing_csv(box.work() / "back.csv");
  EXPECT_EQ(back.centres, original.centres);
  EXPECT_EQ(back.radii, original.radii);
  // Default names beside the input.
  r = box.run({"convert", packing.string(), "--to", "liggghts", "--config", "c.toml"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(box.work() / "out/packing.liggghts"));
  EXPECT_TRUE(fs::exists(box.work() / "out/packing.data"));
  r = box.run({"convert", packing.string(), "--to", "vtk", "-c", "c.toml", "-o", "v/p.vtp"});
  EXPECT_EQ(r.code, 2);  // the folder v does not exist
  fs::create_directory(box.work() / "v");
  r = box.run({"convert", packing.string(), "--to", "vtk", "-c", "c.toml", "-o", "v/p.vtp", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(fs::exists(box.work() / "v/p_container.vtp"));
  EXPECT_THAT(read_text(box.work() / "v/p.vtp"), HasSubstr("NumberOfPoints=\"60\""));
}

TEST(CliConvert, PeriodicBoxTakesItsEdgesFromSummaryJson) {
  Sandbox box;
  box.write("p.toml", PERIODIC);
  ASSERT_EQ(box.run({"pack", "p.toml", "-q"}).code, 0);
  const RunResult r = box.run({"convert", "out/packing.csv", "--to", "lammps", "-c", "p.toml"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string data = read_text(box.work() / "out/packing.data");
  EXPECT_THAT(data, HasSubstr("\n0 "));  // xlo = 0 exactly
  EXPECT_THAT(data, HasSubstr("50 atoms\n1 atom types\n"));
  fs::remove(box.work() / "out/summary.json");
  const RunResult missing =
      box.run({"convert", "out/packing.csv", "--to", "vtk", "-c", "p.toml"});
  EXPECT_EQ(missing.code, 2);
  EXPECT_THAT(missing.err, HasSubstr("summary.json"));
  EXPECT_FALSE(fs::exists(box.work() / "out/packing.vtp"));
}

TEST(CliConvert, ErrorsAreOneLineExitTwoNothingWritten) {
  Sandbox box;
  box.write("c.toml", CYLINDER);
  box.write("p.csv", "id,x,y,z,r\n1,0,0,0.004,0.001\n");
  box.write("bad.txt", "1 2 3\n");
  const auto before = box.contents();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"convert", "p.csv", "--to", "vtp", "-c", "c.toml"}, "format: must be one of"},
      {{"convert", "p.csv", "--to", "lammps"}, "needs --config"},
      {{"convert", "missing.csv", "--to", "yade"}, "cannot open"},
      {{"convert", "bad.txt", "--to", "csv"}, "expected 4 numbers"},
      {{"convert", "p.csv", "--to", "csv"}, "is the input packing"},
      {{"convert", "p.csv"}, "--to is required"},
  };
  for (const auto& [args, message] : cases) {
    const RunResult r = box.run(args);
    EXPECT_EQ(r.code, 2) << message;
    EXPECT_THAT(r.err, StartsWith("error: ")) << message;
    EXPECT_THAT(r.err, HasSubstr(message));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(box.contents(), before) << message;
  }
}

}  // namespace
