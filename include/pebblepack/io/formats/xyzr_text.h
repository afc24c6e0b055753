#pragma once

#include <filesystem>
#include <istream>
#include <ostream>
#include <string>

#include "pebblepack/io/formats/packing_csv.h"

namespace pebblepack::io {

/// Writes `spheres` as plain text, one sphere a line `x y z r` (17 significant digits), after
/// one comment line `# x y z r`: what Yade's ymport.text reads.
void write_xyzr_text(std::ostream& out, const PackingCsv& spheres);

/// Reads plain `x y z r` text: one sphere a line, four numbers separated by blanks (spaces,
/// tabs) or commas; blank lines and `#` comments skipped. Ids are 1..N in order. `name` names
/// the source in messages. Throws std::invalid_argument naming the source, the line and the
/// problem (wrong number of fields, not a number, radius not finite and > 0, no spheres).
PackingCsv read_xyzr_text(std::istream& in, const std::string& name);

/// Reads a packing file, our CSV (first non-comment line a header naming columns, e.g.
/// `id,x,y,z,r`) or `x y z r` text (first non-comment line four numbers), told apart by that
/// line. Throws std::invalid_argument naming the file and the problem.
PackingCsv read_packing_file(const std::filesystem::path& path);

}  // namespace pebblepack::io
