#pragma once

#include <cstdint>

namespace pebblepack::core {

/// A snapshot of a running packing, handed to a ProgressObserver.
struct Progress {
  std::uint64_t iterations = 0;           ///< iterations done so far
  double nominal_packing_fraction = 0.0;  ///< phi_n, from the outer radius
  double true_packing_fraction = 0.0;     ///< phi_t, from the inner radius
};

/// Receives progress reports from long computations; the library itself never prints.
class ProgressObserver {
 public:
  virtual ~ProgressObserver() = default;
  /// Called every few hundred thousand iterations and once at the end.
  virtual void report(const Progress& progress) = 0;
};

}  // namespace pebblepack::core
