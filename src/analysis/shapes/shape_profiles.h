#pragma once

// Internal to the packing-factor profiles (src/analysis): what each container shape contributes
// to the radial, axial and wall-distance profiles, one source file per shape beside this header
// (docs/design.md, "Adding a container shape"). packing_fraction_profile.cpp visits the shape
// and calls these; a shape without a closed form leaves the wall distance to the general path
// (profile/plane_clipping.h).

#include <cstddef>
#include <functional>
#include <vector>

#include "pebblepack/analysis/packing_fraction_profile.h"
#include "pebblepack/geometry/shapes.h"

namespace pebblepack::analysis::profile {

/// The container's volume below the height z (the axial profile's bin volumes).
using VolumeBelow = std::function<double(double)>;

/// The axial cross-section of each shape, its bounding box starting at z0.
VolumeBelow volume_below(const geometry::PeriodicBox& box, double z0);
VolumeBelow volume_below(const geometry::Box& box, double z0);
VolumeBelow volume_below(const geometry::Cylinder& cylinder, double z0);
VolumeBelow volume_below(const geometry::Annulus& annulus, double z0);
VolumeBelow volume_below(const geometry::SphericalContainer& sphere, double z0);
VolumeBelow volume_below(const geometry::TriangleMesh& mesh, double z0);
VolumeBelow volume_below(const geometry::ConicalCylinder& vessel, double z0);

/// The radial profile of the spheres, in bins of `width` (`who` names the caller in messages):
/// distance from the axis of a cylinder, an annulus or a conical-bottom cylinder, from the
/// centre of a sphere container.
Profile radial_profile_of(const geometry::Cylinder& cylinder, const Spheres& spheres,
                          double width, const char* who);
Profile radial_profile_of(const geometry::Annulus& annulus, const Spheres& spheres, double width,
                          const char* who);
Profile radial_profile_of(const geometry::SphericalContainer& sphere, const Spheres& spheres,
                          double width, const char* who);
Profile radial_profile_of(const geometry::ConicalCylinder& vessel, const Spheres& spheres,
                          double width, const char* who);

/// The radial profile between the cylinders of radii `inner` and `outer` over `height`, each
/// sphere cut into cylindrical shells about the z axis (cylinder and annulus).
Profile shell_radial_profile(double inner, double outer, double height, const Spheres& spheres,
                             double width, const char* who);

/// How the wall-distance profile treats a shape in closed form. The points at least w from
/// every wall form a shape of the same kind (the box, cylinder, annulus or ball shrunk by w),
/// whose volume is a closed form and whose intersection with a sphere is a sphere-sphere lens
/// or a slice integral. An empty model (no region_volume) sends the shape to the general path.
struct WallDistanceModel {
  /// Volume of {wall distance >= w}.
  std::function<double(double)> region_volume;
  /// Volume of sphere i at least w from every wall.
  std::function<double(std::size_t, double)> sphere_in_region;
  /// Exact fast path (may be empty): a sphere whose wall distance is, over all of it, the
  /// distance to one plane wall (spherical caps) or to one cylindrical wall (the shells of the
  /// radial profile) is added to the bins; returns false when the sphere sees more than one wall
  /// (edges, rims, corners, medial surfaces).
  std::function<bool(std::size_t, std::vector<double>&)> one_wall;
};

/// The closed-form wall-distance model of each shape with one, for the spheres binned into
/// `profile` (bins of `width`); the model refers to `spheres` and `profile`, which must outlive
/// it.
WallDistanceModel wall_distance_model(const geometry::Box& box, const Spheres& spheres,
                                      const Profile& profile, double width);
WallDistanceModel wall_distance_model(const geometry::Cylinder& cylinder, const Spheres& spheres,
                                      const Profile& profile, double width);
WallDistanceModel wall_distance_model(const geometry::Annulus& annulus, const Spheres& spheres,
                                      const Profile& profile, double width);
WallDistanceModel wall_distance_model(const geometry::SphericalContainer& sphere,
                                      const Spheres& spheres, const Profile& profile,
                                      double width);
WallDistanceModel wall_distance_model(const geometry::ConicalCylinder& vessel,
                                      const Spheres& spheres, const Profile& profile,
                                      double width);

}  // namespace pebblepack::analysis::profile
