// VTK XML PolyData: well-formed XML, the right counts and arrays, and the appended binary
// decoded here and compared with what was written.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/io/formats/container_surface.h"
#include "pebblepack/io/formats/vtk_polydata.h"

namespace pebblepack::io {
namespace {

/// One XML element: its name and attributes.
struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
};

/// A VTK file split into its XML elements (checked to be well formed: every tag closed in
/// order, attributes quoted) and the raw appended bytes after '_'.
struct Vtk {
  std::vector<Element> elements;
  std::string appended;
};

Vtk parse(const std::string& file) {
  Vtk v;
  const std::string open = "<AppendedData encoding=\"raw\">";
  const auto start = file.find(open);
  EXPECT_NE(start, std::string::npos);
  const auto underscore = file.find('_', start + open.size());
  const std::string tail = "\n</AppendedData>\n</VTKFile>\n";
  EXPECT_EQ(file.substr(file.size() - tail.size()), tail);
  v.appended = file.substr(underscore + 1, file.size() - tail.size() - underscore - 1);
  const std::string xml = file.substr(0, underscore) + file.substr(file.size() - tail.size());
  std::vector<std::string> stack;
  std::size_t i = 0;
  while ((i = xml.find('<', i)) != std::string::npos) {
    const auto end = xml.find('>', i);
    EXPECT_NE(end, std::string::npos);
    std::string tag = xml.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag[0] == '?') continue;  // declaration
    if (tag[0] == '/') {
      EXPECT_FALSE(stack.empty());
      if (stack.empty()) return v;
      EXPECT_EQ(tag.substr(1), stack.back());
      stack.pop_back();
      continue;
    }
    const bool empty = tag.back() == '/';
    if (empty) tag.pop_back();
    Element e;
    std::istringstream words(tag);
    words >> e.name;
    std::string rest;
    std::getline(words, rest);
    std::size_t k = 0;
    while ((k = rest.find('=', k)) != std::string::npos) {
      const auto name_start = rest.rfind(' ', k) + 1;
      const std::string name = rest.substr(name_start, k - name_start);
      EXPECT_EQ(rest[k + 1], '"') << tag;
      const auto close = rest.find('"', k + 2);
      EXPECT_NE(close, std::string::npos) << tag;
      e.attributes[name] = rest.substr(k + 2, close - k - 2);
      k = close;
    }
    v.elements.push_back(e);
    if (!empty) stack.push_back(e.name);
  }
  EXPECT_TRUE(stack.empty());
  return v;
}

const Element* find(const Vtk& v, const std::string& name, const std::string& array = "") {
  for (const Element& e : v.elements) {
    if (e.name != name) continue;
    const auto it = e.attributes.find("Name");
    if (array.empty() || (it != e.attributes.end() && it->second == array)) return &e;
  }
  return nullptr;
}

/// The values of the appended array `array` (a DataArray named so), as T.
template <class T>
std::vector<T> values(const Vtk& v, const std::string& array) {
  const Element* e = find(v, "DataArray", array);
  EXPECT_NE(e, nullptr) << array;
  if (!e) return {};
  EXPECT_EQ(e->attributes.at("format"), "appended");
  const std::size_t offset = std::stoull(e->attributes.at("offset"));
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, v.appended.data() + offset, sizeof bytes);
  EXPECT_EQ(bytes % sizeof(T), 0u);
  std::vector<T> result(bytes / sizeof(T));
  std::memcpy(result.data(), v.appended.data() + offset + sizeof bytes, bytes);
  return result;
}

TEST(VtkSpheres, CountsArraysAndDecodedValues) {
  PackingCsv s;
  s.centres = {{0.1, 0.2, 0.3}, {-1.0, 2.0, 1e-9}, {5.0, 6.0, 7.0}};
  s.radii = {0.5, 0.25, 0.5};
  s.ids = {10, 20, 30};
  std::ostringstream out;
  write_vtk_spheres(out, s);
  const Vtk v = parse(out.str());
  const Element* file = find(v, "VTKFile");
  ASSERT_NE(file, nullptr);
  EXPECT_EQ(file->attributes.at("type"), "PolyData");
  EXPECT_EQ(file->attributes.at("header_type"), "UInt64");
  EXPECT_EQ(file->attributes.at("byte_order"), "LittleEndian");
  const Element* piece = find(v, "Piece");
  ASSERT_NE(piece, nullptr);
  EXPECT_EQ(piece->attributes.at("NumberOfPoints"), "3");
  EXPECT_EQ(piece->attributes.at("NumberOfVerts"), "3");
  EXPECT_EQ(values<double>(v, "radius"), s.radii);
  EXPECT_EQ(values<double>(v, "diameter"), (std::vector<double>{1.0, 0.5, 1.0}));
  EXPECT_EQ(values<std::int64_t>(v, "id"), s.ids);
  EXPECT_EQ(values<std::int32_t>(v, "size_class"), (std::vector<std::int32_t>{0, 1, 0}));
  const std::vector<double> points = values<double>(v, "Points");
  ASSERT_EQ(points.size(), 9u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(points[3 * i], s.centres[i].x);
    EXPECT_EQ(points[3 * i + 1], s.centres[i].y);
    EXPECT_EQ(points[3 * i + 2], s.centres[i].z);
  }
  EXPECT_EQ(find(v, "DataArray", "Points")->attributes.at("NumberOfComponents"), "3");
  EXPECT_EQ(values<std::int64_t>(v, "connectivity"), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(values<std::int64_t>(v, "offsets"), (std::vector<std::int64_t>{1, 2, 3}));
  // The blocks follow each other without gaps: the last ends where the appended data ends.
  const Element* last = find(v, "DataArray", "offsets");
  EXPECT_EQ(std::stoull(last->attributes.at("offset")) + 8 + 3 * 8, v.appended.size());
}

TEST(VtkSurface, CylinderTrianglesDecodeToTheMesh) {
  const SurfaceMesh mesh = container_surface(geometry::Cylinder(0.01, 0.02), 16);
  std::ostringstream out;
  write_vtk_surface(out, mesh);
  const Vtk v = parse(out.str());
  const Element* piece = find(v, "Piece");
  ASSERT_NE(piece, nullptr);
  EXPECT_EQ(piece->attributes.at("NumberOfPoints"), std::to_string(mesh.vertices.size()));
  EXPECT_EQ(piece->attributes.at("NumberOfPolys"), std::to_string(mesh.faces.size()));
  EXPECT_EQ(piece->attributes.at("NumberOfVerts"), "0");
  const auto connectivity = values<std::int64_t>(v, "connectivity");
  const auto offsets = values<std::int64_t>(v, "offsets");
  ASSERT_EQ(offsets.size(), mesh.faces.size());
  ASSERT_EQ(connectivity.size(), 3 * mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    EXPECT_EQ(offsets[f], static_cast<std::int64_t>(3 * f + 3));
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(connectivity[3 * f + k], mesh.faces[f][k]);
  }
  EXPECT_EQ(values<double>(v, "Points").size(), 3 * mesh.vertices.size());
}

}  // namespace
}  // namespace pebblepack::io
