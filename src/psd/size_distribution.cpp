#include "pebblepack/psd/size_distribution.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace pebblepack::psd {

namespace {
void require_diameter(double d, const char* name) {
  if (!(d > 0.0) || !std::isfinite(d)) {
    throw std::invalid_argument(fmt::format("{} must be a finite number > 0 (got {})", name, d));
  }
}
void require_count(std::size_t count) {
  if (count == 0) throw std::invalid_argument("particle count must be > 0 (got 0)");
}
}  // namespace

std::vector<double> equal_diameters(std::size_t count, double diameter) {
  require_count(count);
  require_diameter(diameter, "diameter");
  return std::vector<double>(count, diameter);
}

std::size_t binary_large_count(std::size_t count, double large_diameter, double small_diameter,
                               double large_volume_fraction) {
  require_count(count);
  require_diameter(large_diameter, "large diameter");
  require_diameter(small_diameter, "small diameter");
  if (!(large_volume_fraction >= 0.0 && large_volume_fraction <= 1.0)) {
    throw std::invalid_argument(fmt::format(
        "large-sphere volume fraction must lie in [0, 1] (got {})", large_volume_fraction));
  }
  const double phi = large_volume_fraction;
  const double vl = large_diameter * large_diameter * large_diameter;
  const double vs = small_diameter * small_diameter * small_diameter;
  const double exact = phi * static_cast<double>(count) * vs / ((1.0 - phi) * vl + phi * vs);
  // The share is not linear in N_L, so rounding `exact` is not enough: take whichever of its
  // two neighbouring whole counts gives the share closer to phi_L (the lower one on a tie).
  auto share = [&](std::size_t large) {
    const double l = static_cast<double>(large) * vl;
    return l / (l + static_cast<double>(count - large) * vs);
  };
  const auto below = std::min(count, static_cast<std::size_t>(std::floor(exact)));
  const std::size_t above = std::min(count, below + 1);
  return std::abs(share(above) - phi) < std::abs(share(below) - phi) ? above : below;
}

std::vector<double> binary_diameters(std::size_t count, double large_diameter,
                                     double small_diameter, double large_volume_fraction) {
  const std::size_t large_count =
      binary_large_count(count, large_diameter, small_diameter, large_volume_fraction);
  std::vector<double> diameters(count, small_diameter);
  for (std::size_t i = 0; i < large_count; ++i) diameters[i] = large_diameter;
  return diameters;
}

double volume_fraction_at_least(const std::vector<double>& diameters, double threshold) {
  double total = 0.0;
  double selected = 0.0;
  for (double d : diameters) {
    const double v = d * d * d;
    total += v;
    if (d >= threshold) selected += v;
  }
  return total > 0.0 ? selected / total : 0.0;
}

void validate_diameters(const std::vector<double>& diameters, const char* source) {
  if (diameters.empty()) {
    throw std::invalid_argument(fmt::format("{}: no diameters given", source));
  }
  for (std::size_t i = 0; i < diameters.size(); ++i) {
    const double d = diameters[i];
    if (!(d > 0.0) || !std::isfinite(d)) {
      throw std::invalid_argument(
          fmt::format("{}: diameter {} must be a finite number > 0 (got {})", source, i + 1, d));
    }
  }
}

}  // namespace pebblepack::psd
