#pragma once

#include <array>
#include <ostream>

#include "pebblepack/core/aabb.h"
#include "pebblepack/geometry/container.h"
#include "pebblepack/io/config/config.h"
#include "pebblepack/io/formats/packing_csv.h"

namespace pebblepack::io {

/// The simulation box of a DEM run of a packing.
struct DemBox {
  core::Aabb bounds;             ///< xlo..xhi, ylo..yhi, zlo..zhi
  std::array<bool, 3> periodic;  ///< the container's periodic axes ("p" boundaries)
};

/// The box enclosing `container` for `spheres`: along a periodic axis exactly the container's
/// period [lower, upper] of its bounding box; along a walled axis the container's bounding box
/// and every sphere (centre +- radius), widened on each side by a margin of the largest
/// diameter (at least 1e-3 of the largest extent), so that no centre lies outside.
DemBox dem_box(const geometry::Container& container, const PackingCsv& spheres);

/// Writes a LAMMPS data file for atom_style sphere (LAMMPS) / granular (LIGGGHTS), read by
/// read_data: N atoms, one atom type per io::sphere_types type, dem_box bounds, and the Atoms
/// section `id type diameter density x y z` (ids 1..N in order, density dem.density, numbers
/// with 17 significant digits). Along periodic axes the centres are wrapped into [lo, hi).
/// Throws std::invalid_argument for mismatched sizes.
void write_lammps_data(std::ostream& out, const PackingCsv& spheres,
                       const geometry::Container& container, const DemConfig& dem);

}  // namespace pebblepack::io
