// The [analysis] section of a config, and the config `pebblepack analyze` reads.

#include <toml++/toml.h>
#include <cmath>

#include <fmt/format.h>

#include "pebblepack/io/config/config.h"

#include "config_reader.h"

namespace pebblepack::io::detail {

template <class Ok>
std::optional<double> ConfigReader::analysis_number(std::string_view key, std::string_view rule,
                                                    const Ok& ok) const {
  const toml::node* n = find("analysis", key);
  if (!n) return std::nullopt;
  const std::string full = fmt::format("analysis.{}", key);
  const double x = number_value(full, *n, rule);
  if (!std::isfinite(x) || !ok(x)) fail(full, n, fmt::format("{} must be {} (got {})", full, rule, show(*n)));
  return x;
}

AnalysisConfig ConfigReader::read_analysis() const {
  AnalysisConfig a;
  analysis::AnalysisParameters& p = a.parameters;
  if (const toml::node* n = find("analysis", "enabled")) a.enabled = bool_value("analysis.enabled", *n);
  if (const toml::node* n = find("analysis", "figures")) a.figures = bool_value("analysis.figures", *n);
  if (const toml::node* n = find("analysis", "voronoi")) p.voronoi = bool_value("analysis.voronoi", *n);
  const auto non_negative = [](double x) { return x >= 0.0; };
  const auto positive = [](double x) { return x > 0.0; };
  const auto unit_interval = [](double x) { return x > 0.0 && x <= 1.0; };
  if (auto x = analysis_number("bin_width", "a number >= 0 (0: mean diameter / 20)", non_negative)) {
    p.profiles.bin_width = *x;
  }
  if (auto x = analysis_number("contact_shell", "a number >= 0", non_negative)) {
    p.coordination.contact_shell = *x;
  }
  if (auto x = analysis_number("interior_wall_distance", "a number >= 0 (mean diameters)",
                               non_negative)) {
    p.coordination.interior_wall_distance = *x;
    p.pair_correlation.interior_wall_distance = *x;
    p.bond_order.interior_wall_distance = *x;
  }
  if (auto x = analysis_number("pair_correlation_max_distance", "a number > 0 (mean diameters)",
                               positive)) {
    p.pair_correlation.max_distance = *x;
  }
  if (auto x = analysis_number("pair_correlation_bin_width", "a number > 0 (mean diameters)",
                               positive)) {
    p.pair_correlation.bin_width = *x;
  }
  if (const toml::node* n = find("analysis", "bond_order_neighbours")) {
    const std::string rule = string_value("analysis.bond_order_neighbours", *n);
    if (rule == "cutoff") {
      p.bond_order.rule = analysis::NeighbourRule::cutoff;
    } else if (rule == "nearest") {
      p.bond_order.rule = analysis::NeighbourRule::nearest;
    } else {
      fail("analysis.bond_order_neighbours", n,
           fmt::format("analysis.bond_order_neighbours must be \"cutoff\" or \"nearest\" (got {})",
                       show(*n)));
    }
  }
  if (auto x = analysis_number("bond_order_cutoff", "a number > 0 (mean diameters)", positive)) {
    p.bond_order.cutoff = *x;
  }
  if (const toml::node* n = find("analysis", "bond_order_nearest")) {
    const std::string key = "analysis.bond_order_nearest";
    const std::int64_t k = integer_value(key, *n, "an integer in [1, 64]");
    if (k < 1 || k > 64) {
      fail(key, n, fmt::format("{} must be an integer in [1, 64] (got {})", key, show(*n)));
    }
    p.bond_order.nearest = static_cast<std::size_t>(k);
  }
  if (const toml::node* n = find("analysis", "section_heights")) {
    p.section_heights = numbers_array("analysis.section_heights", *n);
  }
  if (auto x = analysis_number("q6_bin_width", "a number in (0, 1]", unit_interval)) {
    p.q6_bin_width = *x;
  }
  if (auto x = analysis_number("local_packing_fraction_bin_width", "a number in (0, 1]",
                               unit_interval)) {
    p.local_packing_fraction_bin_width = *x;
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    fail("analysis", nullptr, e.what());
  }
  return a;
}

AnalyzeConfig ConfigReader::read_for_analysis() {
  AnalyzeConfig config;
  config.source = source_;
  config.container = read_checked_container();
  config.analysis = read_analysis();
  return config;
}

}  // namespace pebblepack::io::detail
