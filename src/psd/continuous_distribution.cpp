#include "pebblepack/psd/continuous_distribution.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "normal_math.h"
#include "pebblepack/psd/stratified_sampling.h"

namespace pebblepack::psd {

namespace {

constexpr double PI = 3.14159265358979323846;
constexpr double INF = std::numeric_limits<double>::infinity();

const char* name_of(ContinuousDistribution::Kind kind) {
  switch (kind) {
    case ContinuousDistribution::Kind::uniform:
      return "uniform distribution";
    case ContinuousDistribution::Kind::normal:
      return "normal distribution";
    default:
      return "lognormal distribution";
  }
}

/// x^k for k >= 0 with 0^0 = 1 and a finite x.
double power(double x, int k) { return k == 0 ? 1.0 : std::pow(x, k); }

}  // namespace

ContinuousDistribution::ContinuousDistribution(Kind kind, double mean, double std, double min,
                                               double max)
    : kind_(kind), mean_(mean), std_(std), min_(min), max_(max) {
  const char* name = name_of(kind);
  if (kind == Kind::uniform) {
    if (!(min > 0.0) || !std::isfinite(min)) {
      throw std::invalid_argument(
          fmt::format("{}: min_diameter must be a finite number > 0 (got {})", name, min));
    }
    if (!(max > min) || !std::isfinite(max)) {
      throw std::invalid_argument(fmt::format(
          "{}: max_diameter must be a finite number > min_diameter = {} (got {})", name, min, max));
    }
    mean_ = 0.5 * (min + max);
    std_ = (max - min) / std::sqrt(12.0);
    return;
  }
  if (!(mean > 0.0) || !std::isfinite(mean)) {
    throw std::invalid_argument(
        fmt::format("{}: mean_diameter must be a finite number > 0 (got {})", name, mean));
  }
  if (!(std > 0.0) || !std::isfinite(std)) {
    throw std::invalid_argument(
        fmt::format("{}: std_diameter must be a finite number > 0 (got {})", name, std));
  }
  if (!(min >= 0.0) || !std::isfinite(min)) {
    throw std::invalid_argument(
        fmt::format("{}: min_diameter must be a finite number >= 0 (got {})", name, min));
  }
  if (!(max > min)) {
    throw std::invalid_argument(
        fmt::format("{}: max_diameter must be > min_diameter = {} (got {})", name, min, max));
  }
  if (!(mean >= min && mean <= max)) {
    throw std::invalid_argument(
        fmt::format("{}: mean_diameter must lie in [min_diameter, max_diameter] = [{}, {}] (got "
                    "{})",
                    name, min, max, mean));
  }
  if (kind == Kind::normal) {
    mu_ = mean;
    sigma_ = std;
    alpha_ = (min - mu_) / sigma_;
    beta_ = std::isfinite(max) ? (max - mu_) / sigma_ : INF;
  } else {
    const double variance = std::log1p((std / mean) * (std / mean));
    sigma_ = std::sqrt(variance);
    mu_ = std::log(mean) - 0.5 * variance;
    alpha_ = min > 0.0 ? (std::log(min) - mu_) / sigma_ : -INF;
    beta_ = std::isfinite(max) ? (std::log(max) - mu_) / sigma_ : INF;
  }
  mass_ = detail::normal_mass(alpha_, beta_);
  if (!(mass_ > 0.0)) {
    throw std::invalid_argument(fmt::format(
        "{}: [min_diameter, max_diameter] = [{}, {}] holds no probability", name, min, max));
  }
}

ContinuousDistribution ContinuousDistribution::uniform(double min_diameter, double max_diameter) {
  return ContinuousDistribution(Kind::uniform, 0.0, 0.0, min_diameter, max_diameter);
}

ContinuousDistribution ContinuousDistribution::normal(double mean_diameter, double std_diameter,
                                                      double min_diameter, double max_diameter) {
  return ContinuousDistribution(Kind::normal, mean_diameter, std_diameter, min_diameter,
                                max_diameter);
}

ContinuousDistribution ContinuousDistribution::lognormal(double mean_diameter, double std_diameter,
                                                         double min_diameter, double max_diameter) {
  return ContinuousDistribution(Kind::lognormal, mean_diameter, std_diameter, min_diameter,
                                max_diameter);
}

double ContinuousDistribution::cdf(double d) const {
  if (!(d > min_)) return 0.0;
  if (!(d < max_)) return 1.0;
  if (kind_ == Kind::uniform) return (d - min_) / (max_ - min_);
  const double z = kind_ == Kind::normal ? (d - mu_) / sigma_ : (std::log(d) - mu_) / sigma_;
  return std::clamp(detail::normal_mass(alpha_, std::clamp(z, alpha_, beta_)) / mass_, 0.0, 1.0);
}

double ContinuousDistribution::quantile(double p) const {
  if (!(p >= 0.0 && p <= 1.0)) {
    throw std::invalid_argument(
        fmt::format("{}: quantile needs p in [0, 1] (got {})", name_of(kind_), p));
  }
  if (kind_ == Kind::uniform) return std::min(max_, min_ + p * (max_ - min_));
  const double z = detail::truncated_normal_quantile(p, alpha_, beta_, mass_);
  double d = kind_ == Kind::normal ? mu_ + sigma_ * z : std::exp(mu_ + sigma_ * z);
  if (kind_ == Kind::normal && !(d > min_) && p > 0.0) {
    // Within rounding of the lower bound mu + sigma z cancels; the first-order expansion
    // F(d) = phi(alpha) (d - min) / (sigma mass) is exact there.
    const double density = detail::normal_pdf(alpha_);
    if (density > 0.0) d = min_ + p * mass_ * sigma_ / density;
  }
  return std::clamp(d, min_, max_);
}

double ContinuousDistribution::moment(int k) const {
  if (k < 0) {
    throw std::invalid_argument(fmt::format("{}: moment needs k >= 0 (got {})", name_of(kind_), k));
  }
  if (k == 0) return 1.0;
  if (kind_ == Kind::uniform) {
    return (power(max_, k + 1) - power(min_, k + 1)) / ((k + 1) * (max_ - min_));
  }
  if (kind_ == Kind::lognormal) {
    // E[d^k] = exp(k mu + k^2 sigma^2 / 2) [Phi(beta - k sigma) - Phi(alpha - k sigma)] / mass.
    const double ks = k * sigma_;
    return std::exp(k * mu_ + 0.5 * ks * ks) * detail::normal_mass(alpha_ - ks, beta_ - ks) / mass_;
  }
  // Truncated normal, by the recursion
  //   m_k = (k - 1) sigma^2 m_{k-2} + mu m_{k-1}
  //         - sigma [b^{k-1} phi(beta) - a^{k-1} phi(alpha)] / mass,  m_0 = 1, m_{-1} = 0.
  const double phi_a = detail::normal_pdf(alpha_);
  const double phi_b = std::isfinite(beta_) ? detail::normal_pdf(beta_) : 0.0;
  double previous = 0.0;  // m_{j-2}
  double current = 1.0;   // m_{j-1}
  for (int j = 1; j <= k; ++j) {
    const double upper = phi_b > 0.0 ? power(max_, j - 1) * phi_b : 0.0;
    const double lower = power(min_, j - 1) * phi_a;
    const double next =
        (j - 1) * sigma_ * sigma_ * previous + mu_ * current - sigma_ * (upper - lower) / mass_;
    previous = current;
    current = next;
  }
  return current;
}

double ContinuousDistribution::std_diameter() const {
  const double m1 = moment(1);
  return std::sqrt(std::max(0.0, moment(2) - m1 * m1));
}

double ContinuousDistribution::mean_volume() const { return PI * moment(3) / 6.0; }

std::vector<double> ContinuousDistribution::sample(std::size_t count,
                                                   core::RandomEngine& engine) const {
  if (count == 0) {
    throw std::invalid_argument(fmt::format("{}: count must be > 0 (got 0)", name_of(kind_)));
  }
  return stratified_sample(
      count, [this](double p) { return quantile(p); }, engine);
}

}  // namespace pebblepack::psd
