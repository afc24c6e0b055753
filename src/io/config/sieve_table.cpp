#include "pebblepack/io/config/sieve_table.h"

#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "../text_fields.h"

namespace pebblepack::io {

namespace {

constexpr double END_TOLERANCE = 1e-9;

}  // namespace

SieveTable read_sieve_table(std::istream& in, const std::string& name) {
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw std::invalid_argument(fmt::format("sieve table '{}' line {}: {}", name, line, what));
  };
  SieveTable table;
  std::optional<std::size_t> diameter_column;
  std::optional<std::size_t> fraction_column;
  bool percent = false;
  std::size_t field_count = 0;
  std::size_t last_line = 0;
  std::string fraction_name = "fraction_passing";
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const std::string_view content = detail::trim(detail::strip_comment(line));
    if (content.empty()) continue;
    const auto fields = detail::split_fields(content);
    if (field_count == 0) {
      field_count = fields.size();
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i] == "diameter") diameter_column = i;
        if (fields[i] == "fraction_passing" || fields[i] == "percent_passing") {
          if (fraction_column) {
            fail(number, "header names both 'fraction_passing' and 'percent_passing' (give one)");
          }
          fraction_column = i;
          percent = fields[i] == "percent_passing";
          fraction_name = std::string(fields[i]);
        }
      }
      if (!diameter_column || !fraction_column) {
        fail(number, fmt::format("header must name a 'diameter' column and a 'fraction_passing' "
                                 "(or 'percent_passing') column (columns: {})",
                                 detail::excerpt(detail::join(fields))));
      }
      continue;
    }
    if (fields.size() != field_count) {
      fail(number,
           fmt::format("expected {} comma-separated fields, found {}", field_count, fields.size()));
    }
    const std::string_view d_text = fields[*diameter_column];
    const std::string_view f_text = fields[*fraction_column];
    const auto d = detail::parse_double(d_text);
    if (!d) fail(number, fmt::format("diameter is not a number ('{}')", detail::excerpt(d_text)));
    const auto f = detail::parse_double(f_text);
    if (!f) fail(number, fmt::format("{} is not a number ('{}')", fraction_name, detail::excerpt(f_text)));
    if (!(*d > 0.0) || !std::isfinite(*d)) {
      fail(number, fmt::format("diameter must be a finite number > 0 (got {})", d_text));
    }
    if (!table.diameters.empty() && !(*d > table.diameters.back())) {
      fail(number, fmt::format("diameters must increase strictly (got {} after {})", d_text,
                               table.diameters.back()));
    }
    const double scale = percent ? 100.0 : 1.0;
    if (!(*f >= 0.0 && *f <= scale)) {
      fail(number, fmt::format("{} must lie in [0, {}] (got {})", fraction_name,
                               percent ? "100" : "1", f_text));
    }
    const double fraction = *f / scale;
    if (!table.fraction_passing.empty() && fraction < table.fraction_passing.back()) {
      fail(number, fmt::format("{} must not decrease (got {} after {})", fraction_name, f_text,
                               table.fraction_passing.back() * scale));
    }
    if (table.diameters.empty() && fraction > END_TOLERANCE) {
      fail(number, fmt::format("{} must be 0 at the first (smallest) diameter (got {})",
                               fraction_name, f_text));
    }
    table.diameters.push_back(*d);
    table.fraction_passing.push_back(fraction);
    last_line = number;
  }
  if (in.bad()) throw std::invalid_argument(fmt::format("sieve table '{}': read error", name));
  if (field_count == 0) {
    throw std::invalid_argument(fmt::format(
        "sieve table '{}': empty (expected a header naming 'diameter' and 'fraction_passing')",
        name));
  }
  if (table.diameters.size() < 2) {
    throw std::invalid_argument(fmt::format("sieve table '{}': needs at least 2 rows (got {})",
                                            name, table.diameters.size()));
  }
  if (table.fraction_passing.back() < 1.0 - END_TOLERANCE) {
    fail(last_line,
         fmt::format("{} must reach {} at the last (largest) diameter (got {})", fraction_name,
                     percent ? "100" : "1", table.fraction_passing.back() * (percent ? 100 : 1)));
  }
  table.fraction_passing.front() = 0.0;
  table.fraction_passing.back() = 1.0;
  return table;
}

SieveTable read_sieve_table(const std::filesystem::path& path) {
  std::ifstream in = detail::open_input(path, "sieve table");
  return read_sieve_table(in, path.string());
}

}  // namespace pebblepack::io
