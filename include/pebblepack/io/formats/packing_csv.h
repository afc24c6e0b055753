#pragma once

#include <cstdint>
#include <filesystem>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "pebblepack/core/vec3.h"
#include "pebblepack/packing/packing.h"

namespace pebblepack::io {

/// The spheres of a packing file: ids, centres and radii, index-aligned.
struct PackingCsv {
  std::vector<std::int64_t> ids;    ///< sphere ids as written (1..N for pebblepack's files)
  std::vector<core::Vec3> centres;  ///< sphere centres
  std::vector<double> radii;        ///< sphere radii
};

/// Writes `packing` as CSV: header `id,x,y,z,r`, ids from 1, every number with 17 significant
/// digits (exact round trip; identical input gives byte-identical output).
void write_packing_csv(std::ostream& out, const packing::Packing& packing);

/// Writes `packing` as CSV to `path` atomically (temporary file, then rename).
void write_packing_csv(const std::filesystem::path& path, const packing::Packing& packing);

/// Reads a packing CSV, finding the columns x, y, z, r (or diameter) and optionally id by name;
/// extra columns are ignored. `name` names the source in messages. Throws std::invalid_argument
/// naming the source, the line and the problem.
PackingCsv read_packing_csv(std::istream& in, const std::string& name);

/// Reads the packing CSV file `path` (see the stream overload).
PackingCsv read_packing_csv(const std::filesystem::path& path);

}  // namespace pebblepack::io
