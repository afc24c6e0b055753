#pragma once

#include <vector>

namespace pebblepack::io {

/// The atom types (LAMMPS/LIGGGHTS) and size classes (VTK) of a packing's spheres.
struct SphereTypes {
  /// Type of every sphere, 1 .. count, index-aligned with the radii; type 1 holds the largest.
  std::vector<int> types;
  /// Largest diameter of each type, type 1 first (descending).
  std::vector<double> diameters;
  /// True when each type is one distinct diameter; false when types are size classes
  /// (grid::size_class: diameters within a factor 2, numbered consecutively from the largest).
  bool by_diameter = true;
  int count() const { return static_cast<int>(diameters.size()); }
};

/// Most distinct diameters given one type each; more make size classes.
constexpr int MAX_DISTINCT_DIAMETER_TYPES = 16;

/// The types of spheres of `radii` (> 0): one per distinct diameter when there are at most
/// MAX_DISTINCT_DIAMETER_TYPES of them (mono, binary, discrete packings), else one per occupied
/// grid::size_class relative to the largest diameter. Throws std::invalid_argument for a radius
/// that is not finite and > 0.
SphereTypes sphere_types(const std::vector<double>& radii);

}  // namespace pebblepack::io
