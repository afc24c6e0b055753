#pragma once

#include <ostream>

#include "pebblepack/io/formats/container_surface.h"
#include "pebblepack/io/formats/packing_csv.h"

namespace pebblepack::io {

/// Writes `spheres` as VTK XML PolyData (.vtp; version 1.0, header_type UInt64, byte order of
/// the machine, appended raw binary data): one point (and one vertex cell) per sphere centre,
/// with point arrays "radius" and "diameter" (Float64), "id" (Int64) and "size_class" (Int32,
/// io::sphere_types type - 1, 0 for the largest). In ParaView: Glyph, sphere, scale by
/// "diameter", scale factor 1. Throws std::invalid_argument for mismatched sizes.
void write_vtk_spheres(std::ostream& out, const PackingCsv& spheres);

/// Writes `mesh` as VTK XML PolyData (.vtp, as write_vtk_spheres) with its triangles as
/// polygons: the container surface.
void write_vtk_surface(std::ostream& out, const SurfaceMesh& mesh);

}  // namespace pebblepack::io
