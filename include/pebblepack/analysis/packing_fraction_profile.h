#pragma once

#include <string>
#include <vector>

#include "pebblepack/analysis/spheres.h"

namespace pebblepack::analysis {

/// A packing-factor profile: the container cut into bins along one coordinate, each with the
/// volume of sphere material inside it and its own volume (both exact or from quadrature with a
/// stated error, docs/analysis.md). Bins are contiguous, of equal width except the last, and cover
/// the whole range of the coordinate inside the container, so that
/// sum(sphere_volume) = total sphere volume and sum(bin_volume) = container volume.
struct Profile {
  /// The coordinate binned: "r" (distance from the axis of a cylinder or annulus, or from the
  /// centre of a sphere container), "z", or "wall_distance" (distance from the nearest wall).
  std::string coordinate;
  std::vector<double> lower;          ///< lower edge of each bin
  std::vector<double> upper;          ///< upper edge of each bin
  std::vector<double> sphere_volume;  ///< volume of sphere material in each bin
  std::vector<double> bin_volume;     ///< volume of the container in each bin

  /// sphere_volume[i] / bin_volume[i] (0 for a bin of zero volume).
  double packing_fraction(std::size_t i) const;
};

/// Bin width of the profiles: 0 means mean_diameter / 20 (the default).
struct ProfileParameters {
  double bin_width = 0.0;
};

/// Global packing fraction: total sphere volume / container volume.
double packing_fraction(const Spheres& spheres, const geometry::Container& container);

/// Whether `container` has a radial profile: a cylinder, an annulus or a conical-bottom cylinder
/// (about the z axis), a sphere container (about its centre).
bool has_radial_profile(const geometry::Container& container);

/// Radial profile: cylinder, annulus and conical-bottom cylinder (distance from the z axis),
/// sphere container (distance from its centre). Throws std::invalid_argument for other shapes.
Profile radial_profile(const Spheres& spheres, const geometry::Container& container,
                       const ProfileParameters& parameters);

/// Axial profile along z over the container's bounding box in z, any container.
Profile axial_profile(const Spheres& spheres, const geometry::Container& container,
                      const ProfileParameters& parameters);

/// Profile against the distance from the nearest wall, any container with at least one wall
/// (meshes included); throws std::invalid_argument for a container without walls.
Profile wall_distance_profile(const Spheres& spheres, const geometry::Container& container,
                              const ProfileParameters& parameters);

}  // namespace pebblepack::analysis
