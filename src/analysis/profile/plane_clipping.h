#pragma once

// Internal to the packing-factor profiles (src/analysis): the wall-distance profile of any
// container from its signed distance alone (meshes), by cells over which the distance is taken
// as affine, with exact fast paths for spheres that see up to four plane walls.

#include <vector>

#include "pebblepack/analysis/packing_fraction_profile.h"
#include "pebblepack/core/vec3.h"
#include "pebblepack/geometry/container.h"

namespace pebblepack::analysis::profile {

/// The container's volume in each wall-distance bin of `profile`, into profile.bin_volume.
void general_bin_volumes(const geometry::Container& container, double width, Profile& profile);

/// Adds the material of the sphere (centre `c`, radius `r`) to its wall-distance bins.
void general_sphere_cells(const geometry::Container& container, const Profile& profile,
                          double width, const core::Vec3& c, double r, std::vector<double>& bins);

}  // namespace pebblepack::analysis::profile
