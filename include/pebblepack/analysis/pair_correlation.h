#pragma once

#include <cstddef>
#include <vector>

#include "pebblepack/analysis/spheres.h"

namespace pebblepack::analysis {

/// Radial distribution function g(r) of sphere centres. Lengths in mean diameters.
struct PairCorrelationParameters {
  double max_distance = 3.0;   ///< largest r, in mean diameters (> 0)
  double bin_width = 0.01;     ///< in mean diameters (> 0)
  /// Reference spheres in a container with walls: centre at least this many mean diameters from
  /// every wall (periodic boxes: every sphere).
  double interior_wall_distance = 1.0;
};

/// g(r) and the cumulative neighbour count N(r) (mean number of other centres within r of a
/// reference centre). In a container, each reference sphere's shell counts are divided by the
/// volume of the shell that lies inside the container (edge correction, docs/analysis.md).
struct PairCorrelation {
  std::vector<double> lower;       ///< bin lower edges (length units)
  std::vector<double> upper;       ///< bin upper edges (length units)
  std::vector<double> g;           ///< g(r) of each bin
  std::vector<double> cumulative;  ///< N(upper[i]): mean neighbours within the upper edge
  std::size_t reference_count = 0; ///< reference spheres used
  double number_density = 0.0;     ///< N / container volume
};

/// g(r) of the packing; throws std::invalid_argument for non-positive parameters, or when
/// max_distance reaches half a periodic edge.
PairCorrelation pair_correlation(const Spheres& spheres, const geometry::Container& container,
                                 const PairCorrelationParameters& parameters);

/// Fraction of the sphere (surface) of `radius` (> 0) about `centre` that lies inside
/// `container`: the quadrature of the g(r) edge correction, 512 spherical-Fibonacci directions
/// about the inward normal of the wall nearest `centre`: exact to 1/512 where one flat wall or a
/// sphere container cuts the sphere, within 0.0075 at curved walls, edges and corners. 1 when
/// the sphere clears every wall.
double shell_inside_fraction(const geometry::Container& container, const core::Vec3& centre,
                             double radius);

}  // namespace pebblepack::analysis
