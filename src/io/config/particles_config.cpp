#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <unistd.h>

#include "pebblepack/core/random.h"
#include "pebblepack/io/config/config.h"
#include "pebblepack/io/config/diameters_file.h"
#include "pebblepack/io/config/sieve_table.h"
#include "pebblepack/packing/jodrey_tory.h"
#include "pebblepack/psd/continuous_distribution.h"
#include "pebblepack/psd/discrete_distribution.h"
#include "pebblepack/psd/distribution_summary.h"
#include "pebblepack/psd/sieve_distribution.h"
#include "pebblepack/psd/size_distribution.h"

#include "config_reader.h"

// The [particles] section: the size distribution, its keys, the count (given, or derived from
// particles.packing_fraction) and the memory it needs.

namespace pebblepack::io::detail {

namespace fs = std::filesystem;

namespace {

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

std::string list(const std::string_view* first, const std::string_view* last) {
  std::string text;
  for (auto it = first; it != last; ++it) {
    if (!text.empty()) text += ", ";
    text += *it;
  }
  return text;
}

}  // namespace

std::optional<std::size_t> ConfigReader::read_count() const {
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

double ConfigReader::positive_diameter(const std::string& full, const toml::node& n,
                                       const toml::node& shown) const {
  const double d = number_value(full, n, "a number > 0");
  if (!(d > 0.0) || !std::isfinite(d)) {
    fail(full, &shown, fmt::format("{} must be a finite number > 0 (got {})", full, show(shown)));
  }
  return d;
}

std::optional<double> ConfigReader::read_packing_fraction(const ContainerConfig& container,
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
/// size when a target packing fraction is then met (less than 1/(3N) relative, docs/design.md
/// §1.8): for the paper's cylinder phi V / v = 8421.54 gives its N = 8421.
std::size_t ConfigReader::derived_count(double phi, const ContainerConfig& container,
                                        double mean_volume, SizeDistributionConfig& psd) const {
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

ConfigReader::Sampler ConfigReader::read_particles(PackConfig& config) const {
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

void ConfigReader::read_diameters_from_file(PackConfig& config) const {
  SizeDistributionConfig& psd = config.size_distribution;
  const toml::node* file = particles_key("diameters_file");
  if (!file) {
    fail("particles.distribution", particles_key("distribution"),
         "particles.distribution = \"file\" needs particles.diameters_file = \"PATH\"");
  }
  for (const KeyDecl* decl : section_keys("particles")) {
    const KeyDecl& k = *decl;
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

template <class SettleCount>
void ConfigReader::read_binary(PackConfig& config, const SettleCount& settle_count) const {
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
  const auto large_count =
      static_cast<std::size_t>(std::count(config.diameters.begin(), config.diameters.end(), d[0]));
  const double realised = psd::volume_fraction_at_least(config.diameters, d[0]);
  psd.diameters = {d[0], d[1]};
  psd.counts = {large_count, n - large_count};
  psd.requested_volume_fractions = {phi[0], phi[1]};
  psd.volume_fractions = {realised, 1.0 - realised};
  psd.size_ratio = d[0] / d[1];
}

template <class SettleCount>
void ConfigReader::read_discrete(PackConfig& config, const SettleCount& settle_count) const {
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
         fmt::format("{} must have one entry per diameter ({} in particles.diameters, got {})", key,
                     d.size(), show(*fnode)));
  }
  double sum = 0.0;
  for (double x : f) {
    if (!(x >= 0.0 && x <= 1.0)) {
      fail(key, fnode, fmt::format("{} must each lie in [0, 1] (got {})", key, show(*fnode)));
    }
    sum += x;
  }
  if (std::abs(sum - 1.0) > FRACTION_SUM_TOLERANCE) {
    fail(key, fnode, fmt::format("{} must sum to 1 (got {}, sum {:.12g})", key, show(*fnode), sum));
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
  (volume ? psd.requested_volume_fractions : psd.requested_number_fractions) = discrete.fractions();
  psd.volume_fractions = psd::class_volume_fractions(config.diameters, psd.diameters);
}

psd::ContinuousDistribution ConfigReader::read_continuous(const std::string& kind,
                                                          SizeDistributionConfig& psd) const {
  const bool uniform = kind == "uniform";
  if (uniform) {
    check_distribution_keys(kind, {"min_diameter", "max_diameter"}, "min_diameter, max_diameter");
  } else {
    check_distribution_keys(kind, {"mean_diameter", "std_diameter", "min_diameter", "max_diameter"},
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
           fmt::format("{} must be a finite number {} 0 (got {})", full, zero_allowed ? ">=" : ">",
                       show(*n)));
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

const toml::node* ConfigReader::require_key(const std::string& kind, std::string_view key,
                                            const std::string& needs) const {
  const toml::node* n = particles_key(key);
  if (!n) {
    fail(fmt::format("particles.{}", key), particles_key("distribution"),
         fmt::format("particles.{} is missing (particles.distribution = \"{}\" needs {})", key,
                     kind, needs));
  }
  return n;
}

void ConfigReader::check_distribution_keys(const std::string& kind,
                                           std::vector<std::string_view> own,
                                           const std::string& own_text) const {
  for (const KeyDecl* decl : section_keys("particles")) {
    const KeyDecl& k = *decl;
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

void ConfigReader::check_memory(std::size_t count, bool derived) const {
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

void ConfigReader::check_distribution_name(const std::string& kind, const toml::node* n) const {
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

void ConfigReader::describe_file_sizes(const std::vector<double>& diameters,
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

}  // namespace pebblepack::io::detail
