// libFuzzer harness of the TOML config reader, io::parse_pack_config: every section
// ([container], [particles], [jodrey_tory], [analysis], [dem], [output]) with its validation,
// the container built (a mesh read from its STL file) and the diameters made or read.
//
// The input is the config text; lines after a line `#--set` (a TOML comment) are also passed
// as `--set section.key=value` overrides. The config's source is a file in a private scratch
// folder that holds copies of the examples' diameters file and sieve table under their names
// (diameters.txt, li4sio4_sieve.csv) and a unit cube, meshes/cube.stl, so that the seed corpus
// reaches the diameters, sieve and STL readers. The examples' meshes are left out: building the
// mesh container costs 0.1-3 s under the sanitizers, and fuzz_stl covers the STL reader; the
// examples that name them, like any other missing file, must give a clear error.
//
// Valid configs of very many spheres are not reader bugs but cost time and memory in proportion
// (drawing 2.7e7 sieve diameters takes over 10 s under the sanitizers): inputs with more than
// MAX_COUNT spheres in particles.count, or with particles.packing_fraction (which derives N from
// the container's volume), in the text or an override, are skipped.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "fuzz_support.h"
#include "pebblepack/io/config/config.h"

namespace {

namespace fs = std::filesystem;

constexpr std::string_view OVERRIDES_MARK = "\n#--set\n";
constexpr std::int64_t MAX_COUNT = 100000;

/// Whether `text` and `overrides` would ask for more spheres than the harness allows (see the
/// top of this file). Text that is not TOML is let through: the reader refuses it at once.
bool too_many_spheres(std::string_view text, const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) {
    const std::size_t first = o.find_first_not_of(" \t");
    const std::string_view key = first == std::string::npos ? "" : std::string_view(o).substr(first);
    if (key.starts_with("particles.packing_fraction")) return true;
    if (key.starts_with("particles.count")) {
      const std::size_t equals = key.find('=');
      if (equals == std::string_view::npos) continue;
      try {
        if (std::stoll(std::string(key.substr(equals + 1))) > MAX_COUNT) return true;
      } catch (const std::exception&) {
        // Not a number: the reader says so.
      }
    }
  }
  try {
    const toml::table table = toml::parse(text);
    if (table.at_path("particles.packing_fraction")) return true;
    // Integers only: toml++ would convert a float such as 1e308 to an integer out of range
    // (undefined behaviour); the reader refuses a float count anyway.
    if (const auto* count = table.at_path("particles.count").as_integer()) {
      return count->get() > MAX_COUNT;
    }
  } catch (const toml::parse_error&) {
  }
  return false;
}

/// The unit cube [0, 1]^3 as ASCII STL, 12 outward triangles.
std::string unit_cube_stl() {
  // Each face: the axis it is normal to, its side (0 or 1), as two triangles of a quad.
  std::string text = "solid cube\n";
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int b = 1 << ((axis + 1) % 3);
      const int c = 1 << ((axis + 2) % 3);
      const int base = side << axis;
      int quad[4] = {base, base + b, base + b + c, base + c};  // counter-clockwise from outside
      if (side == 0) std::swap(quad[1], quad[3]);
      for (const int second : {1, 2}) {  // triangles (q0, q1, q2) and (q0, q2, q3)
        text += "facet normal 0 0 0\nouter loop\n";
        for (const int corner : {quad[0], quad[second], quad[second + 1]}) {
          text += fmt::format("vertex {} {} {}\n", corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
        }
        text += "endloop\nendfacet\n";
      }
    }
  }
  return text + "endsolid cube\n";
}

/// The config source in the scratch folder, after copying the examples' data files beside it.
const fs::path& config_source() {
  static const fs::path source = [] {
    const fs::path examples = PEBBLEPACK_SOURCE_DIR "/examples";
    for (const char* name : {"diameters.txt", "li4sio4_sieve.csv"}) {
      fs::copy_file(examples / name, pebblepack::fuzz::scratch_dir() / name,
                    fs::copy_options::overwrite_existing);
    }
    pebblepack::fuzz::write_scratch_file("meshes/cube.stl", unit_cube_stl());
    return pebblepack::fuzz::scratch_dir() / "fuzz.toml";
  }();
  return source;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input = pebblepack::fuzz::as_text(data, size);
  std::string_view text = input;
  std::vector<std::string> overrides;
  const std::size_t mark = input.find(OVERRIDES_MARK);
  if (mark != std::string_view::npos) {
    text = input.substr(0, mark);
    std::string_view rest = input.substr(mark + OVERRIDES_MARK.size());
    while (!rest.empty()) {
      const std::size_t end = rest.find('\n');
      overrides.emplace_back(rest.substr(0, end));
      rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
    }
  }
  if (too_many_spheres(text, overrides)) return 0;
  pebblepack::fuzz::expect_return_or_exception(
      [&] { (void)pebblepack::io::parse_pack_config(text, config_source(), overrides); });
  return 0;
}
