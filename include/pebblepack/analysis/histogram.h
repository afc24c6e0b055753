#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pebblepack::analysis {

/// A histogram of real values in equal bins.
struct Histogram {
  std::vector<double> lower;                ///< lower edge of each bin
  std::vector<double> upper;                ///< upper edge of each bin
  std::vector<std::size_t> count;           ///< values in each bin
  std::vector<double> probability_density;  ///< count / (total * bin width)
};

/// The histogram of those `values` whose `mask` entry is non-zero (all if `mask` is empty), in
/// bins of `bin_width` from `lower` up to the bin holding the largest value (>= `upper`
/// guaranteed). Values below `lower` go into the first bin. Throws std::invalid_argument for a
/// bin width <= 0 or `upper` <= `lower`.
Histogram histogram(const std::vector<double>& values, const std::vector<std::uint8_t>& mask,
                    double lower, double upper, double bin_width);

}  // namespace pebblepack::analysis
