#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pebblepack/core/vec3.h"

namespace pebblepack::packing {

/// How a packing run ended.
enum class PackingStatus {
  converged,       ///< r~_out <= r~_in was reached: the packing is final
  target_reached,  ///< target mode: r~_in >= r~* was reached, so phi = phi* exactly
  not_reached,     ///< target mode: phi* was not reached within the iteration budget; the packing
                   ///< is the best (densest overlap-free state) found
  stopped,         ///< ended early by a run limit (max_iterations, max_seconds): the packing is
                   ///< the current state at its inner radii, overlap-free but not yet jammed
};

/// Name of a status as written to summary.json ("converged", "target reached", "not reached", "stopped").
std::string to_string(PackingStatus status);

/// A finished packing in physical units, with the figures of the run that made it.
struct Packing {
  std::vector<core::Vec3> centres;  ///< sphere centres; along periodic axes wrapped into [0, L)
  std::vector<double> radii;        ///< sphere radii, index-aligned with `centres`
  core::Vec3 box_edges;             ///< periodic box: the final edge lengths Lx, Ly, Lz;
                                    ///< other containers: the bounding box extent
  double container_volume = 0.0;    ///< volume of the final container
  /// Realised diameters over requested ones (the same for every sphere): 1 for a periodic box,
  /// whose size follows the spheres; in a fixed container, r~_final / r~_requested.
  double diameter_scale = 1.0;
  double target_packing_fraction = 0.0;  ///< phi* of target mode; 0 without a target

  PackingStatus status = PackingStatus::converged;
  std::uint64_t iterations = 0;                   ///< Jodrey-Tory iterations performed
  double packing_fraction = 0.0;                  ///< final phi: sphere volume / container volume
  double initial_nominal_packing_fraction = 0.0;  ///< phi_n at the start (1 unless limited)
  double inner_radius_scale = 0.0;    ///< final r~_in, in the engine's dimensionless units
  double outer_radius_scale = 0.0;    ///< final r~_out, in the engine's dimensionless units
  double length_scale = 0.0;          ///< physical length of one engine unit
  double max_relative_overlap = 0.0;  ///< largest overlap / contact distance found by verification
  /// Largest depth by which a sphere crosses a wall, relative to its radius (0 if none).
  double max_relative_wall_overlap = 0.0;
};

}  // namespace pebblepack::packing
