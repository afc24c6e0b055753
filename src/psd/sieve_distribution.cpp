#include "pebblepack/psd/sieve_distribution.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "pebblepack/psd/stratified_sampling.h"

namespace pebblepack::psd {

namespace {

constexpr double PI = 3.14159265358979323846;
constexpr double END_TOLERANCE = 1e-9;
constexpr const char* NAME = "sieve distribution";

}  // namespace

SieveDistribution::SieveDistribution(std::vector<double> diameters,
                                     std::vector<double> fraction_passing)
    : diameters_(std::move(diameters)), passing_(std::move(fraction_passing)) {
  const std::size_t n = diameters_.size();
  if (passing_.size() != n) {
    throw std::invalid_argument(fmt::format(
        "{}: fraction_passing must have one entry per diameter ({} diameters, {} fractions)", NAME,
        n, passing_.size()));
  }
  if (n < 2) {
    throw std::invalid_argument(
        fmt::format("{}: the table needs at least 2 points (got {})", NAME, n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double d = diameters_[i];
    const double f = passing_[i];
    if (!(d > 0.0) || !std::isfinite(d)) {
      throw std::invalid_argument(fmt::format(
          "{}: point {}: diameter must be a finite number > 0 (got {})", NAME, i + 1, d));
    }
    if (i > 0 && !(d > diameters_[i - 1])) {
      throw std::invalid_argument(
          fmt::format("{}: point {}: diameters must increase strictly (got {} after {})", NAME,
                      i + 1, d, diameters_[i - 1]));
    }
    if (!(f >= 0.0 && f <= 1.0)) {
      throw std::invalid_argument(fmt::format(
          "{}: point {}: fraction passing must lie in [0, 1] (got {})", NAME, i + 1, f));
    }
    if (i > 0 && f < passing_[i - 1]) {
      throw std::invalid_argument(
          fmt::format("{}: point {}: fraction passing must not decrease (got {} after {})", NAME,
                      i + 1, f, passing_[i - 1]));
    }
  }
  if (passing_.front() > END_TOLERANCE) {
    throw std::invalid_argument(fmt::format(
        "{}: point 1: fraction passing must be 0 at the first (smallest) diameter (got {})", NAME,
        passing_.front()));
  }
  if (passing_.back() < 1.0 - END_TOLERANCE) {
    throw std::invalid_argument(fmt::format(
        "{}: point {}: fraction passing must reach 1 at the last (largest) diameter (got {})", NAME,
        n, passing_.back()));
  }
  passing_.front() = 0.0;
  passing_.back() = 1.0;
  for (std::size_t i = 1; i + 1 < n; ++i) passing_[i] = std::clamp(passing_[i], 0.0, 1.0);

  // Number weight of segment i, in units of the first diameter (x = d / d_0):
  //   dF_i / (x_{i+1} - x_i) * integral of x^-3 = dF_i (x_i + x_{i+1}) / (2 x_i^2 x_{i+1}^2).
  number_below_.assign(n, 0.0);
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double a = diameters_[i] / diameters_[0];
    const double b = diameters_[i + 1] / diameters_[0];
    total += (passing_[i + 1] - passing_[i]) * (a + b) / (2.0 * a * a * b * b);
    number_below_[i + 1] = total;
  }
  for (double& w : number_below_) w /= total;
  number_below_.back() = 1.0;
}

double SieveDistribution::mass_passing(double d) const {
  if (!(d > diameters_.front())) return 0.0;
  if (!(d < diameters_.back())) return 1.0;
  const auto upper = std::upper_bound(diameters_.begin(), diameters_.end(), d);
  const auto i = static_cast<std::size_t>(upper - diameters_.begin()) - 1;
  const double t = (d - diameters_[i]) / (diameters_[i + 1] - diameters_[i]);
  return passing_[i] + t * (passing_[i + 1] - passing_[i]);
}

double SieveDistribution::cdf(double d) const {
  if (!(d > diameters_.front())) return 0.0;
  if (!(d < diameters_.back())) return 1.0;
  const auto upper = std::upper_bound(diameters_.begin(), diameters_.end(), d);
  const auto i = static_cast<std::size_t>(upper - diameters_.begin()) - 1;
  const double a = diameters_[i];
  const double b = diameters_[i + 1];
  // Share of the segment's number below d: (a^-2 - d^-2) / (a^-2 - b^-2).
  const double share = (d - a) * (d + a) * b * b / ((b - a) * (b + a) * d * d);
  return number_below_[i] + share * (number_below_[i + 1] - number_below_[i]);
}

double SieveDistribution::quantile(double p) const {
  if (!(p >= 0.0 && p <= 1.0)) {
    throw std::invalid_argument(fmt::format("{}: quantile needs p in [0, 1] (got {})", NAME, p));
  }
  // The segment holding p among those of positive weight (segments where the fraction passing
  // stays flat hold no spheres).
  std::size_t i = 0;
  const std::size_t last = diameters_.size() - 2;
  while (i < last && (number_below_[i + 1] < p || number_below_[i + 1] == number_below_[i])) ++i;
  while (i > 0 && number_below_[i + 1] == number_below_[i]) --i;
  const double width = number_below_[i + 1] - number_below_[i];
  const double t = width > 0.0 ? std::clamp((p - number_below_[i]) / width, 0.0, 1.0) : 0.0;
  const double a = diameters_[i];
  const double b = diameters_[i + 1];
  // Inverting the segment's number CDF: d^-2 = (1 - t) a^-2 + t b^-2.
  const double s = (1.0 - t) * (diameters_[0] / a) * (diameters_[0] / a) +
                   t * (diameters_[0] / b) * (diameters_[0] / b);
  return std::clamp(diameters_[0] / std::sqrt(s), a, b);
}

double SieveDistribution::mean_volume() const {
  double sum = 0.0;  // sum_i dF_i (x_i + x_{i+1}) / (2 x_i^2 x_{i+1}^2), x = d / d_0
  for (std::size_t i = 0; i + 1 < diameters_.size(); ++i) {
    const double a = diameters_[i] / diameters_[0];
    const double b = diameters_[i + 1] / diameters_[0];
    sum += (passing_[i + 1] - passing_[i]) * (a + b) / (2.0 * a * a * b * b);
  }
  const double d0 = diameters_[0];
  return PI / 6.0 * d0 * d0 * d0 / sum;
}

std::vector<double> SieveDistribution::sample(std::size_t count, core::RandomEngine& engine) const {
  if (count == 0) throw std::invalid_argument(fmt::format("{}: count must be > 0 (got 0)", NAME));
  return stratified_sample(
      count, [this](double p) { return quantile(p); }, engine);
}

}  // namespace pebblepack::psd
