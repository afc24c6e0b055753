#include "pebblepack/analysis/histogram.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace pebblepack::analysis {

Histogram histogram(const std::vector<double>& values, const std::vector<std::uint8_t>& mask,
                    double lower, double upper, double bin_width) {
  if (!(bin_width > 0.0) || !std::isfinite(bin_width)) {
    throw std::invalid_argument(
        fmt::format("histogram: bin width must be a finite number > 0 (got {})", bin_width));
  }
  if (!(upper > lower)) {
    throw std::invalid_argument(
        fmt::format("histogram: upper edge must exceed lower edge (got {} <= {})", upper, lower));
  }
  double largest = upper;
  std::size_t total = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!mask.empty() && !mask[i]) continue;
    if (std::isfinite(values[i])) largest = std::max(largest, values[i]);
    ++total;
  }
  const auto bins = static_cast<std::size_t>(std::ceil((largest - lower) / bin_width - 1e-9));
  Histogram h;
  const std::size_t n = std::max<std::size_t>(bins, 1);
  h.count.assign(n, 0);
  for (std::size_t b = 0; b < n; ++b) {
    h.lower.push_back(lower + static_cast<double>(b) * bin_width);
    h.upper.push_back(lower + static_cast<double>(b + 1) * bin_width);
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!mask.empty() && !mask[i]) continue;
    if (!std::isfinite(values[i])) continue;
    const double position = std::floor((values[i] - lower) / bin_width);
    const auto b = static_cast<std::size_t>(std::clamp(position, 0.0, static_cast<double>(n - 1)));
    ++h.count[b];
  }
  for (std::size_t b = 0; b < n; ++b) {
    h.probability_density.push_back(
        total == 0 ? 0.0 : static_cast<double>(h.count[b]) / (static_cast<double>(total) * bin_width));
  }
  return h;
}

}  // namespace pebblepack::analysis
