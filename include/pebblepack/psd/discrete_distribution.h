#pragma once

#include <cstddef>
#include <vector>

namespace pebblepack::psd {

/// What the fractions of a DiscreteDistribution are shares of.
enum class FractionBasis {
  volume,  ///< share of the total sphere volume (mass, for one material)
  number,  ///< share of the number of spheres
};

/// Spheres of a few distinct diameters (size classes), each class holding a given share of the
/// sphere volume or of the number of spheres. Sampling is deterministic: whole-sphere quotas that
/// meet the fractions as closely as whole spheres allow (see counts()).
class DiscreteDistribution {
 public:
  /// Classes of `diameters` (finite, > 0, distinct; any order) with `fractions` (aligned with
  /// `diameters`, each in [0, 1], summing to 1 within 1e-9, then normalised) of `basis`.
  /// Throws std::invalid_argument naming the parameter, the rule and the value.
  DiscreteDistribution(std::vector<double> diameters, std::vector<double> fractions,
                       FractionBasis basis);

  /// The class diameters, largest first.
  const std::vector<double>& diameters() const { return diameters_; }
  /// The fractions as given (normalised), aligned with diameters().
  const std::vector<double>& fractions() const { return fractions_; }
  /// What fractions() are shares of.
  FractionBasis basis() const { return basis_; }
  /// Share of the number of spheres of each class, aligned with diameters().
  std::vector<double> number_fractions() const;
  /// Share of the sphere volume of each class, aligned with diameters().
  std::vector<double> volume_fractions() const;
  /// Mean sphere volume pi/6 E[d^3] (number-weighted): sum_k x_k pi d_k^3 / 6 with x_k the number
  /// fractions, the same as 1 / sum_k (phi_k / v_k) with phi_k the volume fractions.
  double mean_volume() const;

  /// Whole-sphere quotas of `count` (> 0) spheres, aligned with diameters(), summing to `count`.
  /// Number fractions: largest remainder (Hamilton) on the quotas count x_k; ties go to the
  /// larger diameter. Volume fractions: two classes take the count of binary_large_count (the
  /// closest share of the large class, the lower count on a tie); more classes start from the
  /// largest-remainder quotas of the number fractions the volume fractions imply and then move
  /// one sphere at a time between classes while that lowers sum_k (realised phi_k - phi_k)^2
  /// (the best move first; never into a class of fraction 0), ending where no single move
  /// improves it. A class of fraction 0 gets no spheres.
  std::vector<std::size_t> counts(std::size_t count) const;

  /// The diameters of `count` spheres with the quotas of counts(): the largest class first.
  std::vector<double> sample(std::size_t count) const;

 private:
  std::vector<double> diameters_;
  std::vector<double> fractions_;
  FractionBasis basis_;
};

/// A binary mixture by the paper's parameters: large spheres of `large_diameter` (d_L > 0), size
/// ratio `size_ratio` = r_L / r_S (> 1, so d_S = d_L / ratio) and large-sphere volume fraction
/// `large_volume_fraction` (phi_L in [0, 1]).
DiscreteDistribution binary_by_size_ratio(double large_diameter, double size_ratio,
                                          double large_volume_fraction);

/// Largest-remainder (Hamilton) apportionment of `count` among shares `weights` (>= 0, summing to
/// 1): floor(count w_k) each, then one more to the largest remainders (ties: lower index first).
std::vector<std::size_t> largest_remainder(std::size_t count, const std::vector<double>& weights);

}  // namespace pebblepack::psd
