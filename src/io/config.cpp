#include "pebblepack/io/config.h"

#include <toml++/toml.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "pebblepack/io/diameters_file.h"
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
        {"radius", NOT_FOR_PERIODIC_BOX},
        {"height", NOT_FOR_PERIODIC_BOX},
        {"inner_radius", NOT_FOR_PERIODIC_BOX},
        {"outer_radius", NOT_FOR_PERIODIC_BOX},
        {"size", NOT_FOR_PERIODIC_BOX},
        {"periodic", NOT_FOR_PERIODIC_BOX},
        {"file", NOT_FOR_PERIODIC_BOX},
        {"scale", NOT_FOR_PERIODIC_BOX}}},
      {"particles",
       {{"count", ""},
        {"diameter", ""},
        {"distribution", ""},
        {"diameters", ""},
        {"volume_fractions", ""},
        {"diameters_file", ""},
        {"packing_fraction", "is not supported yet (give particles.count)"}}},
      {"jodrey_tory",
       {{"contraction_rate", ""},
        {"move_exponent", ""},
        {"seed", ""},
        {"target_packing_fraction", "is not supported yet"}}},
      {"output",
       {{"directory", ""},
        {"formats", "is not supported yet (packing.csv and summary.json are always written)"}}},
  };
  return sections;
}

constexpr std::string_view SUPPORTED_SHAPES[] = {"periodic_box"};
constexpr std::string_view PLANNED_SHAPES[] = {"box", "cylinder", "annulus", "sphere", "mesh"};
constexpr std::string_view SUPPORTED_DISTRIBUTIONS[] = {"mono", "binary"};
constexpr std::string_view PLANNED_DISTRIBUTIONS[] = {"discrete", "continuous", "tabulated"};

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
    read_particles(config);
    config.jodrey_tory = read_jodrey_tory();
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
    throw std::invalid_argument(fmt::format("{}: {}", where(full_key, node), message));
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
    const toml::node* n = find("container", "shape");
    if (!n) {
      fail("container.shape", nullptr, "container.shape is missing (supported: \"periodic_box\")");
    }
    const std::string shape = string_value("container.shape", *n);
    const auto is = [&](std::string_view s) { return s == shape; };
    if (std::any_of(std::begin(SUPPORTED_SHAPES), std::end(SUPPORTED_SHAPES), is)) {
      return ContainerConfig{shape, nullptr, {}, 1.0};
    }
    const std::string supported = list(std::begin(SUPPORTED_SHAPES), std::end(SUPPORTED_SHAPES));
    if (std::any_of(std::begin(PLANNED_SHAPES), std::end(PLANNED_SHAPES), is)) {
      fail("container.shape", n,
           fmt::format("container.shape \"{}\" is not supported yet (supported: {})", shape,
                       supported));
    }
    std::vector<std::string> known(std::begin(SUPPORTED_SHAPES), std::end(SUPPORTED_SHAPES));
    known.insert(known.end(), std::begin(PLANNED_SHAPES), std::end(PLANNED_SHAPES));
    const auto hint = closest(shape, known);
    fail("container.shape", n,
         fmt::format("container.shape \"{}\" is not a known shape{}", shape,
                     hint ? fmt::format(" (did you mean \"{}\"?)", *hint)
                          : fmt::format(" (supported: {})", supported)));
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
    constexpr std::int64_t MAX_COUNT = 0xfffffffe;  // the engine indexes spheres with 32 bits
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

  void read_particles(PackConfig& config) const {
    const toml::node* diameter = find("particles", "diameter");
    const toml::node* distribution = find("particles", "distribution");
    const toml::node* diameters = find("particles", "diameters");
    const toml::node* fractions = find("particles", "volume_fractions");
    const toml::node* file = find("particles", "diameters_file");
    const std::optional<std::size_t> count = read_count();
    SizeDistributionConfig& psd = config.size_distribution;

    if (file) {
      for (const auto& [other, name] :
           {std::pair{diameter, "diameter"}, std::pair{distribution, "distribution"},
            std::pair{diameters, "diameters"}, std::pair{fractions, "volume_fractions"}}) {
        if (other) {
          fail(fmt::format("particles.{}", name), other,
               fmt::format("particles.{} cannot be combined with particles.diameters_file", name));
        }
      }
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
        fail("particles.count", find("particles", "count"),
             fmt::format("particles.count = {} does not match the {} diameters in '{}'", *count,
                         config.diameters.size(), resolved.string()));
      }
      psd.kind = "file";
      psd.file = resolved;
      psd.count = config.diameters.size();
      describe_file_sizes(config.diameters, psd);
      return;
    }

    std::string kind = "mono";
    if (distribution) {
      kind = string_value("particles.distribution", *distribution);
      check_distribution_name(kind, distribution);
    } else if (!diameter) {
      fail("particles", nullptr,
           "[particles] needs the sphere sizes: diameter = D (equal spheres), distribution = "
           "\"binary\" with diameters and volume_fractions, or diameters_file = \"PATH\"");
    }
    if (!count) {
      fail("particles.count", nullptr,
           "particles.count is missing (the number of spheres, an integer > 0)");
    }
    psd.kind = kind;
    psd.count = *count;

    if (kind == "mono") {
      if (!diameter) {
        fail("particles.distribution", distribution,
             "particles.distribution = \"mono\" needs particles.diameter");
      }
      for (const auto& [other, name] :
           {std::pair{diameters, "diameters"}, std::pair{fractions, "volume_fractions"}}) {
        if (other) {
          fail(fmt::format("particles.{}", name), other,
               fmt::format("particles.{} needs particles.distribution = \"binary\"", name));
        }
      }
      const double d = positive_diameter("particles.diameter", *diameter, *diameter);
      config.diameters = psd::equal_diameters(*count, d);
      psd.diameters = {d};
      psd.counts = {*count};
      psd.volume_fractions = {1.0};
      return;
    }

    // Binary mixture.
    if (diameter) {
      fail("particles.diameter", diameter,
           "particles.diameter cannot be combined with particles.distribution = \"binary\" "
           "(give particles.diameters = [d_large, d_small])");
    }
    if (!diameters || !fractions) {
      fail("particles.distribution", distribution,
           "particles.distribution = \"binary\" needs particles.diameters = [d_large, d_small] "
           "and particles.volume_fractions = [phi_large, phi_small]");
    }
    std::vector<double> d = numbers_value("particles.diameters", *diameters, 2);
    std::vector<double> phi = numbers_value("particles.volume_fractions", *fractions, 2);
    for (std::size_t i = 0; i < 2; ++i) {
      if (!(d[i] > 0.0) || !std::isfinite(d[i])) {
        fail("particles.diameters", diameters,
             fmt::format("particles.diameters must hold finite numbers > 0 (got {})",
                         show(*diameters)));
      }
      if (!(phi[i] >= 0.0 && phi[i] <= 1.0)) {
        fail("particles.volume_fractions", fractions,
             fmt::format("particles.volume_fractions must each lie in [0, 1] (got {})",
                         show(*fractions)));
      }
    }
    if (d[0] == d[1]) {
      fail("particles.diameters", diameters,
           fmt::format("particles.diameters must be two different diameters (got {}); for equal "
                       "spheres give particles.diameter",
                       show(*diameters)));
    }
    if (std::abs(phi[0] + phi[1] - 1.0) > 1e-9) {
      fail("particles.volume_fractions", fractions,
           fmt::format("particles.volume_fractions must sum to 1 (got {}, sum {:.12g})",
                       show(*fractions), phi[0] + phi[1]));
    }
    if (d[0] < d[1]) {
      std::swap(d[0], d[1]);
      std::swap(phi[0], phi[1]);
    }
    config.diameters = psd::binary_diameters(*count, d[0], d[1], phi[0]);
    const auto large = static_cast<std::size_t>(
        std::count(config.diameters.begin(), config.diameters.end(), d[0]));
    const double realised = psd::volume_fraction_at_least(config.diameters, d[0]);
    psd.diameters = d;
    psd.counts = {large, *count - large};
    psd.requested_volume_fractions = phi;
    psd.volume_fractions = {realised, 1.0 - realised};
  }

  void check_distribution_name(const std::string& kind, const toml::node* n) const {
    const auto is = [&](std::string_view s) { return s == kind; };
    if (std::any_of(std::begin(SUPPORTED_DISTRIBUTIONS), std::end(SUPPORTED_DISTRIBUTIONS), is)) {
      return;
    }
    const std::string supported =
        list(std::begin(SUPPORTED_DISTRIBUTIONS), std::end(SUPPORTED_DISTRIBUTIONS));
    if (std::any_of(std::begin(PLANNED_DISTRIBUTIONS), std::end(PLANNED_DISTRIBUTIONS), is)) {
      fail("particles.distribution", n,
           fmt::format("particles.distribution \"{}\" is not supported yet (supported: {}; or "
                       "give particles.diameters_file)",
                       kind, supported));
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
