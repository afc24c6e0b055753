#include "pebblepack/psd/discrete_distribution.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "pebblepack/psd/size_distribution.h"

namespace pebblepack::psd {

namespace {

constexpr double PI = 3.14159265358979323846;
constexpr double SUM_TOLERANCE = 1e-9;

std::string show(const std::vector<double>& xs) {
  std::string text = "[";
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (i > 0) text += ", ";
    text += fmt::format("{}", xs[i]);
  }
  return text + "]";
}

double cube(double d) { return d * d * d; }

}  // namespace

DiscreteDistribution::DiscreteDistribution(std::vector<double> diameters,
                                           std::vector<double> fractions, FractionBasis basis)
    : basis_(basis) {
  const char* name = "DiscreteDistribution";
  if (diameters.empty()) {
    throw std::invalid_argument(fmt::format("{}: diameters must not be empty", name));
  }
  if (fractions.size() != diameters.size()) {
    throw std::invalid_argument(
        fmt::format("{}: fractions must have one entry per diameter ({} diameters, got {})", name,
                    diameters.size(), show(fractions)));
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < diameters.size(); ++i) {
    if (!(diameters[i] > 0.0) || !std::isfinite(diameters[i])) {
      throw std::invalid_argument(
          fmt::format("{}: diameters must be finite numbers > 0 (got {})", name, show(diameters)));
    }
    if (!(fractions[i] >= 0.0 && fractions[i] <= 1.0)) {
      throw std::invalid_argument(
          fmt::format("{}: fractions must each lie in [0, 1] (got {})", name, show(fractions)));
    }
    sum += fractions[i];
  }
  if (std::abs(sum - 1.0) > SUM_TOLERANCE) {
    throw std::invalid_argument(fmt::format("{}: fractions must sum to 1 (got {}, sum {:.12g})",
                                            name, show(fractions), sum));
  }
  std::vector<std::size_t> order(diameters.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return diameters[a] > diameters[b]; });
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k > 0 && diameters[order[k]] == diameters[order[k - 1]]) {
      throw std::invalid_argument(fmt::format("{}: diameters must be distinct (got {} twice in {})",
                                              name, diameters[order[k]], show(diameters)));
    }
    diameters_.push_back(diameters[order[k]]);
    fractions_.push_back(fractions[order[k]] / sum);
  }
}

std::vector<double> DiscreteDistribution::number_fractions() const {
  if (basis_ == FractionBasis::number) return fractions_;
  // Volume shares phi_k of spheres of volume v_k: numbers proportional to phi_k / v_k.
  std::vector<double> x(fractions_.size());
  double total = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    x[k] = fractions_[k] / cube(diameters_[k]);
    total += x[k];
  }
  for (double& v : x) v /= total;
  return x;
}

std::vector<double> DiscreteDistribution::volume_fractions() const {
  if (basis_ == FractionBasis::volume) return fractions_;
  std::vector<double> phi(fractions_.size());
  double total = 0.0;
  for (std::size_t k = 0; k < phi.size(); ++k) {
    phi[k] = fractions_[k] * cube(diameters_[k]);
    total += phi[k];
  }
  for (double& v : phi) v /= total;
  return phi;
}

double DiscreteDistribution::mean_volume() const {
  if (basis_ == FractionBasis::volume) {
    double inverse = 0.0;
    for (std::size_t k = 0; k < fractions_.size(); ++k) {
      inverse += fractions_[k] / (PI * cube(diameters_[k]) / 6.0);
    }
    return 1.0 / inverse;
  }
  double mean = 0.0;
  for (std::size_t k = 0; k < fractions_.size(); ++k) {
    mean += fractions_[k] * PI * cube(diameters_[k]) / 6.0;
  }
  return mean;
}

std::vector<std::size_t> DiscreteDistribution::counts(std::size_t count) const {
  if (count == 0) {
    throw std::invalid_argument("DiscreteDistribution: count must be > 0 (got 0)");
  }
  const std::size_t classes = diameters_.size();
  if (basis_ == FractionBasis::number) return largest_remainder(count, fractions_);
  if (classes == 1) return {count};
  if (classes == 2) {
    const std::size_t large =
        binary_large_count(count, diameters_[0], diameters_[1], fractions_[0]);
    return {large, count - large};
  }

  std::vector<std::size_t> n = largest_remainder(count, number_fractions());
  std::vector<double> v(classes);
  for (std::size_t k = 0; k < classes; ++k) v[k] = cube(diameters_[k]);
  // The error of the realised volume fractions with counts n, where one sphere moved from
  // class `from` to class `to` (from == to: no move).
  const auto error = [&](std::size_t from, std::size_t to) {
    double total = 0.0;
    for (std::size_t k = 0; k < classes; ++k) total += static_cast<double>(n[k]) * v[k];
    total += v[to] - v[from];
    double sum = 0.0;
    for (std::size_t k = 0; k < classes; ++k) {
      double nk = static_cast<double>(n[k]);
      if (k == from) nk -= 1.0;
      if (k == to) nk += 1.0;
      const double e = nk * v[k] / total - fractions_[k];
      sum += e * e;
    }
    return sum;
  };
  // Each accepted move lowers the error strictly, so the search ends; the start is within one
  // sphere per class of the optimum in practice, so it ends after a few moves.
  for (;;) {
    const double current = error(0, 0);
    double best = current;
    std::size_t best_from = 0;
    std::size_t best_to = 0;
    for (std::size_t from = 0; from < classes; ++from) {
      if (n[from] == 0) continue;
      for (std::size_t to = 0; to < classes; ++to) {
        if (to == from || fractions_[to] == 0.0) continue;
        const double e = error(from, to);
        // A relative margin keeps rounding noise from counting as an improvement.
        if (e < best * (1.0 - 1e-12)) {
          best = e;
          best_from = from;
          best_to = to;
        }
      }
    }
    if (best_from == best_to) break;
    --n[best_from];
    ++n[best_to];
  }
  return n;
}

std::vector<double> DiscreteDistribution::sample(std::size_t count) const {
  const std::vector<std::size_t> n = counts(count);
  std::vector<double> d;
  d.reserve(count);
  for (std::size_t k = 0; k < n.size(); ++k) d.insert(d.end(), n[k], diameters_[k]);
  return d;
}

DiscreteDistribution binary_by_size_ratio(double large_diameter, double size_ratio,
                                          double large_volume_fraction) {
  if (!(large_diameter > 0.0) || !std::isfinite(large_diameter)) {
    throw std::invalid_argument(fmt::format(
        "binary mixture: large diameter must be a finite number > 0 (got {})", large_diameter));
  }
  if (!(size_ratio > 1.0) || !std::isfinite(size_ratio)) {
    throw std::invalid_argument(fmt::format(
        "binary mixture: size ratio r_L / r_S must be a finite number > 1 (got {})", size_ratio));
  }
  if (!(large_volume_fraction >= 0.0 && large_volume_fraction <= 1.0)) {
    throw std::invalid_argument(
        fmt::format("binary mixture: large-sphere volume fraction must lie in [0, 1] (got {})",
                    large_volume_fraction));
  }
  return DiscreteDistribution({large_diameter, large_diameter / size_ratio},
                              {large_volume_fraction, 1.0 - large_volume_fraction},
                              FractionBasis::volume);
}

std::vector<std::size_t> largest_remainder(std::size_t count, const std::vector<double>& weights) {
  std::vector<std::size_t> n(weights.size());
  std::vector<double> remainder(weights.size());
  std::size_t given = 0;
  for (std::size_t k = 0; k < weights.size(); ++k) {
    const double exact = static_cast<double>(count) * weights[k];
    n[k] = std::min(count, static_cast<std::size_t>(std::floor(exact)));
    remainder[k] = exact - static_cast<double>(n[k]);
    given += n[k];
  }
  std::vector<std::size_t> order(weights.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return remainder[a] > remainder[b]; });
  // With weights summing to 1 the floors never sum above `count` (count < 2^52); the remaining
  // spheres go one each to the largest remainders (cycling only if rounding left more).
  for (std::size_t i = 0; given < count; i = (i + 1) % order.size()) {
    ++n[order[i]];
    ++given;
  }
  return n;
}

}  // namespace pebblepack::psd
