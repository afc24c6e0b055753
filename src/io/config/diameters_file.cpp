#include "pebblepack/io/config/diameters_file.h"

#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "../text_fields.h"

namespace pebblepack::io {

namespace {

/// The column of a CSV header holding the diameters, and whether it holds radii instead.
struct SizeColumn {
  std::size_t index = 0;
  bool radius = false;
};

/// A first content line is a CSV header if it has several fields or is a lone column name.
bool is_header(std::string_view content) {
  const auto fields = detail::split_fields(content);
  return fields.size() > 1 || fields[0] == "diameter" || fields[0] == "r";
}

}  // namespace

std::vector<double> read_diameters(std::istream& in, const std::string& name) {
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw std::invalid_argument(fmt::format("diameters file '{}' line {}: {}", name, line, what));
  };
  std::vector<double> diameters;
  std::optional<SizeColumn> column;  // set when the file is a CSV table
  std::size_t field_count = 1;
  bool first_content = true;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const std::string_view content = detail::trim(detail::strip_comment(line));
    if (content.empty()) continue;
    if (first_content) {
      first_content = false;
      if (is_header(content)) {
        const auto fields = detail::split_fields(content);
        field_count = fields.size();
        for (std::size_t i = 0; i < fields.size(); ++i) {
          if (fields[i] == "diameter") column = SizeColumn{i, false};
        }
        for (std::size_t i = 0; i < fields.size() && !column; ++i) {
          if (fields[i] == "r") column = SizeColumn{i, true};
        }
        if (!column) {
          fail(number,
               fmt::format("header has no 'diameter' or 'r' column (columns: {})",
                           detail::excerpt(detail::join(fields))));
        }
        continue;
      }
    }
    std::string_view text = content;
    if (column) {
      const auto fields = detail::split_fields(content);
      if (fields.size() != field_count) {
        fail(number, fmt::format("expected {} comma-separated fields, found {}", field_count,
                                 fields.size()));
      }
      text = fields[column->index];
    }
    const auto value = detail::parse_double(text);
    if (!value) fail(number, fmt::format("not a number ('{}')", detail::excerpt(text)));
    const double diameter = column && column->radius ? 2.0 * *value : *value;
    if (!(diameter > 0.0) || !std::isfinite(diameter)) {
      fail(number, fmt::format("{} must be a finite number > 0 (got {})",
                               column && column->radius ? "r" : "diameter", text));
    }
    diameters.push_back(diameter);
  }
  if (in.bad()) throw std::invalid_argument(fmt::format("diameters file '{}': read error", name));
  if (diameters.empty()) {
    throw std::invalid_argument(fmt::format("diameters file '{}': no diameters found", name));
  }
  return diameters;
}

std::vector<double> read_diameters_file(const std::filesystem::path& path) {
  std::ifstream in = detail::open_input(path, "diameters file");
  return read_diameters(in, path.string());
}

}  // namespace pebblepack::io
