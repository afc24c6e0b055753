#pragma once

#include <cstdint>

#include <pcg_random.hpp>

namespace pebblepack::core {

/// The project's random engine: PCG-64, explicitly seeded by the caller.
using RandomEngine = pcg64;

/// Engine for a seed and an independent stream number (pcg64's stream selector).
inline RandomEngine make_random_engine(std::uint64_t seed, std::uint64_t stream = 0) {
  return RandomEngine(seed, stream);
}

/// Uniform double in [0, 1) from the top 53 bits of one engine output. Written here rather than
/// taken from <random>, whose distributions differ between standard libraries.
inline double uniform01(RandomEngine& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

/// Uniform integer in [0, n) by Lemire's multiply-shift with rejection (unbiased), n > 0.
inline std::uint64_t uniform_index(RandomEngine& engine, std::uint64_t n) {
  __extension__ using Wide = unsigned __int128;
  const std::uint64_t threshold = (0 - n) % n;
  for (;;) {
    const std::uint64_t r = engine();
    const Wide m = static_cast<Wide>(r) * n;
    if (static_cast<std::uint64_t>(m) >= threshold) return static_cast<std::uint64_t>(m >> 64);
  }
}

}  // namespace pebblepack::core
