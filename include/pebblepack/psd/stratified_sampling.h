#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "pebblepack/core/random.h"

namespace pebblepack::psd {

/// A uniform number in the open interval (0, 1): core::uniform01 moved off 0 by half its
/// resolution (2^-54), so that a quantile function is never asked for its end points.
inline double open_uniform01(core::RandomEngine& engine) {
  return core::uniform01(engine) + 0x1.0p-54;
}

/// Shuffles `values` in place (Fisher-Yates with core::uniform_index), so that their order
/// carries no information about their size.
inline void shuffle(std::vector<double>& values, core::RandomEngine& engine) {
  for (std::size_t i = values.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(core::uniform_index(engine, i));
    std::swap(values[i - 1], values[j]);
  }
}

/// `count` values drawn by stratified inverse-CDF sampling, then shuffled: value k is
/// `quantile((k + u_k) / count)` with u_k uniform in (0, 1) from `engine` (p kept below 1), so that
/// each of the `count` equal-probability strata holds exactly one value. The sample follows the
/// distribution with far less noise than independent draws (the number CDF of the sample is within
/// 1/count of the distribution's everywhere). `quantile` maps p in (0, 1) to a diameter.
template <class Quantile>
std::vector<double> stratified_sample(std::size_t count, const Quantile& quantile,
                                      core::RandomEngine& engine) {
  std::vector<double> values(count);
  const double n = static_cast<double>(count);
  // The largest double below 1: (k + u) / count may round up to 1 in the last stratum.
  constexpr double BELOW_ONE = 1.0 - 0x1.0p-53;
  for (std::size_t k = 0; k < count; ++k) {
    const double p = (static_cast<double>(k) + open_uniform01(engine)) / n;
    values[k] = quantile(p < BELOW_ONE ? p : BELOW_ONE);
  }
  shuffle(values, engine);
  return values;
}

}  // namespace pebblepack::psd
