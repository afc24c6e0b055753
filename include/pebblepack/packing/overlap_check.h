#pragma once

#include <vector>

#include "pebblepack/core/vec3.h"
#include "pebblepack/geometry/container.h"

namespace pebblepack::packing {

/// Largest overlap of any two spheres relative to their contact distance,
/// max over pairs of (r_I + r_J - |x_I - x_J|) / (r_I + r_J), or 0 if no two spheres overlap.
/// Grid-accelerated over all pairs in reach; minimum image along periodic axes.
double max_relative_overlap(const std::vector<core::Vec3>& centres,
                            const std::vector<double>& radii, const geometry::Container& container);

/// Throws std::runtime_error if two spheres overlap by more than `relative_tolerance` of their
/// contact distance; returns max_relative_overlap otherwise. Every packing is checked this way
/// before the engine returns it.
double verify_no_overlap(const std::vector<core::Vec3>& centres, const std::vector<double>& radii,
                         const geometry::Container& container, double relative_tolerance = 1e-9);

/// Largest depth by which a sphere crosses a wall of `container`, relative to its radius,
/// max over spheres of (r_I - signed_distance(x_I)) / r_I, or 0 if every sphere is inside.
double max_relative_wall_overlap(const std::vector<core::Vec3>& centres,
                                 const std::vector<double>& radii,
                                 const geometry::Container& container);

/// Throws std::runtime_error if a sphere crosses a wall by more than `relative_tolerance` of its
/// radius; returns max_relative_wall_overlap otherwise. Every packing is checked this way before
/// the engine returns it.
double verify_inside(const std::vector<core::Vec3>& centres, const std::vector<double>& radii,
                     const geometry::Container& container, double relative_tolerance = 1e-9);

}  // namespace pebblepack::packing
