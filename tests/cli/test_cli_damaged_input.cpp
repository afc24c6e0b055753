// Damaged input files, as they come from CAD exports, other programs and interrupted copies:
// for every file the command line reads (the TOML config, an STL mesh, a diameters file, a
// sieve table, a packing CSV, 'x y z r' text, summary.json, a checkpoint) an empty file, a
// truncated one, 4 KiB of binary garbage and an enormous header each give exactly one line
// `error: ...` naming the file, exit code 2, and nothing written, within a time limit (no hang).

#include <algorithm>
#include <ostream>
#include <cstdint>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pebblepack/core/random.h"
#include "sandbox.h"

namespace {

using namespace pebblepack::test;
using ::testing::HasSubstr;
using ::testing::StartsWith;

/// A unit cube as ASCII STL (12 outward triangles).
std::string cube_stl() {
  const double v[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                          {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int faces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                            {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
  std::string s = "solid cube\n";
  for (const auto& f : faces) {
    s += "facet normal 0 0 0\nouter loop\n";
    for (const int k : f) {
      s += "vertex " + std::to_string(v[k][0]) + " " + std::to_string(v[k][1]) + " " +
           std::to_string(v[k][2]) + "\n";
    }
    s += "endloop\nendfacet\n";
  }
  return s + "endsolid cube\n";
}

std::string garbage(std::uint64_t seed) {
  pebblepack::core::RandomEngine random = pebblepack::core::make_random_engine(seed);
  std::string s(4096, '\0');
  for (char& c : s) c = static_cast<char>(random() & 0xffu);
  return s;
}

std::string le32(std::uint32_t v) {
  std::string s;
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
  return s;
}

const std::string PERIODIC = R"([container]
shape = "periodic_box"

[particles]
count = 200
diameter = 1.0e-3

[jodrey_tory]
contraction_rate = 1e-2
seed = 3
)";

const std::string CYLINDER = R"([container]
shape = "cylinder"
radius = 0.006
height = 0.01
)";

/// One damaged file and how the command line meets it.
struct Damage {
  std::string name;     ///< test name
  std::string file;     ///< the damaged file's name
  std::string content;  ///< its content
  std::string config;   ///< cfg.toml (if the damaged file is not the config itself)
  std::vector<std::string> args;
  std::vector<std::pair<std::string, std::string>> extra;  ///< other files needed
};

/// gtest names a case by its name, not its bytes.
void PrintTo(const Damage& d, std::ostream* out) { *out << d.name; }

std::vector<Damage> damages() {
  const std::vector<std::string> pack = {"pack", "cfg.toml", "-o", "out"};
  const std::string mesh = "[container]\nshape = \"mesh\"\nfile = \"bed.stl\"\n\n[particles]\n"
                           "count = 50\ndiameter = 0.05\n";
  const std::string diameters = "[container]\nshape = \"periodic_box\"\n\n[particles]\n"
                                "diameters_file = \"d.txt\"\n";
  const std::string sieve = "[container]\nshape = \"periodic_box\"\n\n[particles]\n"
                            "count = 100\ndistribution = \"sieve\"\nsieve_file = \"s.csv\"\n";
  const std::vector<std::string> analyze = {"analyze", "p.csv", "-c", "cfg.toml", "-o", "out"};
  const std::vector<std::string> convert = {"convert", "p.csv", "--to", "vtk", "-c", "cfg.toml",
                                            "-o", "out.vtp"};
  const std::vector<std::string> yade = {"convert", "p.xyzr", "--to", "csv", "-o", "out.csv"};
  const std::string packing = "id,x,y,z,r\n1,0,0,0.002,0.0005\n2,0.002,0,0.004,0.0005\n";
  const std::string enormous_row(8 << 20, 'x');  // one 8 MiB header field
  std::vector<Damage> d;
  auto all = [&](const std::string& kind, const std::string& file, const std::string& config,
                 const std::vector<std::string>& args, const std::string& truncated,
                 const std::string& enormous,
                 std::vector<std::pair<std::string, std::string>> extra = {}) {
    d.push_back({kind + "Empty", file, "", config, args, extra});
    d.push_back({kind + "Truncated", file, truncated, config, args, extra});
    d.push_back({kind + "Garbage", file, garbage(d.size()), config, args, extra});
    d.push_back({kind + "EnormousHeader", file, enormous, config, args, extra});
  };
  // The config itself ("" config: the damaged file is cfg.toml).
  all("Config", "cfg.toml", "", pack, PERIODIC.substr(0, PERIODIC.find("periodic_box") + 4),
      "[" + enormous_row + "\n");
  const std::string stl = cube_stl();
  all("AsciiStl", "bed.stl", mesh, pack, stl.substr(0, stl.size() / 2),
      "solid " + enormous_row + "\n");
  all("BinaryStl", "bed.stl", mesh, pack, std::string(80, 'b') + le32(12) + std::string(100, '\0'),
      std::string(80, 'b') + le32(0xffffffffu) + std::string(50 * 3, '\0'));
  all("DiametersFile", "d.txt", diameters, pack, "1.0e-3\n1.0e-3\n1.0e-", enormous_row + "\n1e-3\n");
  all("SieveTable", "s.csv", sieve, pack, "diameter,fraction_passing\n0.25e-3,0\n0.4e-3,0.",
      enormous_row + ",fraction_passing\n0.25e-3,0\n0.6e-3,1\n");
  all("PackingCsvAnalyze", "p.csv", CYLINDER, analyze, packing.substr(0, packing.size() - 8),
      enormous_row + ",y,z,r\n1,0,0,0.002,0.0005\n");  // no x column
  all("PackingCsvConvert", "p.csv", CYLINDER, convert, packing.substr(0, packing.size() - 8),
      enormous_row + ",y,z,r\n1,0,0,0.002,0.0005\n");
  all("XyzrText", "p.xyzr", "", yade, "0 0 0.002 0.0005\n0.002 0 0.00", enormous_row + "\n");
  // summary.json beside a packing in a periodic box: analyze takes the box edges from it.
  all("SummaryJson", "summary.json", PERIODIC, analyze,
      "{\"N\": 2, \"box_edges\": [0.01, 0.01", "{\"box_edges\": [" + enormous_row + "]}",
      {{"p.csv", packing}});
  // A checkpoint to resume from.
  std::string checkpoint_header = "pebblepack checkpoint\n" + le32(1);
  all("Checkpoint", "out/checkpoint.bin", PERIODIC,
      {"pack", "cfg.toml", "-o", "out", "--resume", "out"}, checkpoint_header + "\x10\x00",
      checkpoint_header + le32(0xffffffffu) + le32(0x7fffffffu) + "abc");
  // The yade case reads no config: drop the empty name.
  for (Damage& x : d) {
    if (x.file == "p.xyzr") x.config.clear();
  }
  return d;
}

class CliDamagedInput : public ::testing::TestWithParam<Damage> {};

TEST_P(CliDamagedInput, IsOneClearErrorExitTwoNothingWritten) {
  const Damage& d = GetParam();
  Sandbox box;
  if (d.file.find('/') != std::string::npos) fs::create_directories(box.work() / "out");
  box.write(d.file, d.content);
  if (!d.config.empty()) box.write("cfg.toml", d.config);
  for (const auto& [name, content] : d.extra) box.write(name, content);
  const std::vector<std::string> before = box.contents();
  // `timeout` ends a run that hangs (exit 124), which then fails the test.
  box.set_environment("timeout 120");
  const RunResult r = box.run(d.args);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, StartsWith("error: "));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const std::string base = fs::path(d.file).filename().string();
  EXPECT_THAT(r.err, HasSubstr(base)) << "the message names the file";
  EXPECT_LT(r.err.size(), 2000u) << "the message quotes no megabytes of input";
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(box.contents(), before) << "files were left behind";
}

INSTANTIATE_TEST_SUITE_P(Cli, CliDamagedInput, ::testing::ValuesIn(damages()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
