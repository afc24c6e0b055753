#include "pebblepack/io/config.h"

#include <toml++/toml.h>
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <unistd.h>

#include "pebblepack/core/random.h"
#include "pebblepack/geometry/annulus.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/geometry/sphere.h"
#include "pebblepack/geometry/triangle_mesh.h"
#include "pebblepack/io/diameters_file.h"
#include "pebblepack/io/sieve_table.h"
#include "pebblepack/io/stl_reader.h"
#include "pebblepack/packing/jodrey_tory.h"
#include "pebblepack/psd/continuous_distribution.h"
#include "pebblepack/psd/discrete_distribution.h"
#include "pebblepack/psd/distribution_summary.h"
#include "pebblepack/psd/sieve_distribution.h"
#include "pebblepack/psd/size_distribution.h"

namespace pebblepack::io {

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// The schema: every section and key a pack config may hold. Reserved keys are canonical names
// of DESIGN.md section 2 that this version does not accept yet; they get a specific message
// instead of "unknown key", and take part in did-you-mean suggestions.

struct KeySpec {
  std::string_view name;
  std::string_view reserved_reason;  // empty: supported
};

struct SectionSpec {
  std::string_view name;
  std::vector<KeySpec> keys;
};

constexpr std::string_view NOT_FOR_PERIODIC_BOX =
    "does not apply to container.shape = \"periodic_box\" (a periodic box is dimensionless: its "
    "edges follow from the final packing fraction)";

const std::vector<SectionSpec>& schema() {
  static const std::vector<SectionSpec> sections = {
      {"container",
       {{"shape", ""},
        {"radius", ""},
        {"height", ""},
        {"inner_radius", ""},
        {"outer_radius", ""},
        {"size", ""},
        {"periodic", ""},
        {"file", ""},
        {"scale", ""}}},
      {"particles",
       {{"count", ""},
        {"diameter", ""},
        {"distribution", ""},
        {"diameters", ""},
        {"volume_fractions", ""},
        {"number_fractions", ""},
        {"size_ratio", ""},
        {"large_volume_fraction", ""},
        {"min_diameter", ""},
        {"max_diameter", ""},
        {"mean_diameter", ""},
        {"std_diameter", ""},
        {"sieve_file", ""},
        {"diameters_file", ""},
        {"packing_fraction", ""}}},
      {"jodrey_tory",
       {{"contraction_rate", ""},
        {"move_exponent", ""},
        {"seed", ""},
        {"target_packing_fraction", ""}}},
      {"output",
       {{"directory", ""},
        {"formats", "is not supported yet (packing.csv and summary.json are always written)"}}},
  };
  return sections;
}

/// A container shape and the keys of [container] besides `shape` that it takes.
struct ShapeSpec {
  std::string_view name;
  std::vector<std::string_view> required;
  std::vector<std::string_view> optional;
};

const std::vector<ShapeSpec>& shapes() {
  static const std::vector<ShapeSpec> specs = {
      {"periodic_box", {}, {}},
      {"box", {"size"}, {"periodic"}},
      {"cylinder", {"radius", "height"}, {"periodic"}},
      {"annulus", {"inner_radius", "outer_radius", "height"}, {"periodic"}},
      {"sphere", {"radius"}, {}},
      {"mesh", {"file"}, {"scale"}},
  };
  return specs;
}

constexpr std::string_view SUPPORTED_DISTRIBUTIONS[] = {
    "mono", "binary", "discrete", "uniform", "normal", "lognormal", "sieve", "file"};

/// The keys of [particles] each distribution takes besides count, packing_fraction and
/// distribution (binary: in either of its two forms).
const std::vector<std::pair<std::string_view, std::vector<std::string_view>>>& distribution_keys() {
  static const std::vector<std::pair<std::string_view, std::vector<std::string_view>>> keys = {
      {"mono", {"diameter"}},
      {"binary",
       {"diameters", "volume_fractions", "diameter", "size_ratio", "large_volume_fraction"}},
      {"discrete", {"diameters", "volume_fractions", "number_fractions"}},
      {"uniform", {"min_diameter", "max_diameter"}},
      {"normal", {"mean_diameter", "std_diameter", "min_diameter", "max_diameter"}},
      {"lognormal", {"mean_diameter", "std_diameter", "min_diameter", "max_diameter"}},
      {"sieve", {"sieve_file"}},
      {"file", {"diameters_file"}},
  };
  return keys;
}

/// How far fractions may sum from 1.
constexpr double FRACTION_SUM_TOLERANCE = 1e-9;

/// The largest number of spheres: the engine indexes spheres with 32 bits.
constexpr std::int64_t MAX_COUNT = 0xfffffffe;

constexpr double PI = 3.14159265358979323846;

/// The largest number of distinct diameters from a file that summary.json lists one by one.
constexpr std::size_t MAX_LISTED_DIAMETERS = 64;

const SectionSpec* find_section(std::string_view name) {
  for (const SectionSpec& s : schema()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

const KeySpec* find_key(const SectionSpec& section, std::string_view name) {
  for (const KeySpec& k : section.keys) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

/// The candidate closest to `word` if it is close enough to be a likely typo.
std::optional<std::string> closest(std::string_view word,
                                   const std::vector<std::string>& candidates) {
  const std::size_t limit = std::min<std::size_t>(2, std::max<std::size_t>(1, word.size() / 3));
  std::optional<std::string> best;
  std::size_t best_distance = limit + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

std::string did_you_mean(const std::optional<std::string>& suggestion) {
  return suggestion ? fmt::format(" (did you mean '{}'?)", *suggestion) : std::string();
}

/// A suggestion for the unknown `key` (in `section`, or at the top level if `section` is null).
std::optional<std::string> suggest_key(const SectionSpec* section, std::string_view key) {
  if (section) {
    std::vector<std::string> own;
    for (const KeySpec& k : section->keys) own.emplace_back(k.name);
    if (auto best = closest(key, own)) return fmt::format("{}.{}", section->name, *best);
  }
  for (const SectionSpec& s : schema()) {
    if (&s != section && find_key(s, key)) return fmt::format("{}.{}", s.name, key);
  }
  std::vector<std::string> all;
  for (const SectionSpec& s : schema()) {
    if (&s == section) continue;
    for (const KeySpec& k : s.keys) all.emplace_back(k.name);
  }
  if (auto best = closest(key, all)) {
    for (const SectionSpec& s : schema()) {
      if (&s != section && find_key(s, *best)) return fmt::format("{}.{}", s.name, *best);
    }
  }
  return std::nullopt;
}

/// A value for messages, in TOML syntax: strings double-quoted, floats in their shortest exact
/// form (always with a '.' or exponent, so 10.0 is told apart from 10), shortened to one line.
std::string show(const toml::node& node) {
  std::string text;
  if (const auto* s = node.as_string()) {
    text = '"';
    for (char c : s->get()) {
      if (c == '"' || c == '\\') text += '\\';
      if (c == '\n') {
        text += "\\n";
      } else {
        text += c;
      }
    }
    text += '"';
  } else if (const auto* f = node.as_floating_point()) {
    text = fmt::format("{}", f->get());
    if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  } else if (const auto* i = node.as_integer()) {
    text = fmt::format("{}", i->get());
  } else if (const auto* b = node.as_boolean()) {
    text = b->get() ? "true" : "false";
  } else if (const auto* a = node.as_array()) {
    text = "[";
    for (std::size_t k = 0; k < a->size(); ++k) {
      if (k > 0) text += ", ";
      text += show(*a->get(k));
    }
    text += "]";
  } else if (node.is_table()) {
    text = "{...}";
  } else {
    std::ostringstream out;
    node.visit([&](const auto& n) { out << n; });
    text = out.str();
  }
  std::replace(text.begin(), text.end(), '\n', ' ');
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}

std::string list(const std::string_view* first, const std::string_view* last) {
  std::string text;
  for (auto it = first; it != last; ++it) {
    if (!text.empty()) text += ", ";
    text += *it;
  }
  return text;
}

std::string join(const std::vector<std::string>& items, std::string_view separator) {
  std::string text;
  for (const std::string& item : items) {
    if (!text.empty()) text += separator;
    text += item;
  }
  return text;
}

/// Parses one `--set section.key=value` override.
struct Override {
  std::string section;
  std::string key;
  std::unique_ptr<toml::table> holder;  // holds the parsed value under key "v"
};

bool is_bare_key(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

Override parse_override(const std::string& text) {
  const auto bad = [&]() {
    return std::invalid_argument(
        fmt::format("config: --set '{}' must have the form section.key=value", text));
  };
  const auto equals = text.find('=');
  if (equals == std::string::npos) throw bad();
  const auto trim = [](std::string s) {
    const auto first = s.find_first_not_of(" \t");
    const auto last = s.find_last_not_of(" \t");
    return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
  };
  const std::string name = trim(text.substr(0, equals));
  const std::string value = trim(text.substr(equals + 1));
  const auto dot = name.find('.');
  if (dot == std::string::npos) throw bad();
  Override result{name.substr(0, dot), name.substr(dot + 1), nullptr};
  if (!is_bare_key(result.section) || !is_bare_key(result.key)) throw bad();

  // The value is TOML if it parses as exactly one TOML value; anything else is a plain string,
  // so that `--set container.shape=periodic_box` needs no quotes.
  try {
    auto parsed =
        std::make_unique<toml::table>(toml::parse("v = " + value, std::string_view("--set")));
    if (parsed->size() == 1 && parsed->contains("v")) {
      result.holder = std::move(parsed);
      return result;
    }
  } catch (const toml::parse_error&) {
  }
  result.holder = std::make_unique<toml::table>();
  result.holder->insert("v", value);
  return result;
}

// ---------------------------------------------------------------------------------------------

/// An error the reader has already placed (file and line, or --set text).
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Validates a parsed config table and turns it into a PackConfig.
class ConfigReader {
 public:
  ConfigReader(toml::table table, fs::path source) : table_(std::move(table)), source_(source) {}

  void apply(const std::string& text) {
    Override o = parse_override(text);
    const std::string full = fmt::format("{}.{}", o.section, o.key);
    toml::node* section = table_.get(o.section);
    if (!section) {
      table_.insert(o.section, toml::table{});
      section = table_.get(o.section);
    }
    toml::table* t = section->as_table();
    if (!t) {
      throw std::invalid_argument(fmt::format("config --set '{}': '{}' in '{}' is not a table",
                                              text, o.section, source_.string()));
    }
    o.holder->get("v")->visit([&](const auto& value) { t->insert_or_assign(o.key, value); });
    overridden_[full] = text;
  }

  PackConfig read() {
    check_names();
    PackConfig config;
    config.source = source_;
    config.container = read_container();
    check_reserved();
    const Sampler sample = read_particles(config);
    config.jodrey_tory = read_jodrey_tory();
    if (sample) {
      core::RandomEngine engine =
          core::make_random_engine(config.jodrey_tory.seed, SIZE_DISTRIBUTION_STREAM);
      config.diameters = sample(engine);
    }
    if (const toml::node* n = find("output", "directory")) {
      const std::string dir = string_value("output.directory", *n);
      if (dir.empty()) fail("output.directory", n, "output.directory must not be empty");
      config.output_directory = dir;
    }
    return config;
  }

 private:
  /// Where `full_key` was given: the --set text or the config file and line.
  std::string where(const std::string& full_key, const toml::node* node) const {
    if (auto it = overridden_.find(full_key); it != overridden_.end()) {
      return fmt::format("config --set '{}'", it->second);
    }
    if (node && node->source().begin.line > 0) {
      return fmt::format("config '{}' line {}", source_.string(), node->source().begin.line);
    }
    return fmt::format("config '{}'", source_.string());
  }

  [[noreturn]] void fail(const std::string& full_key, const toml::node* node,
                         const std::string& message) const {
    throw ConfigError(fmt::format("{}: {}", where(full_key, node), message));
  }

  const toml::node* find(std::string_view section, std::string_view key) const {
    const toml::table* t = table_.get_as<toml::table>(section);
    return t ? t->get(key) : nullptr;
  }

  void check_names() const {
    for (const auto& [name, node] : table_) {
      const std::string section_name(name.str());
      const SectionSpec* section = find_section(section_name);
      const toml::table* t = node.as_table();
      if (!t) {
        if (section) {
          fail(section_name, &node,
               fmt::format("'{}' must be a table ([{}]) (got {})", section_name, section_name,
                           show(node)));
        }
        fail(section_name, &node,
             fmt::format("unknown key '{}'{}", section_name,
                         did_you_mean(suggest_key(nullptr, section_name))));
      }
      if (!section) {
        std::vector<std::string> names;
        for (const SectionSpec& s : schema()) names.emplace_back(s.name);
        // An unknown section introduced by --set is reported against that --set.
        std::string full = section_name;
        for (const auto& [key, text] : overridden_) {
          if (key.rfind(section_name + ".", 0) == 0) full = key;
        }
        fail(full, &node,
             fmt::format("unknown section '{}'{}", section_name,
                         did_you_mean(closest(section_name, names))));
      }
      for (const auto& [key_name, value] : *t) {
        const std::string key(key_name.str());
        if (!find_key(*section, key)) {
          const std::string full = fmt::format("{}.{}", section_name, key);
          std::string hint = did_you_mean(suggest_key(section, key));
          if (hint.empty()) {
            std::string valid;
            for (const KeySpec& k : section->keys) {
              if (!k.reserved_reason.empty()) continue;
              if (!valid.empty()) valid += ", ";
              valid += k.name;
            }
            hint = fmt::format(" (keys of [{}]: {})", section_name, valid);
          }
          fail(full, &value, fmt::format("unknown key '{}'{}", full, hint));
        }
      }
    }
  }

  void check_reserved() const {
    for (const SectionSpec& s : schema()) {
      for (const KeySpec& k : s.keys) {
        if (k.reserved_reason.empty()) continue;
        if (const toml::node* n = find(s.name, k.name)) {
          const std::string full = fmt::format("{}.{}", s.name, k.name);
          fail(full, n, fmt::format("{} {}", full, k.reserved_reason));
        }
      }
    }
  }

  // Typed access. Integers are accepted where a number is expected, not the other way round.

  double number_value(const std::string& full, const toml::node& n,
                      std::string_view expected = "a number") const {
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    if (const auto* f = n.as_floating_point()) return f->get();
    fail(full, &n,
         fmt::format("{} must be {} (got {}, {})", full, expected, show(n), type_name(n)));
  }

  std::int64_t integer_value(const std::string& full, const toml::node& n,
                             std::string_view expected = "an integer") const {
    if (const auto* i = n.as_integer()) return i->get();
    fail(full, &n,
         fmt::format("{} must be {} (got {}, {})", full, expected, show(n), type_name(n)));
  }

  std::string string_value(const std::string& full, const toml::node& n) const {
    if (const auto* s = n.as_string()) return s->get();
    fail(full, &n, fmt::format("{} must be a string (got {}, {})", full, show(n), type_name(n)));
  }

  /// A non-empty array of numbers.
  std::vector<double> numbers_array(const std::string& full, const toml::node& n) const {
    const toml::array* a = n.as_array();
    if (!a || a->empty()) {
      fail(full, &n,
           fmt::format("{} must be a non-empty array of numbers (got {})", full, show(n)));
    }
    std::vector<double> values;
    for (const toml::node& element : *a) {
      if (!element.is_number()) {
        fail(full, &n, fmt::format("{} must be an array of numbers (got {})", full, show(n)));
      }
      values.push_back(number_value(full, element));
    }
    return values;
  }

  /// An array of exactly `size` numbers.
  std::vector<double> numbers_value(const std::string& full, const toml::node& n,
                                    std::size_t size) const {
    const auto expected = fmt::format("an array of {} numbers", size);
    const toml::array* a = n.as_array();
    if (!a || a->size() != size) {
      fail(full, &n, fmt::format("{} must be {} (got {})", full, expected, show(n)));
    }
    std::vector<double> values;
    for (const toml::node& element : *a) {
      if (!element.is_number()) {
        fail(full, &n, fmt::format("{} must be {} (got {})", full, expected, show(n)));
      }
      values.push_back(number_value(full, element));
    }
    return values;
  }

  ContainerConfig read_container() const {
    std::vector<std::string> known;
    for (const ShapeSpec& spec : shapes()) known.emplace_back(spec.name);
    const toml::node* n = find("container", "shape");
    if (!n) {
      fail("container.shape", nullptr,
           fmt::format("container.shape is missing (supported: {})", join(known, ", ")));
    }
    const std::string shape = string_value("container.shape", *n);
    const auto spec = std::find_if(shapes().begin(), shapes().end(),
                                   [&](const ShapeSpec& s) { return s.name == shape; });
    if (spec == shapes().end()) {
      const auto hint = closest(shape, known);
      fail("container.shape", n,
           fmt::format("container.shape \"{}\" is not a known shape{}", shape,
                       hint ? fmt::format(" (did you mean \"{}\"?)", *hint)
                            : fmt::format(" (supported: {})", join(known, ", "))));
    }
    check_container_keys(*spec);

    ContainerConfig c;
    c.shape = shape;
    // The constructors check their values again; the config has named the key of every value
    // it checked itself, and anything left is reported against the shape.
    try {
      if (shape == "periodic_box") {
        c.container = std::make_shared<const geometry::PeriodicBox>();
      } else if (shape == "box") {
        const std::vector<double> size = box_size();
        c.container = std::make_shared<const geometry::Box>(core::Vec3{size[0], size[1], size[2]},
                                                            periodic_axes(*spec));
      } else if (shape == "cylinder") {
        const double radius = length("radius");
        const double height = length("height");
        c.container =
            std::make_shared<const geometry::Cylinder>(radius, height, periodic_axes(*spec)[2]);
      } else if (shape == "annulus") {
        const double inner = length("inner_radius");
        const double outer = length("outer_radius");
        const double height = length("height");
        if (!(inner < outer)) {
          fail("container.inner_radius", find("container", "inner_radius"),
               fmt::format("container.inner_radius must be < container.outer_radius (got {} and "
                           "{})",
                           show(*find("container", "inner_radius")),
                           show(*find("container", "outer_radius"))));
        }
        c.container = std::make_shared<const geometry::Annulus>(inner, outer, height,
                                                                periodic_axes(*spec)[2]);
      } else if (shape == "sphere") {
        c.container = std::make_shared<const geometry::Sphere>(length("radius"));
      } else {
        read_mesh(c);
      }
    } catch (const ConfigError&) {
      throw;
    } catch (const std::invalid_argument& e) {
      fail("container.shape", n, fmt::format("container.shape = \"{}\": {}", shape, e.what()));
    }
    return c;
  }

  /// Rejects keys of [container] that `spec` does not take and requires those it needs.
  void check_container_keys(const ShapeSpec& spec) const {
    const auto takes = [&](std::string_view key) {
      return std::find(spec.required.begin(), spec.required.end(), key) != spec.required.end() ||
             std::find(spec.optional.begin(), spec.optional.end(), key) != spec.optional.end();
    };
    std::vector<std::string> own(spec.required.begin(), spec.required.end());
    own.insert(own.end(), spec.optional.begin(), spec.optional.end());
    for (const KeySpec& k : find_section("container")->keys) {
      const toml::node* v = find("container", k.name);
      if (k.name == "shape" || !v || takes(k.name)) continue;
      const std::string full = fmt::format("container.{}", k.name);
      if (spec.name == "periodic_box")
        fail(full, v, fmt::format("{} {}", full, NOT_FOR_PERIODIC_BOX));
      fail(full, v,
           fmt::format("{} does not apply to container.shape = \"{}\" (its keys: {})", full,
                       spec.name, join(own, ", ")));
    }
    std::vector<std::string> needed(spec.required.begin(), spec.required.end());
    for (std::string_view key : spec.required) {
      if (!find("container", key)) {
        fail(fmt::format("container.{}", key), nullptr,
             fmt::format("container.{} is missing (container.shape = \"{}\" needs {})", key,
                         spec.name, join(needed, ", ")));
      }
    }
  }

  /// container.`key`: a finite number > 0.
  double length(std::string_view key) const {
    const std::string full = fmt::format("container.{}", key);
    const toml::node* v = find("container", key);
    const double x = number_value(full, *v, "a number > 0");
    if (!(x > 0.0) || !std::isfinite(x)) {
      fail(full, v, fmt::format("{} must be a finite number > 0 (got {})", full, show(*v)));
    }
    return x;
  }

  /// container.size: three finite numbers > 0.
  std::vector<double> box_size() const {
    const toml::node* v = find("container", "size");
    const std::vector<double> size = numbers_value("container.size", *v, 3);
    for (double x : size) {
      if (!(x > 0.0) || !std::isfinite(x)) {
        fail("container.size", v,
             fmt::format("container.size must hold 3 finite numbers > 0 (got {})", show(*v)));
      }
    }
    return size;
  }

  /// container.periodic: distinct axis names; cylinders and annuli wrap along z only.
  std::array<bool, 3> periodic_axes(const ShapeSpec& spec) const {
    std::array<bool, 3> axes = {false, false, false};
    const toml::node* v = find("container", "periodic");
    if (!v) return axes;
    const bool z_only = spec.name != "box";
    const auto bad = [&]() {
      fail("container.periodic", v,
           z_only ? fmt::format("container.periodic must be [] or [\"z\"] for container.shape = "
                                "\"{}\" (got {})",
                                spec.name, show(*v))
                  : fmt::format("container.periodic must be an array of distinct axis names "
                                "\"x\", \"y\", \"z\" (got {})",
                                show(*v)));
    };
    const toml::array* a = v->as_array();
    if (!a) bad();
    for (const toml::node& element : *a) {
      const auto* name = element.as_string();
      if (!name) bad();
      const std::string& axis = name->get();
      const int i = axis == "x" ? 0 : axis == "y" ? 1 : axis == "z" ? 2 : -1;
      if (i < 0 || axes[static_cast<std::size_t>(i)] || (z_only && i != 2)) bad();
      axes[static_cast<std::size_t>(i)] = true;
    }
    return axes;
  }

  /// container.file (relative to the config's folder) and container.scale: the STL mesh.
  void read_mesh(ContainerConfig& c) const {
    const toml::node* f = find("container", "file");
    const fs::path given = string_value("container.file", *f);
    if (given.empty()) fail("container.file", f, "container.file must not be empty");
    if (find("container", "scale")) c.scale = length("scale");
    c.file = given.is_absolute() ? given : source_.parent_path() / given;
    try {
      c.container = std::make_shared<const geometry::TriangleMesh>(read_stl(c.file, c.scale));
    } catch (const std::invalid_argument& e) {
      fail("container.file", f, fmt::format("container.file: {}", e.what()));
    } catch (const std::runtime_error& e) {  // filesystem errors
      fail("container.file", f, fmt::format("container.file: {}", e.what()));
    }
  }

  /// particles.count if given: an integer > 0.
  std::optional<std::size_t> read_count() const {
    const toml::node* n = find("particles", "count");
    if (!n) return std::nullopt;
    const std::int64_t count = integer_value("particles.count", *n, "an integer > 0");
    if (count <= 0) {
      fail("particles.count", n,
           fmt::format("particles.count must be an integer > 0 (got {})", show(*n)));
    }
    if (count > MAX_COUNT) {
      fail("particles.count", n,
           fmt::format("particles.count must be at most {} (got {})", MAX_COUNT, show(*n)));
    }
    if (count == 1) {
      fail("particles.count", n,
           "particles.count must be at least 2 (got 1): the Jodrey-Tory algorithm moves pairs of "
           "spheres");
    }
    return static_cast<std::size_t>(count);
  }

  double positive_diameter(const std::string& full, const toml::node& n,
                           const toml::node& shown) const {
    const double d = number_value(full, n, "a number > 0");
    if (!(d > 0.0) || !std::isfinite(d)) {
      fail(full, &shown, fmt::format("{} must be a finite number > 0 (got {})", full, show(shown)));
    }
    return d;
  }

  /// particles.packing_fraction if given: a number in (0, 1), for a container of fixed volume
  /// and without particles.count.
  std::optional<double> read_packing_fraction(const ContainerConfig& container,
                                              bool has_count) const {
    const toml::node* n = find("particles", "packing_fraction");
    if (!n) return std::nullopt;
    const std::string key = "particles.packing_fraction";
    if (container.container->scales_with_packing()) {
      fail(key, n,
           fmt::format("{} does not apply to container.shape = \"{}\" (a periodic box is "
                       "dimensionless, it has no volume to fill: give particles.count)",
                       key, container.shape));
    }
    if (has_count) {
      fail(key, n,
           fmt::format("{} cannot be combined with particles.count (give one of them: the "
                       "count follows from the packing fraction)",
                       key));
    }
    const double phi = number_value(key, *n, "a number in (0, 1)");
    if (!(phi > 0.0 && phi < 1.0)) {
      fail(key, n, fmt::format("{} must be a number in (0, 1) (got {})", key, show(*n)));
    }
    return phi;
  }

  /// N from particles.packing_fraction `phi`: the number of whole spheres of the requested
  /// sizes (mean volume `mean_volume`) that fill at most `phi` of the container,
  /// N = floor(phi V / mean_volume). Rounding down keeps the spheres at or above their requested
  /// size when a target packing fraction is then met (less than 1/(3N) relative, DESIGN.md
  /// section 1): for the paper's cylinder phi V / v = 8421.54 gives its N = 8421.
  std::size_t derived_count(double phi, const ContainerConfig& container, double mean_volume,
                            SizeDistributionConfig& psd) const {
    const std::string key = "particles.packing_fraction";
    const toml::node* n = find("particles", "packing_fraction");
    const double volume = container.container->volume();
    const double exact = phi * volume / mean_volume;
    // A relative 1e-12 absorbs rounding in the product, so that an exact whole count stays whole.
    const double whole = std::floor(exact * (1.0 + 1e-12));
    if (!std::isfinite(exact) || whole > static_cast<double>(MAX_COUNT)) {
      fail(key, n,
           fmt::format("{} = {} gives {:.6g} spheres in the container (volume {:.6g}), more than "
                       "the {} supported",
                       key, show(*n), exact, volume, MAX_COUNT));
    }
    if (whole < 2.0) {
      fail(key, n,
           fmt::format("{} = {} gives {} sphere{} in the container (volume {:.6g}, {:.6g} spheres "
                       "exactly): the Jodrey-Tory algorithm needs at least 2",
                       key, show(*n), whole, whole == 1.0 ? "" : "s", volume, exact));
    }
    psd.requested_packing_fraction = phi;
    return static_cast<std::size_t>(whole);
  }

  /// The diameters of a sampled distribution, drawn once the seed is known.
  using Sampler = std::function<std::vector<double>(core::RandomEngine&)>;

  /// particles.`key`, or null.
  const toml::node* particles_key(std::string_view key) const { return find("particles", key); }

  /// Reads [particles]: the distribution, its keys and the count. Sets config.diameters for the
  /// deterministic distributions and returns the sampler of a sampled one (empty otherwise).
  Sampler read_particles(PackConfig& config) const {
    const toml::node* diameter = particles_key("diameter");
    const toml::node* distribution = particles_key("distribution");
    const toml::node* file = particles_key("diameters_file");
    SizeDistributionConfig& psd = config.size_distribution;

    std::string kind;
    if (distribution) {
      kind = string_value("particles.distribution", *distribution);
      check_distribution_name(kind, distribution);
    } else if (file) {
      kind = "file";
    } else if (diameter) {
      kind = "mono";
    } else {
      fail("particles", nullptr,
           "[particles] needs the sphere sizes: diameter = D (equal spheres), distribution = "
           "\"binary\", \"discrete\", \"uniform\", \"normal\", \"lognormal\" or \"sieve\" with "
           "its keys, or diameters_file = \"PATH\"");
    }
    psd.kind = kind;
    if (kind == "file") {
      read_diameters_from_file(config);
      return {};
    }

    // N from particles.count, or from particles.packing_fraction and the distribution's mean
    // sphere volume; then the memory it needs. Read once the distribution's own keys are known
    // to be its own.
    const auto settle_count = [&](double mean_volume) {
      std::optional<std::size_t> count = read_count();
      const std::optional<double> packing =
          read_packing_fraction(config.container, count.has_value());
      if (!count && !packing) {
        fail("particles.count", nullptr,
             config.container.container && config.container.container->scales_with_packing()
                 ? "particles.count is missing (the number of spheres, an integer > 0)"
                 : "particles.count is missing (the number of spheres, an integer > 0; or give "
                   "particles.packing_fraction to derive it from the container volume)");
      }
      psd.mean_volume = mean_volume;
      if (packing) count = derived_count(*packing, config.container, mean_volume, psd);
      psd.count = *count;
      check_memory(*count, packing.has_value());
      return *count;
    };

    if (kind == "mono") {
      if (!diameter) {
        fail("particles.distribution", distribution,
             "particles.distribution = \"mono\" needs particles.diameter");
      }
      check_distribution_keys(kind, {"diameter"}, "diameter");
      const double d = positive_diameter("particles.diameter", *diameter, *diameter);
      const std::size_t n = settle_count(PI * d * d * d / 6.0);
      config.diameters = psd::equal_diameters(n, d);
      psd.diameters = {d};
      psd.counts = {n};
      psd.volume_fractions = {1.0};
      return {};
    }
    if (kind == "binary") {
      read_binary(config, settle_count);
      return {};
    }
    if (kind == "discrete") {
      read_discrete(config, settle_count);
      return {};
    }
    if (kind == "sieve") {
      check_distribution_keys(kind, {"sieve_file"}, "sieve_file");
      const toml::node* f = require_key(kind, "sieve_file", "particles.sieve_file = \"PATH\"");
      const fs::path given = string_value("particles.sieve_file", *f);
      if (given.empty()) fail("particles.sieve_file", f, "particles.sieve_file must not be empty");
      const fs::path resolved = given.is_absolute() ? given : source_.parent_path() / given;
      std::optional<psd::SieveDistribution> sieve;
      try {
        SieveTable table = read_sieve_table(resolved);
        sieve.emplace(std::move(table.diameters), std::move(table.fraction_passing));
      } catch (const std::invalid_argument& e) {
        fail("particles.sieve_file", f, fmt::format("particles.sieve_file: {}", e.what()));
      }
      psd.file = resolved;
      psd.sieve_diameters = sieve->diameters();
      psd.sieve_fraction_passing = sieve->fraction_passing();
      const std::size_t n = settle_count(sieve->mean_volume());
      return [sieve = *sieve, n](core::RandomEngine& engine) { return sieve.sample(n, engine); };
    }
    // uniform, normal, lognormal
    const psd::ContinuousDistribution continuous = read_continuous(kind, psd);
    const std::size_t n = settle_count(continuous.mean_volume());
    return [continuous, n](core::RandomEngine& engine) { return continuous.sample(n, engine); };
  }

  /// particles.diameters_file (kind "file"): the diameters as listed.
  void read_diameters_from_file(PackConfig& config) const {
    SizeDistributionConfig& psd = config.size_distribution;
    const toml::node* file = particles_key("diameters_file");
    if (!file) {
      fail("particles.distribution", particles_key("distribution"),
           "particles.distribution = \"file\" needs particles.diameters_file = \"PATH\"");
    }
    for (const KeySpec& k : find_section("particles")->keys) {
      if (k.name == "diameters_file" || k.name == "count" || k.name == "distribution") continue;
      if (const toml::node* other = particles_key(k.name)) {
        fail(fmt::format("particles.{}", k.name), other,
             fmt::format("particles.{} cannot be combined with particles.diameters_file", k.name));
      }
    }
    std::optional<std::size_t> count = read_count();
    const fs::path given = string_value("particles.diameters_file", *file);
    if (given.empty()) {
      fail("particles.diameters_file", file, "particles.diameters_file must not be empty");
    }
    const fs::path resolved = given.is_absolute() ? given : source_.parent_path() / given;
    config.diameters = read_diameters_file(resolved);
    if (config.diameters.size() < 2) {
      fail("particles.diameters_file", file,
           fmt::format("diameters file '{}' holds 1 diameter: the Jodrey-Tory algorithm needs "
                       "at least 2 spheres",
                       resolved.string()));
    }
    if (count && *count != config.diameters.size()) {
      fail("particles.count", particles_key("count"),
           fmt::format("particles.count = {} does not match the {} diameters in '{}'", *count,
                       config.diameters.size(), resolved.string()));
    }
    psd.file = resolved;
    psd.count = config.diameters.size();
    describe_file_sizes(config.diameters, psd);
  }

  /// distribution = "binary": either diameters = [d_L, d_S] with volume_fractions, or
  /// diameter (d_L) with size_ratio and large_volume_fraction.
  template <class SettleCount>
  void read_binary(PackConfig& config, const SettleCount& settle_count) const {
    SizeDistributionConfig& psd = config.size_distribution;
    const toml::node* distribution = particles_key("distribution");
    const toml::node* diameter = particles_key("diameter");
    const toml::node* ratio = particles_key("size_ratio");
    const toml::node* large = particles_key("large_volume_fraction");
    std::array<double, 2> d{};
    std::array<double, 2> phi{};
    if (ratio || large) {
      check_distribution_keys("binary", {"diameter", "size_ratio", "large_volume_fraction"},
                              "diameter, size_ratio, large_volume_fraction (or diameters, "
                              "volume_fractions)");
      if (!diameter || !ratio || !large) {
        fail("particles.distribution", distribution,
             "particles.distribution = \"binary\" by size ratio needs particles.diameter (the "
             "large diameter), particles.size_ratio (r_L / r_S > 1) and "
             "particles.large_volume_fraction (phi_L in [0, 1])");
      }
      d[0] = positive_diameter("particles.diameter", *diameter, *diameter);
      const double r = number_value("particles.size_ratio", *ratio, "a number > 1");
      if (!(r > 1.0) || !std::isfinite(r)) {
        fail("particles.size_ratio", ratio,
             fmt::format("particles.size_ratio must be a finite number > 1 (r_L / r_S, the large "
                         "over the small diameter) (got {})",
                         show(*ratio)));
      }
      phi[0] = number_value("particles.large_volume_fraction", *large, "a number in [0, 1]");
      if (!(phi[0] >= 0.0 && phi[0] <= 1.0)) {
        fail("particles.large_volume_fraction", large,
             fmt::format("particles.large_volume_fraction must be a number in [0, 1] (got {})",
                         show(*large)));
      }
      d[1] = d[0] / r;
      phi[1] = 1.0 - phi[0];
    } else {
      if (diameter) {
        fail("particles.diameter", diameter,
             "particles.diameter cannot be combined with particles.distribution = \"binary\" "
             "and particles.diameters (give particles.diameters = [d_large, d_small], or "
             "particles.diameter with particles.size_ratio and particles.large_volume_fraction)");
      }
      check_distribution_keys("binary", {"diameters", "volume_fractions"},
                              "diameters, volume_fractions (or diameter, size_ratio, "
                              "large_volume_fraction)");
      const toml::node* diameters = particles_key("diameters");
      const toml::node* fractions = particles_key("volume_fractions");
      if (!diameters || !fractions) {
        fail("particles.distribution", distribution,
             "particles.distribution = \"binary\" needs particles.diameters = [d_large, d_small] "
             "and particles.volume_fractions = [phi_large, phi_small] (or particles.diameter, "
             "particles.size_ratio and particles.large_volume_fraction)");
      }
      const std::vector<double> dv = numbers_value("particles.diameters", *diameters, 2);
      const std::vector<double> pv = numbers_value("particles.volume_fractions", *fractions, 2);
      for (std::size_t i = 0; i < 2; ++i) {
        if (!(dv[i] > 0.0) || !std::isfinite(dv[i])) {
          fail("particles.diameters", diameters,
               fmt::format("particles.diameters must hold finite numbers > 0 (got {})",
                           show(*diameters)));
        }
        if (!(pv[i] >= 0.0 && pv[i] <= 1.0)) {
          fail("particles.volume_fractions", fractions,
               fmt::format("particles.volume_fractions must each lie in [0, 1] (got {})",
                           show(*fractions)));
        }
      }
      if (dv[0] == dv[1]) {
        fail("particles.diameters", diameters,
             fmt::format("particles.diameters must be two different diameters (got {}); for "
                         "equal spheres give particles.diameter",
                         show(*diameters)));
      }
      if (std::abs(pv[0] + pv[1] - 1.0) > FRACTION_SUM_TOLERANCE) {
        fail("particles.volume_fractions", fractions,
             fmt::format("particles.volume_fractions must sum to 1 (got {}, sum {:.12g})",
                         show(*fractions), pv[0] + pv[1]));
      }
      const bool swap = dv[0] < dv[1];
      d = {dv[swap ? 1 : 0], dv[swap ? 0 : 1]};
      phi = {pv[swap ? 1 : 0], pv[swap ? 0 : 1]};
    }
    // Spheres of volume v_k holding the shares phi_k of the sphere volume have the mean volume
    // 1 / sum_k (phi_k / v_k).
    const double v_large = PI * d[0] * d[0] * d[0] / 6.0;
    const double v_small = PI * d[1] * d[1] * d[1] / 6.0;
    const std::size_t n = settle_count(1.0 / (phi[0] / v_large + phi[1] / v_small));
    config.diameters = psd::binary_diameters(n, d[0], d[1], phi[0]);
    const auto large_count = static_cast<std::size_t>(
        std::count(config.diameters.begin(), config.diameters.end(), d[0]));
    const double realised = psd::volume_fraction_at_least(config.diameters, d[0]);
    psd.diameters = {d[0], d[1]};
    psd.counts = {large_count, n - large_count};
    psd.requested_volume_fractions = {phi[0], phi[1]};
    psd.volume_fractions = {realised, 1.0 - realised};
    psd.size_ratio = d[0] / d[1];
  }

  /// distribution = "discrete": diameters with volume_fractions or number_fractions.
  template <class SettleCount>
  void read_discrete(PackConfig& config, const SettleCount& settle_count) const {
    SizeDistributionConfig& psd = config.size_distribution;
    const toml::node* distribution = particles_key("distribution");
    const toml::node* diameters = particles_key("diameters");
    const toml::node* volume = particles_key("volume_fractions");
    const toml::node* number = particles_key("number_fractions");
    check_distribution_keys("discrete", {"diameters", "volume_fractions", "number_fractions"},
                            "diameters, and volume_fractions or number_fractions");
    if (!diameters || (!volume && !number)) {
      fail("particles.distribution", distribution,
           "particles.distribution = \"discrete\" needs particles.diameters = [d_1, d_2, ...] and "
           "particles.volume_fractions or particles.number_fractions (one per diameter)");
    }
    if (volume && number) {
      fail("particles.number_fractions", number,
           "particles.number_fractions cannot be combined with particles.volume_fractions (give "
           "one of them)");
    }
    const std::vector<double> d = numbers_array("particles.diameters", *diameters);
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (!(d[i] > 0.0) || !std::isfinite(d[i])) {
        fail("particles.diameters", diameters,
             fmt::format("particles.diameters must hold finite numbers > 0 (got {})",
                         show(*diameters)));
      }
      for (std::size_t j = 0; j < i; ++j) {
        if (d[j] == d[i]) {
          fail("particles.diameters", diameters,
               fmt::format("particles.diameters must be distinct (got {} twice in {})",
                           show(*diameters->as_array()->get(i)), show(*diameters)));
        }
      }
    }
    const std::string key = volume ? "particles.volume_fractions" : "particles.number_fractions";
    const toml::node* fnode = volume ? volume : number;
    const std::vector<double> f = numbers_array(key, *fnode);
    if (f.size() != d.size()) {
      fail(key, fnode,
           fmt::format("{} must have one entry per diameter ({} in particles.diameters, got {})",
                       key, d.size(), show(*fnode)));
    }
    double sum = 0.0;
    for (double x : f) {
      if (!(x >= 0.0 && x <= 1.0)) {
        fail(key, fnode, fmt::format("{} must each lie in [0, 1] (got {})", key, show(*fnode)));
      }
      sum += x;
    }
    if (std::abs(sum - 1.0) > FRACTION_SUM_TOLERANCE) {
      fail(key, fnode,
           fmt::format("{} must sum to 1 (got {}, sum {:.12g})", key, show(*fnode), sum));
    }
    const psd::DiscreteDistribution discrete(
        d, f, volume ? psd::FractionBasis::volume : psd::FractionBasis::number);
    const std::size_t n = settle_count(discrete.mean_volume());
    psd.counts = discrete.counts(n);
    psd.diameters = discrete.diameters();
    config.diameters.clear();
    config.diameters.reserve(n);
    for (std::size_t k = 0; k < psd.counts.size(); ++k) {
      config.diameters.insert(config.diameters.end(), psd.counts[k], psd.diameters[k]);
    }
    (volume ? psd.requested_volume_fractions : psd.requested_number_fractions) =
        discrete.fractions();
    psd.volume_fractions = psd::class_volume_fractions(config.diameters, psd.diameters);
  }

  /// distribution = "uniform", "normal" or "lognormal": its keys, checked and named.
  psd::ContinuousDistribution read_continuous(const std::string& kind,
                                              SizeDistributionConfig& psd) const {
    const bool uniform = kind == "uniform";
    if (uniform) {
      check_distribution_keys(kind, {"min_diameter", "max_diameter"}, "min_diameter, max_diameter");
    } else {
      check_distribution_keys(kind,
                              {"mean_diameter", "std_diameter", "min_diameter", "max_diameter"},
                              "mean_diameter, std_diameter, min_diameter, max_diameter");
    }
    const toml::node* min = particles_key("min_diameter");
    const toml::node* max = particles_key("max_diameter");
    const toml::node* mean = particles_key("mean_diameter");
    const toml::node* std = particles_key("std_diameter");
    if (uniform) {
      require_key(kind, "min_diameter", "particles.min_diameter and particles.max_diameter");
      require_key(kind, "max_diameter", "particles.min_diameter and particles.max_diameter");
    } else {
      const std::string needs =
          "particles.mean_diameter and particles.std_diameter (and "
          "optionally particles.min_diameter, particles.max_diameter)";
      require_key(kind, "mean_diameter", needs);
      require_key(kind, "std_diameter", needs);
    }
    const auto bounded = [&](const char* key, const toml::node* n, bool zero_allowed) {
      const std::string full = fmt::format("particles.{}", key);
      const double x = number_value(full, *n, zero_allowed ? "a number >= 0" : "a number > 0");
      if (!(zero_allowed ? x >= 0.0 : x > 0.0) || !std::isfinite(x)) {
        fail(full, n,
             fmt::format("{} must be a finite number {} 0 (got {})", full,
                         zero_allowed ? ">=" : ">", show(*n)));
      }
      return x;
    };
    psd.min_diameter = min ? bounded("min_diameter", min, !uniform) : 0.0;
    psd.max_diameter =
        max ? bounded("max_diameter", max, false) : std::numeric_limits<double>::infinity();
    if (!(psd.max_diameter > psd.min_diameter)) {
      fail("particles.max_diameter", max,
           fmt::format("particles.max_diameter must be > particles.min_diameter (got {} and {})",
                       show(*max), min ? show(*min) : std::string("0")));
    }
    if (!uniform) {
      psd.mean_diameter = bounded("mean_diameter", mean, false);
      psd.std_diameter = bounded("std_diameter", std, false);
      if (!(psd.mean_diameter >= psd.min_diameter && psd.mean_diameter <= psd.max_diameter)) {
        fail("particles.mean_diameter", mean,
             fmt::format("particles.mean_diameter must lie in [particles.min_diameter, "
                         "particles.max_diameter] = [{}, {}] (got {})",
                         min ? show(*min) : std::string("0"), max ? show(*max) : std::string("inf"),
                         show(*mean)));
      }
    }
    try {
      if (uniform) return psd::ContinuousDistribution::uniform(psd.min_diameter, psd.max_diameter);
      if (kind == "normal") {
        return psd::ContinuousDistribution::normal(psd.mean_diameter, psd.std_diameter,
                                                   psd.min_diameter, psd.max_diameter);
      }
      return psd::ContinuousDistribution::lognormal(psd.mean_diameter, psd.std_diameter,
                                                    psd.min_diameter, psd.max_diameter);
    } catch (const std::invalid_argument& e) {
      fail("particles.distribution", particles_key("distribution"),
           fmt::format("particles.distribution = \"{}\": {}", kind, e.what()));
    }
  }

  /// particles.`key`, which distribution `kind` needs (`needs` says what it needs).
  const toml::node* require_key(const std::string& kind, std::string_view key,
                                const std::string& needs) const {
    const toml::node* n = particles_key(key);
    if (!n) {
      fail(fmt::format("particles.{}", key), particles_key("distribution"),
           fmt::format("particles.{} is missing (particles.distribution = \"{}\" needs {})", key,
                       kind, needs));
    }
    return n;
  }

  /// Rejects keys of [particles] that distribution `kind` does not take: besides count,
  /// packing_fraction and distribution, only `own` (listed as `own_text` in messages).
  void check_distribution_keys(const std::string& kind, std::vector<std::string_view> own,
                               const std::string& own_text) const {
    for (const KeySpec& k : find_section("particles")->keys) {
      if (k.name == "count" || k.name == "packing_fraction" || k.name == "distribution") continue;
      if (std::find(own.begin(), own.end(), k.name) != own.end()) continue;
      const toml::node* v = particles_key(k.name);
      if (!v) continue;
      const std::string full = fmt::format("particles.{}", k.name);
      if (kind == "mono") {
        // Equal spheres are often implied (no particles.distribution): name who takes the key.
        std::vector<std::string> takers;
        for (const auto& [name, keys] : distribution_keys()) {
          if (std::find(keys.begin(), keys.end(), k.name) != keys.end()) {
            takers.push_back(fmt::format("\"{}\"", name));
          }
        }
        fail(full, v,
             fmt::format("{} needs particles.distribution = {}", full, join(takers, " or ")));
      }
      fail(full, v,
           fmt::format("{} does not apply to particles.distribution = \"{}\" (its keys: {})", full,
                       kind, own_text));
    }
  }

  /// Refuses a count whose engine would not fit in the machine's physical memory.
  void check_memory(std::size_t count, bool derived) const {
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long page_size = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page_size <= 0) return;  // unknown: let the allocation decide
    const double physical = static_cast<double>(pages) * static_cast<double>(page_size);
    const double needed =
        static_cast<double>(count) * static_cast<double>(packing::JodreyTory::BYTES_PER_SPHERE);
    if (needed <= physical) return;
    constexpr double GIB = 1024.0 * 1024.0 * 1024.0;
    const std::string need = fmt::format("needs about {:.3g} GiB; this machine has {:.3g} GiB",
                                         needed / GIB, physical / GIB);
    if (derived) {
      const toml::node* n = particles_key("packing_fraction");
      fail("particles.packing_fraction", n,
           fmt::format("particles.packing_fraction = {} gives particles.count = {}, which {}",
                       show(*n), count, need));
    }
    fail("particles.count", particles_key("count"),
         fmt::format("particles.count = {} {}", count, need));
  }

  void check_distribution_name(const std::string& kind, const toml::node* n) const {
    const auto is = [&](std::string_view s) { return s == kind; };
    if (std::any_of(std::begin(SUPPORTED_DISTRIBUTIONS), std::end(SUPPORTED_DISTRIBUTIONS), is)) {
      return;
    }
    const std::string supported =
        list(std::begin(SUPPORTED_DISTRIBUTIONS), std::end(SUPPORTED_DISTRIBUTIONS));
    if (kind == "continuous") {
      fail("particles.distribution", n,
           "particles.distribution \"continuous\" is not a distribution name: give \"uniform\", "
           "\"normal\" or \"lognormal\"");
    }
    if (kind == "tabulated") {
      fail("particles.distribution", n,
           "particles.distribution \"tabulated\" is not a distribution name: give \"sieve\" (a "
           "table of the mass fraction passing) or \"file\" (a list of diameters)");
    }
    std::vector<std::string> known(std::begin(SUPPORTED_DISTRIBUTIONS),
                                   std::end(SUPPORTED_DISTRIBUTIONS));
    const auto hint = closest(kind, known);
    fail("particles.distribution", n,
         fmt::format("particles.distribution \"{}\" is not a known distribution{}", kind,
                     hint ? fmt::format(" (did you mean \"{}\"?)", *hint)
                          : fmt::format(" (supported: {})", supported)));
  }

  /// Distinct diameters of a file, largest first, with their counts and volume shares (only
  /// when there are few enough to list).
  static void describe_file_sizes(const std::vector<double>& diameters,
                                  SizeDistributionConfig& psd) {
    std::map<double, std::size_t, std::greater<>> histogram;
    for (double d : diameters) ++histogram[d];
    if (histogram.size() > MAX_LISTED_DIAMETERS) return;
    double total = 0.0;
    for (const auto& [d, n] : histogram) total += static_cast<double>(n) * d * d * d;
    for (const auto& [d, n] : histogram) {
      psd.diameters.push_back(d);
      psd.counts.push_back(n);
      psd.volume_fractions.push_back(static_cast<double>(n) * d * d * d / total);
    }
  }

  packing::JodreyToryParameters read_jodrey_tory() const {
    packing::JodreyToryParameters p;
    if (const toml::node* n = find("jodrey_tory", "contraction_rate")) {
      const std::string key = "jodrey_tory.contraction_rate";
      p.contraction_rate = number_value(key, *n, "a number in (0, 1)");
      if (!(p.contraction_rate > 0.0 && p.contraction_rate < 1.0)) {
        fail(key, n, fmt::format("{} must be a number in (0, 1) (got {})", key, show(*n)));
      }
    }
    if (const toml::node* n = find("jodrey_tory", "move_exponent")) {
      const std::string key = "jodrey_tory.move_exponent";
      const std::int64_t m = integer_value(key, *n, "one of the integers 0, 1, 2, 3");
      if (m < 0 || m > 3) {
        fail(key, n,
             fmt::format("{} must be one of the integers 0, 1, 2, 3 (got {})", key, show(*n)));
      }
      p.move_exponent = static_cast<int>(m);
    }
    if (const toml::node* n = find("jodrey_tory", "seed")) {
      const std::string key = "jodrey_tory.seed";
      const std::int64_t s = integer_value(key, *n, "an integer >= 0");
      if (s < 0) fail(key, n, fmt::format("{} must be an integer >= 0 (got {})", key, show(*n)));
      p.seed = static_cast<std::uint64_t>(s);
    }
    if (const toml::node* n = find("jodrey_tory", "target_packing_fraction")) {
      const std::string key = "jodrey_tory.target_packing_fraction";
      p.target_packing_fraction = number_value(key, *n, "a number in (0, 1)");
      if (!(p.target_packing_fraction > 0.0 && p.target_packing_fraction < 1.0)) {
        fail(key, n, fmt::format("{} must be a number in (0, 1) (got {})", key, show(*n)));
      }
    }
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      fail("jodrey_tory", nullptr, e.what());
    }
    return p;
  }

  toml::table table_;
  fs::path source_;
  std::map<std::string, std::string> overridden_;  // full key -> the --set text that gave it
};

}  // namespace

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
    }
  }
  return row[b.size()];
}

PackConfig parse_pack_config(std::string_view text, const fs::path& source,
                             const std::vector<std::string>& overrides) {
  toml::table table;
  try {
    table = toml::parse(text, source.string());
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(fmt::format("config '{}' line {}, column {}: {}", source.string(),
                                            e.source().begin.line, e.source().begin.column,
                                            e.description()));
  }
  ConfigReader reader(std::move(table), source);
  for (const std::string& o : overrides) reader.apply(o);
  PackConfig config = reader.read();
  config.overrides = overrides;
  return config;
}

PackConfig read_pack_config(const fs::path& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw std::invalid_argument(
        fmt::format("config '{}': cannot open (is a directory)", path.string()));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::invalid_argument(
        fmt::format("config '{}': cannot open ({})", path.string(), std::strerror(errno)));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw std::invalid_argument(fmt::format("config '{}': read error", path.string()));
  }
  return parse_pack_config(text.str(), path, overrides);
}

}  // namespace pebblepack::io
