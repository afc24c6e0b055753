#pragma once

// Small text helpers shared by the io readers (private to src/io).

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <fmt/format.h>

namespace pebblepack::io::detail {

/// `path` opened for reading, or std::invalid_argument "<what> '<path>': cannot open (reason)".
inline std::ifstream open_input(const std::filesystem::path& path, const char* what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw std::invalid_argument(
        fmt::format("{} '{}': cannot open (is a directory)", what, path.string()));
  }
  std::ifstream in(path);
  if (!in) {
    throw std::invalid_argument(
        fmt::format("{} '{}': cannot open ({})", what, path.string(), std::strerror(errno)));
  }
  return in;
}

/// `text` as an error message may quote it: at most `limit` characters (then "... (N
/// characters)"), bytes that are not printable ASCII shown as \xNN, so that a message about a
/// damaged file stays one short line.
inline std::string excerpt(std::string_view text, std::size_t limit = 60) {
  std::string shown;
  for (std::size_t i = 0; i < text.size() && i < limit; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      shown.push_back(static_cast<char>(c));
    } else {
      shown += fmt::format("\\x{:02x}", c);
    }
  }
  if (text.size() > limit) shown += fmt::format("... ({} characters)", text.size());
  return shown;
}

/// `text` without leading and trailing blanks (spaces, tabs, CR).
inline std::string_view trim(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  return text;
}

/// `line` without a `#` comment.
inline std::string_view strip_comment(std::string_view line) {
  const auto hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

/// The comma-separated fields of `line`, each trimmed (no quoting).
inline std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

/// The whole of `text` read as a decimal floating-point number (an optional leading '+' is
/// allowed), or nothing. Reads exactly what `{:.17g}` writes (correctly rounded).
inline std::optional<double> parse_double(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

/// The whole of `text` read as a decimal integer, or nothing.
inline std::optional<long long> parse_integer(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  long long value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

/// The fields separated by ", " (for messages listing the columns found).
inline std::string join(const std::vector<std::string_view>& fields) {
  std::string joined;
  for (const auto& f : fields) {
    if (!joined.empty()) joined += ", ";
    joined += f;
  }
  return joined;
}

}  // namespace pebblepack::io::detail
