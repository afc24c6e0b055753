#pragma once

#include <cstddef>
#include <vector>

namespace pebblepack::psd {

/// Figures of a realised list of diameters.
struct DistributionSummary {
  std::size_t count = 0;       ///< number of spheres
  double mean_diameter = 0.0;  ///< number-weighted mean diameter
  double min_diameter = 0.0;   ///< smallest diameter
  double max_diameter = 0.0;   ///< largest diameter
  double d10 = 0.0;            ///< volume_quantile(0.1): 10 % of the sphere volume is finer
  double d50 = 0.0;            ///< volume_quantile(0.5), the mass median diameter
  double d90 = 0.0;            ///< volume_quantile(0.9)
};

/// The summary of `diameters` (non-empty, each > 0).
DistributionSummary summarise(const std::vector<double>& diameters);

/// The diameter d_X below which the share `fraction` (X in [0, 1]) of the sphere volume lies
/// (the sieve convention: mass passing). With the diameters sorted, d_(1) <= ... <= d_(N), sphere
/// i is counted half below and half above its own diameter: the mass passing at d_(i) is
/// P_i = (V_(1) + ... + V_(i-1) + V_(i) / 2) / V, with V_(i) = d_(i)^3 and V their sum. d_X
/// interpolates linearly between the points (d_(i), P_i) and is d_(1) for X <= P_1 and d_(N)
/// for X >= P_N. So equal spheres give d_X = d for every X, and two spheres of equal size give
/// d_50 half way between them.
double volume_quantile(const std::vector<double>& diameters, double fraction);

/// Share of the sphere volume of `diameters` in each size class of `class_diameters` (any order;
/// the result is aligned with it): every diameter goes to the class nearest to it on a log scale
/// (ties to the smaller class). `class_diameters` non-empty and > 0.
std::vector<double> class_volume_fractions(const std::vector<double>& diameters,
                                           const std::vector<double>& class_diameters);

}  // namespace pebblepack::psd
