#include "pebblepack/io/summary_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "temp_dir.h"

namespace pebblepack::io {
namespace {

using ::testing::HasSubstr;

const char* const PYTHON = "/usr/bin/python3";

PackConfig binary_config() {
  PackConfig c = parse_pack_config(R"([container]
shape = "periodic_box"
[particles]
count = 100
distribution = "binary"
diameters = [3e-3, 1e-3]
volume_fractions = [0.7, 0.3]
[jodrey_tory]
contraction_rate = 1e-2
move_exponent = 2
seed = 42
)",
                                   "dir/with \"quotes\"\\and\ttab.toml", {"jodrey_tory.seed=42"});
  return c;
}

packing::Packing fake_packing() {
  packing::Packing p;
  p.centres.assign(100, {0.5, 0.5, 0.5});
  p.radii.assign(100, 1e-3);
  p.box_edges = {0.0123, 0.0123, 0.0123};
  p.container_volume = 0.0123 * 0.0123 * 0.0123;
  p.iterations = 123456789012ULL;
  p.packing_fraction = 0.6354;
  p.initial_nominal_packing_fraction = 1.0;
  p.inner_radius_scale = 0.0621;
  p.outer_radius_scale = 0.06210001;
  p.length_scale = 0.0123;
  p.max_relative_overlap = 1e-12;
  return p;
}

std::string summary_text(const PackConfig& c, const packing::Packing& p) {
  std::ostringstream out;
  write_summary_json(out, c, p, 1.25);
  return out.str();
}

/// Runs the Python statements `check` (with `d` the loaded JSON of `file`); false if they fail.
bool python_check(const std::filesystem::path& file, const std::string& check) {
  const auto script = file.parent_path() / "check.py";
  std::ofstream(script) << "import json, sys\n"
                        << "d = json.load(open(sys.argv[1], encoding='utf-8'))\n"
                        << check << "\n";
  const std::string command =
      std::string(PYTHON) + " '" + script.string() + "' '" + file.string() + "'";
  return std::system(command.c_str()) == 0;
}

TEST(JsonString, EscapesQuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(json_string("plain"), "\"plain\"");
  EXPECT_EQ(json_string("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(json_string("l1\nl2\tx\r"), "\"l1\\nl2\\tx\\r\"");
  EXPECT_EQ(json_string(std::string("\x01\x1f\x7f", 3)), "\"\\u0001\\u001f\\u007f\"");
  EXPECT_EQ(json_string(std::string("nul\0x", 5)), "\"nul\\u0000x\"");
}

TEST(JsonString, KeepsUtf8AndReplacesInvalidBytes) {
  EXPECT_EQ(json_string("φ_n ≈ 0.64 😀"), "\"φ_n ≈ 0.64 😀\"");
  EXPECT_EQ(json_string("a\xff"
                        "b"),
            "\"a\\ufffdb\"");
  EXPECT_EQ(json_string("\xc3"), "\"\\ufffd\"");                        // truncated sequence
  EXPECT_EQ(json_string("\xc0\xaf"), "\"\\ufffd\\ufffd\"");             // overlong '/'
  EXPECT_EQ(json_string("\xed\xa0\x80"), "\"\\ufffd\\ufffd\\ufffd\"");  // surrogate
}

TEST(SummaryJson, HoldsTheDesignedFields) {
  const std::string text = summary_text(binary_config(), fake_packing());
  EXPECT_THAT(text, HasSubstr("\"pebblepack_version\": \"" PEBBLEPACK_VERSION "\""));
  EXPECT_THAT(text, HasSubstr("\"N\": 100"));
  EXPECT_THAT(text, HasSubstr("\"iterations\": 123456789012"));
  EXPECT_THAT(text, HasSubstr("\"status\": \"converged\""));
  EXPECT_THAT(text, HasSubstr("\"packing_fraction\": 0.63539999999999996"));
  EXPECT_THAT(text, HasSubstr("\"kind\": \"binary\""));
  EXPECT_THAT(text, HasSubstr("\"seed\": 42"));
  EXPECT_THAT(text, HasSubstr("\"config_file\": \"dir/with \\\"quotes\\\"\\\\and\\ttab.toml\""));
  EXPECT_EQ(text.back(), '\n');
}

TEST(SummaryJson, IsIdenticalForIdenticalInput) {
  EXPECT_EQ(summary_text(binary_config(), fake_packing()),
            summary_text(binary_config(), fake_packing()));
}

TEST(SummaryJson, NonFiniteNumbersAreRefused) {
  packing::Packing p = fake_packing();
  p.packing_fraction = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(summary_text(binary_config(), p), std::domain_error);
  p = fake_packing();
  p.box_edges.y = std::numeric_limits<double>::infinity();
  EXPECT_THROW(summary_text(binary_config(), p), std::domain_error);
}

TEST(SummaryJson, IsValidJsonForPython) {
  if (!std::filesystem::exists(PYTHON)) GTEST_SKIP() << PYTHON << " not installed";
  test::TempDir dir;
  const auto file = dir / "summary.json";
  write_summary_json(file, binary_config(), fake_packing(), 1.25);
  EXPECT_TRUE(python_check(file, R"(
i = d['inputs']
s = i['size_distribution']
assert d['N'] == 100 and d['status'] == 'converged' and d['wall_seconds'] == 1.25
assert d['iterations'] == 123456789012 and d['box_edges'] == [0.0123] * 3
assert i['container'] == {'shape': 'periodic_box', 'box_edges': [0.0123] * 3}
assert s['kind'] == 'binary' and s['diameters'] == [3e-3, 1e-3] and s['count'] == 100
assert s['requested_volume_fractions'] == [0.7, 0.3] and sum(s['counts']) == 100
assert abs(sum(s['volume_fractions']) - 1) < 1e-12
assert i['contraction_rate'] == 1e-2 and i['move_exponent'] == 2 and i['seed'] == 42
assert i['overrides'] == ['jodrey_tory.seed=42']
assert i['config_file'] == 'dir/with "quotes"\\and\ttab.toml', i['config_file']
assert d['max_relative_overlap'] == 1e-12 and d['initial_nominal_packing_fraction'] == 1
assert d['pebblepack_version'] == ')" PEBBLEPACK_VERSION R"('
)"));
}

TEST(SummaryJson, FileDistributionIsValidJson) {
  if (!std::filesystem::exists(PYTHON)) GTEST_SKIP() << PYTHON << " not installed";
  test::TempDir dir;
  std::string lines;
  for (int i = 1; i <= 100; ++i) lines += std::to_string(1.0 + 0.01 * i) + "\n";
  dir.write("d \xce\xb1.txt", lines);
  const auto config = dir.write(
      "c.toml",
      "[container]\nshape = \"periodic_box\"\n[particles]\ndiameters_file = \"d \xce\xb1.txt\"\n");
  const PackConfig c = read_pack_config(config);
  const auto file = dir / "summary.json";
  write_summary_json(file, c, fake_packing(), 0.5);
  EXPECT_TRUE(python_check(file, R"(
s = d['inputs']['size_distribution']
assert s['kind'] == 'file' and s['file'].endswith('d \u03b1.txt'), s['file']
assert s['min_diameter'] == 1.01 and s['max_diameter'] == 2.0
assert 'diameters' not in s
)"));
}

}  // namespace
}  // namespace pebblepack::io
