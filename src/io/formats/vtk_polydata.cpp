#include "pebblepack/io/formats/vtk_polydata.h"

#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "pebblepack/io/formats/sphere_types.h"

namespace pebblepack::io {

namespace {

/// One appended data array: its XML attributes and its raw bytes.
struct Array {
  std::string attributes;  // type, Name, NumberOfComponents
  std::vector<char> bytes;
};

template <class T>
Array make_array(const std::string& type, const std::string& name, int components,
                 const std::vector<T>& values) {
  static_assert(std::is_trivially_copyable_v<T>);
  Array a;
  a.attributes = fmt::format("type=\"{}\"{} NumberOfComponents=\"{}\"", type,
                             name.empty() ? "" : fmt::format(" Name=\"{}\"", name), components);
  a.bytes.resize(values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(a.bytes.data(), values.data(), a.bytes.size());
  return a;
}

/// Writes a PolyData file: `points` (flat x, y, z), point arrays, and the cells of `cell_kind`
/// ("Verts" or "Polys") given by connectivity and offsets.
void write_polydata(std::ostream& out, const std::vector<double>& points,
                    const std::vector<Array>& point_data, const char* cell_kind,
                    const std::vector<std::int64_t>& connectivity,
                    const std::vector<std::int64_t>& offsets) {
  const std::size_t n_points = points.size() / 3;
  std::vector<Array> all = point_data;
  all.push_back(make_array("Float64", "Points", 3, points));
  all.push_back(make_array("Int64", "connectivity", 1, connectivity));
  all.push_back(make_array("Int64", "offsets", 1, offsets));
  std::vector<std::uint64_t> offset(all.size());
  std::uint64_t position = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    offset[i] = position;
    position += sizeof(std::uint64_t) + all[i].bytes.size();
  }
  const auto element = [&](std::size_t i) {
    return fmt::format("<DataArray {} format=\"appended\" offset=\"{}\"/>\n", all[i].attributes,
                       offset[i]);
  };
  std::string xml = fmt::format(
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"{}\" header_type=\"UInt64\">\n"
      "<PolyData>\n"
      "<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" "
      "NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n",
      std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian", n_points,
      std::string(cell_kind) == "Verts" ? offsets.size() : 0,
      std::string(cell_kind) == "Polys" ? offsets.size() : 0);
  if (!point_data.empty()) {
    xml += fmt::format("<PointData Scalars=\"{}\">\n", "radius");
    for (std::size_t i = 0; i < point_data.size(); ++i) xml += element(i);
    xml += "</PointData>\n";
  }
  const std::size_t p = point_data.size();
  xml += "<Points>\n" + element(p) + "</Points>\n";
  xml += fmt::format("<{}>\n", cell_kind) + element(p + 1) + element(p + 2) +
         fmt::format("</{}>\n", cell_kind);
  xml += "</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_";
  out.write(xml.data(), static_cast<std::streamsize>(xml.size()));
  for (const Array& a : all) {
    const std::uint64_t size = a.bytes.size();
    out.write(reinterpret_cast<const char*>(&size), sizeof size);
    out.write(a.bytes.data(), static_cast<std::streamsize>(a.bytes.size()));
  }
  const std::string tail = "\n</AppendedData>\n</VTKFile>\n";
  out.write(tail.data(), static_cast<std::streamsize>(tail.size()));
}

}  // namespace

void write_vtk_spheres(std::ostream& out, const PackingCsv& spheres) {
  const std::size_t n = spheres.centres.size();
  if (spheres.radii.size() != n || (!spheres.ids.empty() && spheres.ids.size() != n)) {
    throw std::invalid_argument(fmt::format("VTK spheres: {} centres but {} radii and {} ids", n,
                                            spheres.radii.size(), spheres.ids.size()));
  }
  std::vector<double> points;
  points.reserve(3 * n);
  for (const core::Vec3& c : spheres.centres) {
    points.push_back(c.x);
    points.push_back(c.y);
    points.push_back(c.z);
  }
  std::vector<double> diameters(n);
  std::vector<std::int64_t> ids(n);
  for (std::size_t i = 0; i < n; ++i) {
    diameters[i] = 2.0 * spheres.radii[i];
    ids[i] = spheres.ids.empty() ? static_cast<std::int64_t>(i) + 1 : spheres.ids[i];
  }
  const SphereTypes types = sphere_types(spheres.radii);
  std::vector<std::int32_t> classes(n);
  for (std::size_t i = 0; i < n; ++i) classes[i] = types.types[i] - 1;
  std::vector<std::int64_t> connectivity(n), offsets(n);
  for (std::size_t i = 0; i < n; ++i) {
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i) + 1;
  }
  write_polydata(out, points,
                 {make_array("Float64", "radius", 1, spheres.radii),
                  make_array("Float64", "diameter", 1, diameters), make_array("Int64", "id", 1, ids),
                  make_array("Int32", "size_class", 1, classes)},
                 "Verts", connectivity, offsets);
}

void write_vtk_surface(std::ostream& out, const SurfaceMesh& mesh) {
  std::vector<double> points;
  points.reserve(3 * mesh.vertices.size());
  for (const core::Vec3& v : mesh.vertices) {
    points.push_back(v.x);
    points.push_back(v.y);
    points.push_back(v.z);
  }
  std::vector<std::int64_t> connectivity, offsets;
  for (const auto& f : mesh.faces) {
    for (std::uint32_t v : f) connectivity.push_back(v);
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  }
  write_polydata(out, points, {}, "Polys", connectivity, offsets);
}

}  // namespace pebblepack::io
