// End-to-end tests of the `pebblepack` executable, each run in a fresh temporary directory.

#include <stdlib.h>
#include <sys/wait.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "pebblepack/io/packing_csv.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const char* const PYTHON = "/usr/bin/python3";

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string quote(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

/// What one run of the executable did.
struct RunResult {
  int code = -1;
  std::string out;
  std::string err;
};

/// A fresh folder `work/` to run the executable in; stdout and stderr go beside it, so that
/// `work/` holds only what the test and the executable put there.
class Sandbox {
 public:
  Sandbox() {
    std::string pattern = fs::temp_directory_path() / "pebblepack-cli-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    root_ = pattern;
    fs::create_directory(work());
  }
  ~Sandbox() {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  Sandbox(const Sandbox&) = delete;
  Sandbox& operator=(const Sandbox&) = delete;

  fs::path work() const { return root_ / "work"; }

  void write(const std::string& name, const std::string& content) const {
    std::ofstream(work() / name, std::ios::binary) << content;
  }

  RunResult run(const std::vector<std::string>& args) const {
    // Appended piece by piece: g++ 12 warns falsely (-Wrestrict) on "literal" + std::string&&.
    std::string command = "cd ";
    command += quote(work().string());
    command += " && env -u CI ";
    command += quote(PEBBLEPACK_CLI);
    for (const std::string& a : args) {
      command += ' ';
      command += quote(a);
    }
    command += " >";
    command += quote((root_ / "stdout").string());
    command += " 2>";
    command += quote((root_ / "stderr").string());
    command += " </dev/null";
    const int status = std::system(command.c_str());
    RunResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = read_text(root_ / "stdout");
    r.err = read_text(root_ / "stderr");
    return r;
  }

  /// Names of everything inside `work/`, recursively, relative and sorted.
  std::vector<std::string> contents() const {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(work())) {
      names.push_back(fs::relative(e.path(), work()).string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  fs::path root_;
};

const std::string SMALL = R"([container]
shape = "periodic_box"

[particles]
count = 300
diameter = 1.0e-3

[jodrey_tory]
contraction_rate = 1e-2
move_exponent = 1
seed = 1

[output]
directory = "out"
)";

std::size_t line_count(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

void expect_valid_output(const fs::path& dir, std::size_t n) {
  const fs::path csv = dir / "packing.csv";
  ASSERT_TRUE(fs::exists(csv));
  const std::string text = read_text(csv);
  EXPECT_THAT(text, StartsWith("id,x,y,z,r\n"));
  EXPECT_EQ(line_count(text), n + 1);
  const pebblepack::io::PackingCsv packing = pebblepack::io::read_packing_csv(csv);
  ASSERT_EQ(packing.ids.size(), n);
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(packing.ids[i], static_cast<std::int64_t>(i + 1));
  for (double r : packing.radii) EXPECT_GT(r, 0.0);

  const fs::path summary = dir / "summary.json";
  ASSERT_TRUE(fs::exists(summary));
  EXPECT_THAT(read_text(summary), HasSubstr("\"N\": " + std::to_string(n) + ","));
  if (fs::exists(PYTHON)) {
    const std::string command = std::string(PYTHON) +
                                " -c 'import json,sys; d=json.load(open(sys.argv[1])); "
                                "assert d[\"status\"] == \"converged\"' " +
                                quote(summary.string());
    EXPECT_EQ(std::system(command.c_str()), 0) << "summary.json is not valid JSON";
  }
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"packing.csv", "summary.json"}));
}

TEST(Cli, PackWritesPackingAndSummary) {
  Sandbox box;
  box.write("cfg.toml", SMALL);
  const RunResult r = box.run({"pack", "cfg.toml"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  expect_valid_output(box.work() / "out", 300);
  EXPECT_THAT(r.out, HasSubstr("packed 300 spheres"));
  EXPECT_THAT(r.out, HasSubstr("packing fraction"));
  EXPECT_THAT(r.out, HasSubstr("out/packing.csv"));
  EXPECT_THAT(r.out, HasSubstr("out/summary.json"));
}

TEST(Cli, QuietPrintsNothing) {
  Sandbox box;
  box.write("cfg.toml", SMALL);
  const RunResult r = box.run({"pack", "cfg.toml", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  expect_valid_output(box.work() / "out", 300);
}

TEST(Cli, SetOverridesConfigKeys) {
  Sandbox box;
  box.write("cfg.toml", SMALL);
  const RunResult r = box.run(
      {"pack", "cfg.toml", "--set", "particles.count=200", "--set", "jodrey_tory.seed=3", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  expect_valid_output(box.work() / "out", 200);
  const std::string summary = read_text(box.work() / "out" / "summary.json");
  EXPECT_THAT(summary, HasSubstr("\"seed\": 3\n"));
  EXPECT_THAT(summary, HasSubstr("\"jodrey_tory.seed=3\""));
}

TEST(Cli, SetBeforeThePositionalConfig) {
  Sandbox box;
  box.write("cfg.toml", SMALL);
  const RunResult r = box.run({"pack", "--set", "particles.count=100", "cfg.toml", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  expect_valid_output(box.work() / "out", 100);
}

TEST(Cli, OutputOptionChoosesTheDirectory) {
  Sandbox box;
  box.write("cfg.toml", SMALL);
  const RunResult r = box.run({"pack", "cfg.toml", "-o", "results/run1", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  expect_valid_output(box.work() / "results" / "run1", 300);
  EXPECT_FALSE(fs::exists(box.work() / "out"));
}

TEST(Cli, SameSeedGivesByteIdenticalPacking) {
  Sandbox box;
  box.write("cfg.toml", SMALL);
  ASSERT_EQ(box.run({"pack", "cfg.toml", "-o", "a", "-q"}).code, 0);
  ASSERT_EQ(box.run({"pack", "cfg.toml", "-o", "b", "-q"}).code, 0);
  const std::string a = read_text(box.work() / "a" / "packing.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, read_text(box.work() / "b" / "packing.csv"));
}

TEST(Cli, DifferentSeedGivesADifferentPacking) {
  Sandbox box;
  box.write("cfg.toml", SMALL);
  ASSERT_EQ(box.run({"pack", "cfg.toml", "-o", "a", "-q"}).code, 0);
  ASSERT_EQ(box.run({"pack", "cfg.toml", "-o", "b", "-q", "--set", "jodrey_tory.seed=2"}).code, 0);
  EXPECT_NE(read_text(box.work() / "a" / "packing.csv"),
            read_text(box.work() / "b" / "packing.csv"));
}

TEST(Cli, HelpAndVersion) {
  Sandbox box;
  const RunResult help = box.run({"--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_THAT(help.out, HasSubstr("pack"));
  const RunResult pack_help = box.run({"pack", "--help"});
  EXPECT_EQ(pack_help.code, 0);
  EXPECT_THAT(pack_help.out, HasSubstr("--set"));
  EXPECT_THAT(pack_help.out, HasSubstr("--quiet"));
  const RunResult version = box.run({"--version"});
  EXPECT_EQ(version.code, 0);
  EXPECT_EQ(version.out, "pebblepack " PEBBLEPACK_VERSION "\n");
  EXPECT_TRUE(box.contents().empty());
}

// ---------------------------------------------------------------------------------------------
// Bad input: exit code 2, one line `error: ...` naming the key or file and the value, and no
// output left behind.

struct BadInput {
  std::string name;
  std::string config;  // written to cfg.toml unless empty
  std::vector<std::pair<std::string, std::string>> extra_files;
  std::vector<std::string> args;
  std::vector<std::string> expected;  // substrings of the error line
};

/// Names the case in test output (instead of a byte dump).
void PrintTo(const BadInput& input, std::ostream* os) { *os << input.name; }

std::string with(const std::string& from, const std::string& to) {
  std::string text = SMALL;
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("pattern not in SMALL: " + from);
  return text.replace(at, from.size(), to);
}

std::vector<BadInput> bad_inputs() {
  const std::vector<std::string> pack = {"pack", "cfg.toml"};
  const auto plus = [&](std::vector<std::string> more) {
    std::vector<std::string> args = pack;
    args.insert(args.end(), more.begin(), more.end());
    return args;
  };
  const std::string from_file =
      with("count = 300\ndiameter = 1.0e-3", "diameters_file = \"d.txt\"");
  return {
      {"UnknownKey",
       with("diameter =", "diamter ="),
       {},
       pack,
       {"cfg.toml", "unknown key 'particles.diamter'", "did you mean 'particles.diameter'"}},
      {"UnknownKeyBySet",
       SMALL,
       {},
       plus({"--set", "jodrey_tory.sead=4"}),
       {"--set 'jodrey_tory.sead=4'", "did you mean 'jodrey_tory.seed'"}},
      {"UnknownSection",
       SMALL + "[partcles]\ncount = 3\n",
       {},
       pack,
       {"cfg.toml", "unknown section 'partcles'", "did you mean 'particles'"}},
      {"WrongType",
       with("count = 300", "count = \"many\""),
       {},
       pack,
       {"cfg.toml", "particles.count", "\"many\""}},
      {"FloatCount",
       with("count = 300", "count = 300.5"),
       {},
       pack,
       {"particles.count must be an integer", "300.5"}},
      {"CountZero",
       with("count = 300", "count = 0"),
       {},
       pack,
       {"cfg.toml", "particles.count must be an integer > 0 (got 0)"}},
      {"CountNegative",
       SMALL,
       {},
       plus({"--set", "particles.count=-5"}),
       {"particles.count must be an integer > 0 (got -5)"}},
      {"DiameterZero",
       with("diameter = 1.0e-3", "diameter = 0.0"),
       {},
       pack,
       {"cfg.toml", "particles.diameter must be a finite number > 0 (got 0.0)"}},
      {"DiameterNegative",
       SMALL,
       {},
       plus({"--set", "particles.diameter=-2.5"}),
       {"particles.diameter", "(got -2.5)"}},
      {"ContractionRateZero",
       with("contraction_rate = 1e-2", "contraction_rate = 0"),
       {},
       pack,
       {"cfg.toml", "jodrey_tory.contraction_rate must be a number in (0, 1) (got 0)"}},
      {"ContractionRateOne",
       SMALL,
       {},
       plus({"--set", "jodrey_tory.contraction_rate=1"}),
       {"jodrey_tory.contraction_rate", "(got 1)"}},
      {"ContractionRateNegative",
       SMALL,
       {},
       plus({"--set", "jodrey_tory.contraction_rate=-1"}),
       {"jodrey_tory.contraction_rate", "(got -1)"}},
      {"MoveExponentFour",
       with("move_exponent = 1", "move_exponent = 4"),
       {},
       pack,
       {"cfg.toml", "jodrey_tory.move_exponent must be one of the integers 0, 1, 2, 3 (got 4)"}},
      {"SeedNegative",
       SMALL,
       {},
       plus({"--set", "jodrey_tory.seed=-1"}),
       {"jodrey_tory.seed", "(got -1)"}},
      {"UnsupportedShape",
       with("\"periodic_box\"", "\"cylinder\""),
       {},
       pack,
       {"container.shape \"cylinder\" is not supported yet"}},
      {"MissingDiametersFile", from_file, {}, pack, {"diameters file 'd.txt'", "cannot open"}},
      {"MalformedDiametersFile",
       from_file,
       {{"d.txt", "1.0e-3\n# ok\n1.0e-3\nabc\n"}},
       pack,
       {"diameters file 'd.txt' line 4: not a number ('abc')"}},
      {"NegativeInDiametersFile",
       from_file,
       {{"d.txt", "1.0e-3\n-1.0e-3\n"}},
       pack,
       {"diameters file 'd.txt' line 2", "(got -1.0e-3)"}},
      {"OutputUnderProc",
       SMALL,
       {},
       plus({"-o", "/proc/pebblepack-x"}),
       {"output.directory '/proc/pebblepack-x': cannot write ("}},
      {"OutputUnderRegularFile",
       SMALL,
       {},
       plus({"-o", "cfg.toml/out"}),
       {"output.directory 'cfg.toml/out': cannot write (Not a directory)"}},
      {"OutputDirectoryIsAFile",
       with("directory = \"out\"", "directory = \"cfg.toml\""),
       {},
       pack,
       {"output.directory 'cfg.toml': cannot write (not a directory)"}},
      {"TomlSyntaxError",
       with("seed = 1", "seed = = 1"),
       {},
       pack,
       {"config 'cfg.toml' line 11, column"}},
      {"UnterminatedString",
       with("\"periodic_box\"", "\"periodic_box"),
       {},
       pack,
       {"config 'cfg.toml' line 2"}},
      {"MissingConfigFile",
       "",
       {},
       {"pack", "nope.toml"},
       {"config 'nope.toml': cannot open (No such file or directory)"}},
      {"BadSetSyntax",
       SMALL,
       {},
       plus({"--set", "seed"}),
       {"--set 'seed' must have the form section.key=value"}},
      {"BadValueWithOutputOption",
       with("contraction_rate = 1e-2", "contraction_rate = 1.5"),
       {},
       plus({"-o", "fresh/dir"}),
       {"jodrey_tory.contraction_rate", "(got 1.5)"}},
      {"UnknownOption", SMALL, {}, plus({"--bogus"}), {"--bogus"}},
      {"NoSubcommand", "", {}, {}, {"subcommand"}},
      {"MissingConfigArgument", "", {}, {"pack"}, {"config"}},
  };
}

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitsWithCodeTwoAndOneErrorLineAndWritesNothing) {
  const BadInput& input = GetParam();
  Sandbox box;
  if (!input.config.empty()) box.write("cfg.toml", input.config);
  for (const auto& [name, content] : input.extra_files) box.write(name, content);
  const std::vector<std::string> before = box.contents();

  const RunResult r = box.run(input.args);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, StartsWith("error: "));
  EXPECT_EQ(line_count(r.err), 1u) << r.err;
  EXPECT_EQ(r.err.back(), '\n');
  for (const std::string& piece : input.expected) EXPECT_THAT(r.err, HasSubstr(piece));
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(box.contents(), before) << "files were left behind";
}

INSTANTIATE_TEST_SUITE_P(Cli, CliBadInput, ::testing::ValuesIn(bad_inputs()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
