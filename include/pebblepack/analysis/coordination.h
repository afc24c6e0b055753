#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pebblepack/analysis/spheres.h"

namespace pebblepack::analysis {

/// The paper's contact criterion (section 5.2): spheres I and J touch when the gap between their
/// surfaces is below contact_shell * (r_I + r_J) / 2 (equal spheres: a shell of contact_shell * r
/// around each; the paper's 0.025 means centre distance < 1.0125 d). A sphere touches a wall when
/// the gap between its surface and the wall is below contact_shell * r_I.
struct CoordinationParameters {
  double contact_shell = 0.025;  ///< epsilon, >= 0
  /// Interior spheres, over which the histogram and mean are taken: centre at least this many
  /// mean diameters from every wall (default 1: the first layer at the wall is left out).
  double interior_wall_distance = 1.0;
};

/// Coordination numbers of a packing.
struct Coordination {
  std::vector<std::uint32_t> contacts;       ///< sphere-sphere contacts of every sphere
  std::vector<std::uint32_t> wall_contacts;  ///< walls every sphere touches (not in `contacts`)
  std::vector<std::uint8_t> interior;        ///< 1 for the interior spheres
  std::size_t interior_count = 0;            ///< number of interior spheres
  /// histogram[k]: interior spheres with exactly k sphere-sphere contacts (k = 0..max).
  std::vector<std::size_t> histogram;
  double mean = 0.0;                    ///< mean contacts over interior spheres (0 if none)
  std::size_t contact_count = 0;        ///< sphere-sphere contacts, each pair once, all spheres
  std::size_t wall_contact_count = 0;   ///< sphere-wall contacts, all spheres
};

/// Coordination numbers of every sphere; throws std::invalid_argument for a negative shell.
Coordination coordination(const Spheres& spheres, const geometry::Container& container,
                          const CoordinationParameters& parameters);

}  // namespace pebblepack::analysis
