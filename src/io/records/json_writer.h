#pragma once

// JSON output shared by summary.json and analysis.json (private to src/io).

#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "pebblepack/geometry/container.h"
#include "pebblepack/io/config/config.h"
#include "pebblepack/io/records/summary_json.h"

namespace pebblepack::io::detail {

/// A minimal JSON emitter: objects one member per line, arrays on one line. The caller is
/// trusted to nest correctly.
class JsonWriter {
 public:
  /// `document` names the file in the error thrown for a non-finite number.
  explicit JsonWriter(std::string document) : document_(std::move(document)) {}

  void begin_object() { open('{'); }
  void end_object() { close('}'); }
  void begin_array() { open('['); }
  void end_array() { close(']'); }

  void key(std::string_view name) {
    separate();
    text_ += json_string(name);
    text_ += ": ";
    after_key_ = true;
  }

  void value(std::string_view s) {
    separate();
    text_ += json_string(s);
  }
  void value(const char* s) { value(std::string_view(s)); }
  void value(std::uint64_t n) {
    separate();
    fmt::format_to(std::back_inserter(text_), "{}", n);
  }
  void value(double x, std::string_view name) {
    if (!std::isfinite(x)) {
      throw std::domain_error(fmt::format("{}: {} is not finite ({})", document_, name, x));
    }
    separate();
    fmt::format_to(std::back_inserter(text_), "{:.17g}", x);
  }

  void member(std::string_view name, std::string_view s) {
    key(name);
    value(s);
  }
  /// A member whose value is true or false (not an overload of member: a string literal would
  /// convert to bool before std::string_view).
  void flag(std::string_view name, bool b) {
    key(name);
    separate();
    text_ += b ? "true" : "false";
  }
  void member(std::string_view name, std::uint64_t n) {
    key(name);
    value(n);
  }
  void member(std::string_view name, double x) {
    key(name);
    value(x, name);
  }
  void member(std::string_view name, const std::vector<double>& xs) {
    key(name);
    begin_array();
    for (double x : xs) value(x, name);
    end_array();
  }
  void member(std::string_view name, const std::vector<std::string>& ss) {
    key(name);
    begin_array();
    for (const std::string& s : ss) value(s);
    end_array();
  }
  void member(std::string_view name, const std::vector<std::size_t>& ns) {
    key(name);
    begin_array();
    for (std::size_t n : ns) value(static_cast<std::uint64_t>(n));
    end_array();
  }

  /// The document, with a final newline.
  std::string finish() { return text_ + "\n"; }

 private:
  struct Level {
    bool object;
    bool empty = true;
  };

  void open(char bracket) {
    separate();
    text_ += bracket;
    levels_.push_back({bracket == '{'});
  }
  void close(char bracket) {
    const Level level = levels_.back();
    levels_.pop_back();
    if (level.object && !level.empty) newline();
    text_ += bracket;
  }
  /// Puts the comma and line break (objects) or space (arrays) before the next item.
  void separate() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (levels_.empty()) return;
    Level& level = levels_.back();
    if (!level.empty) text_ += level.object ? "," : ", ";
    if (level.object) newline();
    level.empty = false;
  }
  void newline() {
    text_ += '\n';
    text_.append(2 * levels_.size(), ' ');
  }

  std::string document_;
  std::string text_;
  std::vector<Level> levels_;
  bool after_key_ = false;
};

/// Names of the periodic axes of `container`, e.g. ["x", "y"].
std::vector<std::string> periodic_names(const geometry::Container& container);

/// The member "container": the shape, its keys as given in a config and its volume. `container`
/// is the container as given; a periodic box is written as its `box_edges` (the final edges of a
/// run; the container's own edges when null). `config` gives a mesh's file and scale.
void write_container(JsonWriter& json, const geometry::Container& container,
                     const ContainerConfig& config, const core::Vec3* box_edges = nullptr);

}  // namespace pebblepack::io::detail
