#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "pebblepack/core/random.h"

namespace pebblepack::psd {

/// A continuous distribution of the sphere diameter (by number): uniform, or a normal or a
/// lognormal truncated to [min_diameter, max_diameter]. Sampling is stratified inverse-CDF
/// sampling (psd::stratified_sample), reproducible from the engine passed in.
class ContinuousDistribution {
 public:
  /// The family of the distribution.
  enum class Kind { uniform, normal, lognormal };

  /// Diameters uniform in [`min_diameter`, `max_diameter`], 0 < min < max, both finite.
  static ContinuousDistribution uniform(double min_diameter, double max_diameter);
  /// A normal distribution of the diameter with mean `mean_diameter` (> 0) and standard
  /// deviation `std_diameter` (> 0), truncated to [`min_diameter`, `max_diameter`]
  /// (0 <= min < max <= infinity, min <= mean <= max). A normal is always truncated at 0 or
  /// above, so every diameter is > 0.
  static ContinuousDistribution normal(
      double mean_diameter, double std_diameter, double min_diameter = 0.0,
      double max_diameter = std::numeric_limits<double>::infinity());
  /// A lognormal distribution parameterised so that the diameter (before truncation) has mean
  /// `mean_diameter` and standard deviation `std_diameter` (both > 0): ln d is normal with
  /// sigma^2 = ln(1 + s^2 / m^2) and mu = ln m - sigma^2 / 2; truncated as for normal().
  static ContinuousDistribution lognormal(
      double mean_diameter, double std_diameter, double min_diameter = 0.0,
      double max_diameter = std::numeric_limits<double>::infinity());

  /// The family.
  Kind kind() const { return kind_; }
  /// Lower truncation bound (uniform: the lower end).
  double min_diameter() const { return min_; }
  /// Upper truncation bound, possibly infinite (uniform: the upper end).
  double max_diameter() const { return max_; }
  /// Normal and lognormal: the mean diameter given, that of the distribution before truncation.
  double parent_mean() const { return mean_; }
  /// Normal and lognormal: the standard deviation given, before truncation.
  double parent_std() const { return std_; }

  /// Number CDF of the (truncated) distribution: the share of spheres with diameter <= `d`.
  double cdf(double d) const;
  /// The diameter d with cdf(d) = `p`, for p in [0, 1] (p = 0 and 1 give the bounds, which must
  /// then be finite). Accurate in both tails (inverse normal CDF with a Halley step on
  /// std::erfc, in whichever tail keeps the precision).
  double quantile(double p) const;
  /// The raw moment E[d^k] of the truncated distribution (closed forms; k >= 0).
  double moment(int k) const;
  /// Mean diameter E[d] of the truncated distribution (by number).
  double mean_diameter() const { return moment(1); }
  /// Standard deviation of the diameter of the truncated distribution (by number).
  double std_diameter() const;
  /// Mean sphere volume pi/6 E[d^3].
  double mean_volume() const;

  /// `count` diameters by stratified inverse-CDF sampling, shuffled (psd::stratified_sample).
  std::vector<double> sample(std::size_t count, core::RandomEngine& engine) const;

 private:
  ContinuousDistribution(Kind kind, double mean, double std, double min, double max);

  Kind kind_;
  double mean_;  // normal, lognormal: as given
  double std_;
  double min_;
  double max_;
  double mu_ = 0.0;     // normal: mean; lognormal: mean of ln d
  double sigma_ = 1.0;  // normal: std; lognormal: std of ln d
  double alpha_ = 0.0;  // standardised lower bound, (min - mu) / sigma (of ln min: lognormal)
  double beta_ = 0.0;   // standardised upper bound
  double mass_ = 1.0;   // Phi(beta) - Phi(alpha): the parent's probability inside the bounds
};

}  // namespace pebblepack::psd
