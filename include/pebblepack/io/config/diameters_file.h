#pragma once

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

namespace pebblepack::io {

/// Reads a list of sphere diameters from `path`: either one diameter per line (blank lines and
/// `#` comments allowed) or a CSV file whose header names a `diameter` column (or an `r` column,
/// read as radii: diameter = 2r). Throws std::invalid_argument naming the file, the line and the
/// offending text.
std::vector<double> read_diameters_file(const std::filesystem::path& path);

/// As read_diameters_file, from a stream; `name` names the source in messages.
std::vector<double> read_diameters(std::istream& in, const std::string& name);

}  // namespace pebblepack::io
