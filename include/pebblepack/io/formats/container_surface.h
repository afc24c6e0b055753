#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "pebblepack/core/vec3.h"
#include "pebblepack/geometry/container.h"

namespace pebblepack::io {

/// A triangulated surface: shared vertices and triangles of vertex indices.
struct SurfaceMesh {
  std::vector<core::Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> faces;
};

/// The walls of `container` as triangles, oriented with normals pointing away from the packing
/// region. Curved walls never cut into the region: a cylinder's or an annulus's outer wall is
/// the circumscribed prism of `segments` sides (vertices at R / cos(pi / segments)), an
/// annulus's inner wall the inscribed one (vertices at R_i), a sphere an icosahedron refined
/// until its edges are about 2 pi R / `segments` and pushed out until every face lies at
/// distance >= R from the centre. Cylinders and annuli have their end caps unless periodic
/// along z; boxes (periodic or not) are their 12 triangles; a mesh is its own triangles.
/// Throws std::invalid_argument if `segments` < 3 or the container is of an unknown kind.
SurfaceMesh container_surface(const geometry::Container& container, std::size_t segments = 96);

/// Writes `mesh` as an ASCII STL solid named `name` (normals from the vertex order).
void write_ascii_stl(std::ostream& out, const SurfaceMesh& mesh, const std::string& name);

}  // namespace pebblepack::io
