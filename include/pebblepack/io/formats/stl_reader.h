#pragma once

#include <filesystem>
#include <istream>
#include <string>

#include "pebblepack/geometry/triangle_mesh.h"

namespace pebblepack::io {

/// Reads a closed triangle mesh from an ASCII or binary STL file (told apart by content, not by
/// the first word alone), every coordinate multiplied by `scale` (> 0); vertices with identical
/// coordinates are merged. Throws std::invalid_argument naming the file and the defect (empty,
/// truncated, not STL, or the mesh validation of TriangleMesh).
geometry::TriangleMesh read_stl(const std::filesystem::path& path, double scale = 1.0);

/// As read_stl for a file, from the bytes of `in` (opened in binary mode); `name` names the
/// source in messages.
geometry::TriangleMesh read_stl(std::istream& in, const std::string& name, double scale = 1.0);

}  // namespace pebblepack::io
