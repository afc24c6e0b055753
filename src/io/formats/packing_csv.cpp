#include "pebblepack/io/formats/packing_csv.h"

#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "pebblepack/io/atomic_file.h"
#include "../text_fields.h"

namespace pebblepack::io {

void write_packing_csv(std::ostream& out, const packing::Packing& packing) {
  if (packing.centres.size() != packing.radii.size()) {
    throw std::invalid_argument(fmt::format("packing CSV: {} centres but {} radii",
                                            packing.centres.size(), packing.radii.size()));
  }
  fmt::memory_buffer buffer;
  auto it = std::back_inserter(buffer);
  fmt::format_to(it, "id,x,y,z,r\n");
  for (std::size_t i = 0; i < packing.centres.size(); ++i) {
    const core::Vec3& c = packing.centres[i];
    fmt::format_to(it, "{},{:.17g},{:.17g},{:.17g},{:.17g}\n", i + 1, c.x, c.y, c.z,
                   packing.radii[i]);
    if (buffer.size() > (1u << 16)) {
      out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      buffer.clear();
    }
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

void write_packing_csv(const std::filesystem::path& path, const packing::Packing& packing) {
  write_file_atomically(path, [&](std::ostream& out) { write_packing_csv(out, packing); });
}

PackingCsv read_packing_csv(std::istream& in, const std::string& name) {
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw std::invalid_argument(fmt::format("packing file '{}' line {}: {}", name, line, what));
  };
  std::string line;
  if (!std::getline(in, line)) {
    throw std::invalid_argument(fmt::format("packing file '{}': empty (no header line)", name));
  }
  std::vector<std::string> header;  // copied: `line` is reused for the rows
  for (std::string_view field : detail::split_fields(line)) header.emplace_back(field);
  const std::string header_line(detail::trim(line));
  const auto find = [&](std::string_view column) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == column) return i;
    }
    return std::nullopt;
  };
  const auto require = [&](std::string_view column) {
    const auto index = find(column);
    if (!index) fail(1, fmt::format("no '{}' column in the header '{}'", column, detail::excerpt(header_line)));
    return *index;
  };
  const std::size_t x = require("x");
  const std::size_t y = require("y");
  const std::size_t z = require("z");
  const std::optional<std::size_t> r = find("r");
  const std::optional<std::size_t> diameter = find("diameter");
  if (!r && !diameter) {
    fail(1, fmt::format("no 'r' (or 'diameter') column in the header '{}'", detail::excerpt(header_line)));
  }
  const std::optional<std::size_t> id = find("id");
  const std::size_t field_count = header.size();

  PackingCsv result;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (detail::trim(line).empty()) continue;
    const auto fields = detail::split_fields(line);
    if (fields.size() != field_count) {
      fail(number, fmt::format("expected {} fields, found {}", field_count, fields.size()));
    }
    const auto number_in = [&](std::size_t column) {
      const auto value = detail::parse_double(fields[column]);
      if (!value) {
        fail(number,
             fmt::format("column '{}': not a number ('{}')", detail::excerpt(header[column]), detail::excerpt(fields[column])));
      }
      return *value;
    };
    std::int64_t sphere_id = static_cast<std::int64_t>(result.ids.size()) + 1;
    if (id) {
      const auto value = detail::parse_integer(fields[*id]);
      if (!value) fail(number, fmt::format("column 'id': not an integer ('{}')", detail::excerpt(fields[*id])));
      sphere_id = *value;
    }
    result.ids.push_back(sphere_id);
    result.centres.push_back({number_in(x), number_in(y), number_in(z)});
    result.radii.push_back(r ? number_in(*r) : 0.5 * number_in(*diameter));
  }
  if (in.bad()) throw std::invalid_argument(fmt::format("packing file '{}': read error", name));
  return result;
}

PackingCsv read_packing_csv(const std::filesystem::path& path) {
  std::ifstream in = detail::open_input(path, "packing file");
  return read_packing_csv(in, path.string());
}

}  // namespace pebblepack::io
