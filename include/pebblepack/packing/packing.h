#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pebblepack/core/vec3.h"

namespace pebblepack::packing {

/// How a packing run ended.
enum class PackingStatus {
  converged,  ///< r_out <= r_in was reached: the packing is final
};

/// Name of a status as written to summary.json ("converged").
std::string to_string(PackingStatus status);

/// A finished packing in physical units, with the figures of the run that made it.
struct Packing {
  std::vector<core::Vec3> centres;  ///< sphere centres; periodic boxes: wrapped into [0, L)
  std::vector<double> radii;        ///< sphere radii, index-aligned with `centres`
  core::Vec3 box_edges;             ///< periodic box: the final edge lengths Lx, Ly, Lz
  double container_volume = 0.0;    ///< volume of the final container

  PackingStatus status = PackingStatus::converged;
  std::uint64_t iterations = 0;                   ///< Jodrey-Tory iterations performed
  double packing_fraction = 0.0;                  ///< final phi: sphere volume / container volume
  double initial_nominal_packing_fraction = 0.0;  ///< phi_n at the start (1 unless limited)
  double inner_radius_scale = 0.0;    ///< final r~_in, in the engine's dimensionless units
  double outer_radius_scale = 0.0;    ///< final r~_out, in the engine's dimensionless units
  double length_scale = 0.0;          ///< physical length of one engine unit
  double max_relative_overlap = 0.0;  ///< largest overlap / contact distance found by verification
};

}  // namespace pebblepack::packing
