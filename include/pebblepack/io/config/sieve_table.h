#pragma once

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

namespace pebblepack::io {

/// A sieve analysis as read from a file: cumulative mass fraction passing at each diameter.
struct SieveTable {
  std::vector<double> diameters;         ///< sieve diameters, strictly increasing
  std::vector<double> fraction_passing;  ///< mass fraction passing, 0 at the first, 1 at the last
};

/// Reads a sieve table from the CSV file `path`. The first content line is a header naming a
/// `diameter` column and either a `fraction_passing` column (fractions in [0, 1]) or a
/// `percent_passing` column (percentages in [0, 100], divided by 100); other columns are ignored.
/// `#` starts a comment; blank lines are skipped. Rules: at least 2 rows, diameters finite > 0
/// and strictly increasing, fractions non-decreasing from 0 at the first row to 1 at the last
/// (within 1e-9; 1e-7 for percentages). Throws std::invalid_argument naming the file, the line,
/// the rule and the offending text.
SieveTable read_sieve_table(const std::filesystem::path& path);

/// As read_sieve_table, from a stream; `name` names the source in messages.
SieveTable read_sieve_table(std::istream& in, const std::string& name);

}  // namespace pebblepack::io
