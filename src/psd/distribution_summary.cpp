#include "pebblepack/psd/distribution_summary.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "pebblepack/psd/size_distribution.h"

namespace pebblepack::psd {

namespace {

/// d_X of the sorted `sorted` (see volume_quantile), for several fractions at once.
std::vector<double> sorted_volume_quantiles(const std::vector<double>& sorted,
                                            const std::vector<double>& fractions) {
  const std::size_t n = sorted.size();
  std::vector<double> passing(n);  // P_i
  double below = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = sorted[i] * sorted[i] * sorted[i];
    passing[i] = below + 0.5 * v;
    below += v;
  }
  for (double& p : passing) p /= below;
  std::vector<double> result;
  for (double x : fractions) {
    if (x <= passing.front()) {
      result.push_back(sorted.front());
      continue;
    }
    if (x >= passing.back()) {
      result.push_back(sorted.back());
      continue;
    }
    // The first point at or above x; the one before it is below x.
    const auto upper = std::lower_bound(passing.begin(), passing.end(), x);
    const auto j = static_cast<std::size_t>(upper - passing.begin());
    const double t = (x - passing[j - 1]) / (passing[j] - passing[j - 1]);
    result.push_back(sorted[j - 1] + t * (sorted[j] - sorted[j - 1]));
  }
  return result;
}

void require_fraction(double fraction) {
  if (!(fraction >= 0.0 && fraction <= 1.0)) {
    throw std::invalid_argument(
        fmt::format("volume_quantile: fraction must lie in [0, 1] (got {})", fraction));
  }
}

}  // namespace

double volume_quantile(const std::vector<double>& diameters, double fraction) {
  require_fraction(fraction);
  validate_diameters(diameters, "volume_quantile");
  std::vector<double> sorted = diameters;
  std::sort(sorted.begin(), sorted.end());
  return sorted_volume_quantiles(sorted, {fraction}).front();
}

DistributionSummary summarise(const std::vector<double>& diameters) {
  validate_diameters(diameters, "summarise");
  std::vector<double> sorted = diameters;
  std::sort(sorted.begin(), sorted.end());
  DistributionSummary s;
  s.count = sorted.size();
  s.min_diameter = sorted.front();
  s.max_diameter = sorted.back();
  s.mean_diameter =
      std::accumulate(sorted.begin(), sorted.end(), 0.0) / static_cast<double>(sorted.size());
  const std::vector<double> d = sorted_volume_quantiles(sorted, {0.1, 0.5, 0.9});
  s.d10 = d[0];
  s.d50 = d[1];
  s.d90 = d[2];
  return s;
}

std::vector<double> class_volume_fractions(const std::vector<double>& diameters,
                                           const std::vector<double>& class_diameters) {
  validate_diameters(class_diameters, "class_volume_fractions: class diameters");
  std::vector<std::size_t> order(class_diameters.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return class_diameters[a] < class_diameters[b]; });
  std::vector<double> sorted;
  for (std::size_t k : order) sorted.push_back(class_diameters[k]);
  // Class k (in increasing order) takes diameters up to the geometric mean of it and the next.
  std::vector<double> limits;
  for (std::size_t k = 0; k + 1 < sorted.size(); ++k) {
    limits.push_back(std::sqrt(sorted[k] * sorted[k + 1]));
  }
  std::vector<double> volume(sorted.size(), 0.0);
  double total = 0.0;
  for (double d : diameters) {
    const auto k = static_cast<std::size_t>(std::lower_bound(limits.begin(), limits.end(), d) -
                                            limits.begin());
    const double v = d * d * d;
    volume[k] += v;
    total += v;
  }
  std::vector<double> result(class_diameters.size(), 0.0);
  for (std::size_t k = 0; k < order.size(); ++k) {
    result[order[k]] = total > 0.0 ? volume[k] / total : 0.0;
  }
  return result;
}

}  // namespace pebblepack::psd
