#pragma once

#include <cstddef>
#include <vector>

#include "pebblepack/analysis/spheres.h"

namespace pebblepack::analysis {

/// Which neighbours form the bonds of the Steinhardt bond-orientational order parameters.
enum class NeighbourRule {
  cutoff,   ///< every centre within `cutoff` mean diameters
  nearest,  ///< the `nearest` closest centres
};

struct BondOrderParameters {
  NeighbourRule rule = NeighbourRule::cutoff;
  double cutoff = 1.2;       ///< rule cutoff: in mean diameters (> 0)
  std::size_t nearest = 12;  ///< rule nearest: number of neighbours (>= 1)
  /// Means over interior spheres: centre at least this many mean diameters from every wall.
  double interior_wall_distance = 1.0;
};

/// Steinhardt q4 and q6 (Steinhardt, Nelson & Ronchetti 1983).
struct BondOrder {
  std::vector<double> q4;  ///< local q4 of every sphere (0 for a sphere without neighbours)
  std::vector<double> q6;  ///< local q6 of every sphere
  std::vector<std::size_t> neighbour_count;  ///< bonds of every sphere
  double mean_q4 = 0.0;          ///< mean local q4 over interior spheres
  double mean_q6 = 0.0;          ///< mean local q6 over interior spheres
  double global_q4 = 0.0;        ///< Q4 from q4m averaged over all bonds of interior spheres
  double global_q6 = 0.0;        ///< Q6 likewise
  double mean_neighbours = 0.0;  ///< mean bonds per interior sphere
  std::size_t interior_count = 0;
};

/// Bond-order parameters of every sphere; throws std::invalid_argument for bad parameters.
BondOrder bond_order(const Spheres& spheres, const geometry::Container& container,
                     const BondOrderParameters& parameters);

}  // namespace pebblepack::analysis
