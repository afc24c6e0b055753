#pragma once

#include <cstddef>
#include <vector>

namespace pebblepack::psd {

/// `count` equal diameters `diameter` (> 0).
std::vector<double> equal_diameters(std::size_t count, double diameter);

/// Number of large spheres N_L in a binary mixture of `count` spheres whose share of the sphere
/// volume is as close to `large_volume_fraction` as whole spheres allow (the rule of
/// binary_diameters). Validates as binary_diameters does.
std::size_t binary_large_count(std::size_t count, double large_diameter, double small_diameter,
                               double large_volume_fraction);

/// A binary mixture of `count` spheres: large spheres of `large_diameter` and small spheres of
/// `small_diameter`, with the number of large spheres N_L chosen so that their share of the total
/// sphere volume is as close to `large_volume_fraction` (phi_L of the paper) as whole spheres
/// allow: N_L is the whole number next to phi_L N d_S^3 / ((1 - phi_L) d_L^3 + phi_L d_S^3) whose
/// volume share is nearer phi_L. Large spheres come first.
std::vector<double> binary_diameters(std::size_t count, double large_diameter,
                                     double small_diameter, double large_volume_fraction);

/// Share of the total sphere volume held by spheres of diameter >= `threshold`.
double volume_fraction_at_least(const std::vector<double>& diameters, double threshold);

/// Checks an explicit list of diameters: non-empty, each finite and > 0. `source` names where the
/// list came from in the error message.
void validate_diameters(const std::vector<double>& diameters, const char* source);

}  // namespace pebblepack::psd
