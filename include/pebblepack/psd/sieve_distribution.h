#pragma once

#include <cstddef>
#include <vector>

#include "pebblepack/core/random.h"

namespace pebblepack::psd {

/// A size distribution given by a sieve analysis: the cumulative mass (= volume, one material)
/// fraction passing at a few diameters. Between two points the mass passing is linear in the
/// diameter (a constant mass density per segment); the number density is the mass density over
/// d^3, so the number CDF within a segment follows from the integral of c / d^3 and is inverted
/// in closed form.
class SieveDistribution {
 public:
  /// Points (`diameters`[i], `fraction_passing`[i]): at least 2; diameters finite, > 0 and
  /// strictly increasing; fractions in [0, 1], non-decreasing, the first 0 and the last 1 (each
  /// within 1e-9, then set exactly). Throws std::invalid_argument naming the point, the rule and
  /// the value.
  SieveDistribution(std::vector<double> diameters, std::vector<double> fraction_passing);

  /// The sieve diameters, increasing.
  const std::vector<double>& diameters() const { return diameters_; }
  /// The mass fraction passing at each of diameters().
  const std::vector<double>& fraction_passing() const { return passing_; }
  /// Mass (volume) fraction passing at `d`: the table's linear interpolation (0 below the first
  /// diameter, 1 above the last).
  double mass_passing(double d) const;
  /// Number CDF: the share of spheres with diameter <= `d`.
  double cdf(double d) const;
  /// The diameter d with cdf(d) = `p`, p in [0, 1].
  double quantile(double p) const;
  /// Mean sphere volume pi/6 E[d^3] (by number): pi/6 over sum_i dF_i (d_i^-2 - d_{i+1}^-2) /
  /// (2 (d_{i+1} - d_i)).
  double mean_volume() const;

  /// `count` diameters by stratified inverse-CDF sampling on the number CDF, shuffled
  /// (psd::stratified_sample); their volume-weighted distribution follows the table.
  std::vector<double> sample(std::size_t count, core::RandomEngine& engine) const;

 private:
  std::vector<double> diameters_;
  std::vector<double> passing_;
  std::vector<double> number_below_;  // number CDF at diameters_[i]
};

}  // namespace pebblepack::psd
