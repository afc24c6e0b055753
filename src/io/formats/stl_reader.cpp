#include "pebblepack/io/formats/stl_reader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <numeric>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "../text_fields.h"

namespace pebblepack::io {

using core::Vec3;
using geometry::TriangleMesh;

namespace {

constexpr std::uint64_t BINARY_HEADER_BYTES = 84;  // 80-byte header + uint32 triangle count
constexpr std::uint64_t BINARY_RECORD_BYTES = 50;  // normal, 3 vertices (12 float32), uint16
/// Corners are numbered with 32 bits.
constexpr std::uint64_t MAX_TRIANGLES = 0xffffffffu / 3;

/// The reader's view of one file: its name for messages and its coordinates' scale.
class StlParser {
 public:
  StlParser(std::string name, double scale) : name_(std::move(name)), scale_(scale) {}

  [[noreturn]] void fail(const std::string& defect) const {
    throw std::invalid_argument(fmt::format("STL '{}': {}", name_, defect));
  }

  std::string read_whole_file(const std::filesystem::path& path) const {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) fail("cannot open (is a directory)");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(fmt::format("cannot open ({})", std::strerror(errno)));
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (size < 0) fail("cannot read (not a regular file?)");
    in.seekg(0, std::ios::beg);
    std::string data(static_cast<std::size_t>(size), '\0');
    if (size > 0 && !in.read(data.data(), size)) fail("cannot read");
    return data;
  }

  std::string read_whole_stream(std::istream& in) const {
    std::string data{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) fail("read error");
    return data;
  }

  /// Corner coordinates, three per triangle, scaled and checked finite.
  std::vector<Vec3> read_corners(const std::string& data) const {
    if (data.empty()) fail("empty file");
    const bool starts_solid = data.compare(0, 5, "solid") == 0;
    if (data.size() >= BINARY_HEADER_BYTES) {
      const std::uint64_t triangles = little_endian_u32(data.data() + 80);
      const std::uint64_t needed = BINARY_HEADER_BYTES + BINARY_RECORD_BYTES * triangles;
      // A binary file's header may begin with "solid" too: the exact size decides.
      if (needed == data.size()) return read_binary(data, triangles);
      if (!starts_solid) {
        fail(fmt::format(
            "header says {} triangles (needs {} bytes) but the file has {} bytes (a truncated "
            "binary STL, or not STL: an ASCII STL begins with 'solid')",
            triangles, needed, data.size()));
      }
    } else if (!starts_solid) {
      fail(fmt::format(
          "not an STL file ({} bytes: too short for a binary STL, and an ASCII STL begins with "
          "'solid')",
          data.size()));
    }
    return read_ascii(data);
  }

 private:
  static std::uint32_t little_endian_u32(const char* bytes) {
    std::uint32_t value = 0;
    for (int i = 3; i >= 0; --i) {
      value = (value << 8) | static_cast<std::uint8_t>(bytes[i]);
    }
    return value;
  }

  Vec3 scaled_point(double x, double y, double z, std::size_t triangle) const {
    const Vec3 p{x * scale_, y * scale_, z * scale_};
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      fail(fmt::format("triangle {} has a non-finite coordinate ({}, {}, {}){}", triangle + 1, x, y,
                       z,
                       std::isfinite(x) && std::isfinite(y) && std::isfinite(z)
                           ? fmt::format(" once scaled by {}", scale_)
                           : std::string()));
    }
    // -0.0 and 0.0 are the same coordinate.
    return p + Vec3{0.0, 0.0, 0.0};
  }

  std::vector<Vec3> read_binary(const std::string& data, std::uint64_t triangles) const {
    if (triangles == 0) fail("no triangles (binary STL with a count of 0)");
    if (triangles > MAX_TRIANGLES) fail(fmt::format("too many triangles ({})", triangles));
    std::vector<Vec3> corners;
    corners.reserve(3 * static_cast<std::size_t>(triangles));
    for (std::uint64_t t = 0; t < triangles; ++t) {
      // Skip the stored facet normal (12 bytes): the vertex order defines the orientation.
      const char* record = data.data() + BINARY_HEADER_BYTES + BINARY_RECORD_BYTES * t + 12;
      for (int v = 0; v < 3; ++v) {
        std::array<double, 3> xyz{};
        for (int axis = 0; axis < 3; ++axis) {
          xyz[static_cast<std::size_t>(axis)] = static_cast<double>(
              std::bit_cast<float>(little_endian_u32(record + 12 * v + 4 * axis)));
        }
        corners.push_back(scaled_point(xyz[0], xyz[1], xyz[2], static_cast<std::size_t>(t)));
      }
    }
    return corners;
  }

  /// ASCII STL: solid [name] { facet normal n n n / outer loop / vertex x y z (three times) /
  /// endloop / endfacet } endsolid [name]; several solids may follow each other. Keywords are
  /// matched without regard to case.
  std::vector<Vec3> read_ascii(const std::string& data) const {
    enum class Expect { solid, facet_or_endsolid, outer_loop, vertex, endloop, endfacet };
    Expect expect = Expect::solid;
    int vertices_in_facet = 0;
    std::size_t line_number = 0;
    std::vector<Vec3> corners;
    std::array<Vec3, 3> facet{};
    const bool has_nul = data.find('\0') != std::string::npos;

    const auto syntax_error = [&](std::string_view expected, std::string_view line) {
      fail(fmt::format("line {}: expected {}, got '{}'{}", line_number, expected,
                       detail::excerpt(line),
                       has_nul ? " (the file holds binary data: a truncated binary STL?)" : ""));
    };

    std::size_t start = 0;
    while (start < data.size()) {
      std::size_t end = data.find('\n', start);
      if (end == std::string::npos) end = data.size();
      const std::string_view line = detail::trim(std::string_view(data).substr(start, end - start));
      start = end + 1;
      ++line_number;
      if (line.empty()) continue;

      const std::vector<std::string_view> words = split_words(line);
      const std::string_view keyword = words.front();
      switch (expect) {
        case Expect::solid:
          if (!equals(keyword, "solid")) syntax_error("'solid'", line);
          expect = Expect::facet_or_endsolid;
          break;
        case Expect::facet_or_endsolid:
          if (equals(keyword, "endsolid")) {
            expect = Expect::solid;
            break;
          }
          if (!equals(keyword, "facet") || words.size() != 5 || !equals(words[1], "normal") ||
              !numbers(words, 2)) {
            syntax_error("'facet normal <nx> <ny> <nz>' or 'endsolid'", line);
          }
          expect = Expect::outer_loop;
          break;
        case Expect::outer_loop:
          if (words.size() != 2 || !equals(keyword, "outer") || !equals(words[1], "loop")) {
            syntax_error("'outer loop'", line);
          }
          expect = Expect::vertex;
          vertices_in_facet = 0;
          break;
        case Expect::vertex: {
          if (words.size() != 4 || !equals(keyword, "vertex") || !numbers(words, 1)) {
            syntax_error(
                fmt::format("'vertex <x> <y> <z>' (vertex {} of 3)", vertices_in_facet + 1), line);
          }
          const double x = *detail::parse_double(words[1]);
          const double y = *detail::parse_double(words[2]);
          const double z = *detail::parse_double(words[3]);
          if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
            fail(fmt::format("line {}: non-finite coordinate in '{}'", line_number,
                             detail::excerpt(line)));
          }
          facet[static_cast<std::size_t>(vertices_in_facet)] =
              scaled_point(x, y, z, corners.size() / 3);
          if (++vertices_in_facet == 3) expect = Expect::endloop;
          break;
        }
        case Expect::endloop:
          if (words.size() != 1 || !equals(keyword, "endloop")) syntax_error("'endloop'", line);
          expect = Expect::endfacet;
          break;
        case Expect::endfacet:
          if (words.size() != 1 || !equals(keyword, "endfacet")) syntax_error("'endfacet'", line);
          corners.insert(corners.end(), facet.begin(), facet.end());
          expect = Expect::facet_or_endsolid;
          break;
      }
    }
    if (expect != Expect::solid) {
      fail(
          fmt::format("unexpected end of file after line {} (inside a {})", line_number,
                      expect == Expect::facet_or_endsolid ? "solid: 'endsolid' missing" : "facet"));
    }
    if (corners.empty()) fail("no triangles (ASCII STL without a facet)");
    if (corners.size() / 3 > MAX_TRIANGLES) {
      fail(fmt::format("too many triangles ({})", corners.size() / 3));
    }
    return corners;
  }

  static std::vector<std::string_view> split_words(std::string_view line) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      const std::size_t begin = i;
      while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
      if (i > begin) words.push_back(line.substr(begin, i - begin));
    }
    return words;
  }

  static bool equals(std::string_view word, std::string_view keyword) {
    return word.size() == keyword.size() &&
           std::equal(word.begin(), word.end(), keyword.begin(), [](char a, char b) {
             return (a >= 'A' && a <= 'Z' ? static_cast<char>(a - 'A' + 'a') : a) == b;
           });
  }

  /// Whether words[first..] are all numbers.
  static bool numbers(const std::vector<std::string_view>& words, std::size_t first) {
    return std::all_of(words.begin() + static_cast<std::ptrdiff_t>(first), words.end(),
                       [](std::string_view w) { return detail::parse_double(w).has_value(); });
  }

  std::string name_;
  double scale_;
};

void check_scale(const StlParser& parser, double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    parser.fail(fmt::format("scale must be a finite number > 0 (got {})", scale));
  }
}

/// The mesh of the STL bytes `data` as `parser` reads them.
TriangleMesh mesh_of(const StlParser& parser, const std::string& data) {
  const std::vector<Vec3> corners = parser.read_corners(data);

  // Merge corners with identical coordinates: sort corner numbers by coordinates, then number the
  // distinct points in the order of their first appearance in the file.
  std::vector<std::uint32_t> order(corners.size());
  std::iota(order.begin(), order.end(), std::uint32_t{0});
  const auto less = [&](std::uint32_t i, std::uint32_t j) {
    const Vec3& a = corners[i];
    const Vec3& b = corners[j];
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    if (a.z != b.z) return a.z < b.z;
    return i < j;
  };
  std::sort(order.begin(), order.end(), less);
  // first_corner[c]: the first corner of the file at the position of corner c.
  std::vector<std::uint32_t> first_corner(corners.size());
  for (std::size_t k = 0; k < order.size();) {
    std::size_t m = k + 1;
    while (m < order.size() && corners[order[m]] == corners[order[k]]) ++m;
    for (std::size_t q = k; q < m; ++q) first_corner[order[q]] = order[k];
    k = m;
  }
  constexpr std::uint32_t UNSET = 0xffffffffu;
  std::vector<std::uint32_t> vertex_of_corner(corners.size(), UNSET);
  std::vector<Vec3> vertices;
  std::vector<TriangleMesh::Face> faces(corners.size() / 3);
  for (std::size_t c = 0; c < corners.size(); ++c) {
    const std::uint32_t first = first_corner[c];
    if (vertex_of_corner[first] == UNSET) {
      vertex_of_corner[first] = static_cast<std::uint32_t>(vertices.size());
      vertices.push_back(corners[first]);
    }
    faces[c / 3][c % 3] = vertex_of_corner[first];
  }

  try {
    return TriangleMesh(std::move(vertices), std::move(faces));
  } catch (const std::invalid_argument& e) {
    parser.fail(e.what());
  }
}

}  // namespace

TriangleMesh read_stl(const std::filesystem::path& path, double scale) {
  const StlParser parser(path.string(), scale);
  check_scale(parser, scale);
  return mesh_of(parser, parser.read_whole_file(path));
}

TriangleMesh read_stl(std::istream& in, const std::string& name, double scale) {
  const StlParser parser(name, scale);
  check_scale(parser, scale);
  return mesh_of(parser, parser.read_whole_stream(in));
}

}  // namespace pebblepack::io
