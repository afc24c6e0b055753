// Tests of read_stl: ASCII and binary files of one mesh give the same vertices and faces, shared
// corners merge, the example meshes load with their closed-form volumes, and every kind of broken
// file (empty, truncated, garbage, lying header, syntax error, non-finite number, open mesh) gives
// one clear error naming the file and the defect.

#include "pebblepack/io/formats/stl_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pebblepack/core/random.h"
#include "temp_dir.h"

namespace pebblepack::io {
namespace {

using core::Vec3;
using ::testing::HasSubstr;
using ::testing::StartsWith;

using Triangle = std::array<Vec3, 3>;

/// The unit cube [0,1]^3 scaled by `size`, as 12 outward triangles (corners repeated).
std::vector<Triangle> cube_triangles(double size) {
  std::vector<Triangle> triangles;
  const auto corner = [&](unsigned bits) {
    return Vec3{(bits & 1u) ? size : 0.0, (bits & 2u) ? size : 0.0, (bits & 4u) ? size : 0.0};
  };
  for (unsigned axis = 0; axis < 3; ++axis) {
    for (unsigned side = 0; side < 2; ++side) {
      const unsigned b = 1u << ((axis + 1) % 3);
      const unsigned c = 1u << ((axis + 2) % 3);
      const unsigned base = side << axis;
      // Counter-clockwise seen from outside: b then c on the upper side, reversed on the lower.
      std::array<unsigned, 4> quad{base, base + b, base + b + c, base + c};
      if (side == 0) quad = {base, base + c, base + b + c, base + b};
      triangles.push_back({corner(quad[0]), corner(quad[1]), corner(quad[2])});
      triangles.push_back({corner(quad[0]), corner(quad[2]), corner(quad[3])});
    }
  }
  return triangles;
}

std::string ascii_stl(const std::vector<Triangle>& triangles) {
  std::string text = "solid cube\n";
  for (const Triangle& t : triangles) {
    text += "  facet normal 0 0 0\n    outer loop\n";
    for (const Vec3& v : t) {
      text += "      vertex " + std::to_string(v.x) + " " + std::to_string(v.y) + " " +
              std::to_string(v.z) + "\n";
    }
    text += "    endloop\n  endfacet\n";
  }
  return text + "endsolid cube\n";
}

void append_u32(std::string& out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((value >> (8 * i)) & 0xffu);
}

void append_float(std::string& out, float value) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  append_u32(out, bits);
}

std::string binary_stl(const std::vector<Triangle>& triangles, const std::string& header = "") {
  std::string out = header.substr(0, 80);
  out.resize(80, ' ');
  append_u32(out, static_cast<std::uint32_t>(triangles.size()));
  for (const Triangle& t : triangles) {
    for (int i = 0; i < 3; ++i) append_float(out, 0.0f);
    for (const Vec3& v : t) {
      append_float(out, static_cast<float>(v.x));
      append_float(out, static_cast<float>(v.y));
      append_float(out, static_cast<float>(v.z));
    }
    out += std::string(2, '\0');
  }
  return out;
}

/// The message of the std::invalid_argument read_stl throws for `file`.
std::string error_of(const std::filesystem::path& file, double scale = 1.0) {
  try {
    read_stl(file, scale);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument for " << file;
  return "";
}

TEST(StlReader, AsciiAndBinaryOfOneMeshGiveTheSameVerticesAndFaces) {
  const test::TempDir dir;
  const auto triangles = cube_triangles(2.0);
  const auto ascii = read_stl(dir.write("cube_ascii.stl", ascii_stl(triangles)));
  const auto binary = read_stl(dir.write("cube_binary.stl", binary_stl(triangles)));
  EXPECT_EQ(ascii.vertices().size(), 8u);  // the 36 corners merge into the cube's 8
  EXPECT_EQ(ascii.faces().size(), 12u);
  ASSERT_EQ(ascii.vertices().size(), binary.vertices().size());
  for (std::size_t i = 0; i < ascii.vertices().size(); ++i) {
    EXPECT_TRUE(ascii.vertices()[i] == binary.vertices()[i]) << "vertex " << i;
  }
  EXPECT_EQ(ascii.faces(), binary.faces());
  EXPECT_NEAR(ascii.volume(), 8.0, 1e-12);
  // Vertices are numbered in the order they first appear in the file.
  EXPECT_TRUE(ascii.vertices()[0] == triangles[0][0]);
  EXPECT_TRUE(ascii.vertices()[1] == triangles[0][1]);
  EXPECT_TRUE(ascii.vertices()[2] == triangles[0][2]);
}

TEST(StlReader, ScaleMultipliesEveryCoordinate) {
  const test::TempDir dir;
  const auto file = dir.write("cube.stl", ascii_stl(cube_triangles(2.0)));
  const auto mesh = read_stl(file, 1e-3);
  EXPECT_NEAR(mesh.volume(), 8e-9, 1e-20);
  EXPECT_NEAR(mesh.bounding_box().upper.x, 2e-3, 1e-18);
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    const std::string message = error_of(file, bad);
    EXPECT_THAT(message, StartsWith("STL '" + file.string() + "': scale must be"));
  }
}

TEST(StlReader, StreamGivesTheSameMeshAsTheFileAndNamesItsSource) {
  const test::TempDir dir;
  for (const std::string& bytes :
       {ascii_stl(cube_triangles(2.0)), binary_stl(cube_triangles(2.0))}) {
    const auto file = dir.write("cube.stl", bytes);
    const auto from_file = read_stl(file, 0.5);
    std::istringstream in(bytes, std::ios::binary);
    const auto from_stream = read_stl(in, "in memory", 0.5);
    EXPECT_EQ(from_stream.vertices(), from_file.vertices());
    EXPECT_EQ(from_stream.faces(), from_file.faces());
  }
  std::istringstream truncated(binary_stl(cube_triangles(1.0)).substr(0, 200), std::ios::binary);
  try {
    (void)read_stl(truncated, "in memory");
    ADD_FAILURE() << "a truncated binary STL was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), StartsWith("STL 'in memory': header says 12 triangles"));
  }
}

TEST(StlReader, BinaryWhoseHeaderBeginsWithSolidIsReadAsBinary) {
  const test::TempDir dir;
  const auto file =
      dir.write("solid_header.stl", binary_stl(cube_triangles(1.0), "solid but binary"));
  const auto mesh = read_stl(file);
  EXPECT_EQ(mesh.faces().size(), 12u);
  EXPECT_NEAR(mesh.volume(), 1.0, 1e-12);
}

TEST(StlReader, ExampleMeshesLoad) {
  const std::filesystem::path meshes =
      std::filesystem::path(PEBBLEPACK_SOURCE_DIR) / "examples" / "meshes";
  const auto cylinder = read_stl(meshes / "faceted_cylinder.stl", 1e-3);
  EXPECT_EQ(cylinder.faces().size(), 512u);
  EXPECT_EQ(cylinder.vertices().size(), 258u);
  const double n = 128.0;
  const double r = 10e-3;
  const double h = 20e-3;
  // Float32 coordinates: the closed form of the 128-gon prism to single precision.
  EXPECT_NEAR(cylinder.volume(), 0.5 * n * r * r * std::sin(2.0 * std::numbers::pi / n) * h,
              1e-6 * r * r * h);
  EXPECT_NEAR(cylinder.bounding_box().upper.z, h, 1e-12);
  EXPECT_NEAR(cylinder.inradius(), r * std::cos(std::numbers::pi / n), 1e-8);

  const auto l_prism = read_stl(meshes / "l_prism.stl");
  EXPECT_EQ(l_prism.faces().size(), 20u);
  EXPECT_EQ(l_prism.vertices().size(), 12u);
  EXPECT_NEAR(l_prism.volume(), (900.0 - 225.0) * 15.0, 1e-9);
  EXPECT_NEAR(l_prism.signed_distance({20.0, 20.0, 7.5}, nullptr), -5.0, 1e-12);  // in the notch
}

TEST(StlReader, BrokenFilesGiveOneClearErrorEach) {
  const test::TempDir dir;
  const auto triangles = cube_triangles(1.0);
  const auto prefix = [](const std::filesystem::path& file) {
    return "STL '" + file.string() + "': ";
  };

  const auto missing = dir / "missing.stl";
  EXPECT_THAT(error_of(missing), StartsWith(prefix(missing) + "cannot open"));
  EXPECT_THAT(error_of(dir.path()), StartsWith(prefix(dir.path()) + "cannot open"));

  const auto empty = dir.write("empty.stl", "");
  EXPECT_EQ(error_of(empty), prefix(empty) + "empty file");

  std::string cut = binary_stl(triangles);
  cut.resize(600);
  const auto truncated = dir.write("truncated.stl", cut);
  EXPECT_THAT(error_of(truncated),
              StartsWith(prefix(truncated) +
                         "header says 12 triangles (needs 684 bytes) but the file has 600 bytes"));

  std::string lying(84, 'x');
  lying.replace(80, 4, std::string(4, '\xff'));
  const auto huge = dir.write("huge.stl", lying);
  EXPECT_THAT(error_of(huge),
              StartsWith(prefix(huge) + "header says 4294967295 triangles (needs 214748364834 "
                                        "bytes) but the file has 84 bytes"));

  const auto short_garbage = dir.write("short.stl", "\x01\x02garbage");
  EXPECT_THAT(error_of(short_garbage), StartsWith(prefix(short_garbage) + "not an STL file"));

  std::string zero = binary_stl({});
  const auto no_triangles = dir.write("zero.stl", zero);
  EXPECT_THAT(error_of(no_triangles), StartsWith(prefix(no_triangles) + "no triangles"));
  const auto no_facets = dir.write("zero_ascii.stl", "solid nothing\nendsolid nothing\n");
  EXPECT_THAT(error_of(no_facets), StartsWith(prefix(no_facets) + "no triangles"));

  // The second facet lacks its third vertex line (line 13 of the file).
  std::string text = ascii_stl(triangles);
  std::size_t position = 0;
  for (int i = 0; i < 12; ++i) position = text.find('\n', position) + 1;
  text.erase(position, text.find('\n', position) + 1 - position);
  const auto missing_vertex = dir.write("missing_vertex.stl", text);
  EXPECT_EQ(error_of(missing_vertex),
            prefix(missing_vertex) +
                "line 13: expected 'vertex <x> <y> <z>' (vertex 3 of 3), got 'endloop'");

  std::string with_nan = ascii_stl(triangles);
  with_nan.replace(with_nan.find("vertex ") + 7, 8, "nan     ");
  const auto non_finite = dir.write("nan.stl", with_nan);
  EXPECT_THAT(error_of(non_finite), StartsWith(prefix(non_finite) + "line 4: non-finite"));

  const auto bad_number =
      dir.write("bad_number.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 1 2 three\n");
  EXPECT_THAT(error_of(bad_number), StartsWith(prefix(bad_number) + "line 4: expected 'vertex"));

  const std::string whole = ascii_stl(triangles);
  const auto unfinished = dir.write("unfinished.stl", whole.substr(0, whole.rfind('\n', 300) + 1));
  EXPECT_THAT(error_of(unfinished), StartsWith(prefix(unfinished) + "unexpected end of file"));

  std::vector<Triangle> open_triangles = triangles;
  open_triangles.pop_back();
  const auto open = dir.write("open.stl", binary_stl(open_triangles));
  EXPECT_THAT(error_of(open), StartsWith(prefix(open) + "TriangleMesh: not closed (edge "));

  // A coordinate that overflows once scaled.
  std::string overflow = binary_stl(triangles);
  const float big = 3e38f;
  std::memcpy(&overflow[84 + 12], &big, 4);
  const auto too_big = dir.write("too_big.stl", overflow);
  EXPECT_THAT(error_of(too_big, 1e300),
              StartsWith(prefix(too_big) + "triangle 1 has a non-finite coordinate"));
}

TEST(StlReader, GarbageAndTruncationsNeverCrash) {
  const test::TempDir dir;
  core::RandomEngine engine = core::make_random_engine(3);
  const std::string ascii = ascii_stl(cube_triangles(1.0));
  const std::string binary = binary_stl(cube_triangles(1.0));
  int loaded = 0;
  int written = 0;
  const auto try_read = [&](const std::string& content) {
    // A fresh name each time: truncating a file in place is slow on some file systems.
    const auto file = dir.write("fuzz" + std::to_string(written++) + ".stl", content);
    try {
      read_stl(file);
      ++loaded;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(std::string(e.what()), StartsWith("STL '" + file.string() + "': "));
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  };
  // Prefixes of an ASCII and of a binary file (a sample of lengths, for time).
  for (std::size_t n = 0; n < ascii.size(); n += 5) try_read(ascii.substr(0, n));
  for (std::size_t n = 0; n < binary.size(); n += 3) try_read(binary.substr(0, n));
  // Random bytes, some behind an ASCII keyword, some with a truthful binary count.
  for (int i = 0; i < 300; ++i) {
    const auto length = static_cast<std::size_t>(core::uniform_index(engine, 1000));
    std::string bytes(length, '\0');
    for (char& c : bytes) c = static_cast<char>(core::uniform_index(engine, 256));
    if (i % 3 == 0) bytes = "solid " + bytes;
    if (i % 3 == 1 && length >= 84) {
      bytes.resize(84 + 50 * ((length - 84) / 50));
      const auto count = static_cast<std::uint32_t>((bytes.size() - 84) / 50);
      for (int k = 0; k < 4; ++k)
        bytes[static_cast<std::size_t>(80 + k)] = static_cast<char>((count >> (8 * k)) & 0xffu);
    }
    try_read(bytes);
  }
  // Corrupted single bytes of both files.
  for (int i = 0; i < 300; ++i) {
    std::string bytes = i % 2 == 0 ? ascii : binary;
    bytes[static_cast<std::size_t>(core::uniform_index(engine, bytes.size()))] =
        static_cast<char>(core::uniform_index(engine, 256));
    try_read(bytes);
  }
  try_read(ascii);
  try_read(binary);
  EXPECT_GE(loaded, 2);
}

}  // namespace
}  // namespace pebblepack::io
