#include "pebblepack/io/formats/xyzr_text.h"

#include <cmath>
#include <iterator>
#include <stdexcept>

#include <fmt/format.h>

#include "../text_fields.h"

namespace pebblepack::io {

void write_xyzr_text(std::ostream& out, const PackingCsv& spheres) {
  if (spheres.centres.size() != spheres.radii.size()) {
    throw std::invalid_argument(fmt::format("x y z r text: {} centres but {} radii",
                                            spheres.centres.size(), spheres.radii.size()));
  }
  fmt::memory_buffer buffer;
  auto it = std::back_inserter(buffer);
  fmt::format_to(it, "# x y z r\n");
  for (std::size_t i = 0; i < spheres.centres.size(); ++i) {
    const core::Vec3& c = spheres.centres[i];
    fmt::format_to(it, "{:.17g} {:.17g} {:.17g} {:.17g}\n", c.x, c.y, c.z, spheres.radii[i]);
    if (buffer.size() > (1u << 16)) {
      out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      buffer.clear();
    }
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

namespace {

/// The fields of `line` separated by blanks or commas.
std::vector<std::string_view> split_blanks(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  const auto separator = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && separator(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !separator(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

}  // namespace

PackingCsv read_xyzr_text(std::istream& in, const std::string& name) {
  PackingCsv result;
  std::string line;
  std::size_t number = 0;
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument(fmt::format("packing file '{}' line {}: {}", name, number, what));
  };
  while (std::getline(in, line)) {
    ++number;
    const std::string_view text = detail::trim(detail::strip_comment(line));
    if (text.empty()) continue;
    const std::vector<std::string_view> fields = split_blanks(text);
    if (fields.size() != 4) {
      fail(fmt::format("expected 4 numbers x y z r (got {} fields: '{}')", fields.size(), detail::excerpt(text)));
    }
    double v[4];
    for (std::size_t k = 0; k < 4; ++k) {
      const auto x = detail::parse_double(fields[k]);
      if (!x || !std::isfinite(*x)) {
        fail(fmt::format("'{}' is not a finite number", detail::excerpt(fields[k])));
      }
      v[k] = *x;
    }
    if (!(v[3] > 0.0)) fail(fmt::format("radius must be > 0 (got {})", fields[3]));
    result.ids.push_back(static_cast<std::int64_t>(result.ids.size()) + 1);
    result.centres.push_back({v[0], v[1], v[2]});
    result.radii.push_back(v[3]);
  }
  if (in.bad()) throw std::invalid_argument(fmt::format("packing file '{}': read error", name));
  if (result.radii.empty()) {
    throw std::invalid_argument(fmt::format("packing file '{}': no spheres", name));
  }
  return result;
}

PackingCsv read_packing_file(const std::filesystem::path& path) {
  std::ifstream in = detail::open_input(path, "packing file");
  // The first line that is neither blank nor a comment tells the formats apart.
  std::string line;
  bool numbers = false;
  while (std::getline(in, line)) {
    const std::string_view first = detail::trim(detail::strip_comment(line));
    if (first.empty()) continue;
    const std::vector<std::string_view> fields = split_blanks(first);
    numbers = !fields.empty();
    for (std::string_view f : fields) numbers = numbers && detail::parse_double(f).has_value();
    break;
  }
  in.clear();
  in.seekg(0);
  return numbers ? read_xyzr_text(in, path.string()) : read_packing_csv(in, path.string());
}

}  // namespace pebblepack::io
