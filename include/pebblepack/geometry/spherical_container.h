#pragma once

#include "pebblepack/geometry/container.h"

namespace pebblepack::geometry {

/// The spherical container |x| <= R centred at the origin, with a rigid wall.
class SphericalContainer final : public Container {
 public:
  /// A sphere of `radius` (finite, > 0).
  explicit SphericalContainer(double radius);

  /// Radius R.
  double radius() const { return radius_; }

  std::string shape() const override { return "sphere"; }
  ShapeRef shape_ref() const override { return this; }
  double volume() const override;
  core::Aabb bounding_box() const override;
  std::array<bool, 3> periodic_axes() const override { return {false, false, false}; }
  double inradius() const override { return radius_; }
  core::Vec3 sample_interior(core::RandomEngine& engine, double clearance) const override;
  double signed_distance(const core::Vec3& point, core::Vec3* inward_normal) const override;
  core::Vec3 push_inside(const core::Vec3& centre, double radius) const override;
  std::unique_ptr<Container> scaled(double factor) const override;
  std::unique_ptr<Container> clone() const override;

 private:
  double radius_;
};

}  // namespace pebblepack::geometry
