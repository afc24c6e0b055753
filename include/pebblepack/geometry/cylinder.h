#pragma once

#include "pebblepack/geometry/container.h"

namespace pebblepack::geometry {

/// The circular cylinder x^2 + y^2 <= R^2, 0 <= z <= H, axis z through the origin: a rigid
/// curved wall and rigid end plates, or (periodic_z) a long tube whose ends wrap around.
class Cylinder final : public Container {
 public:
  /// A cylinder of `radius` and `height` (each finite and > 0).
  Cylinder(double radius, double height, bool periodic_z = false);

  /// Radius R.
  double radius() const { return radius_; }
  /// Height H.
  double height() const { return height_; }

  std::string shape() const override { return "cylinder"; }
  ShapeRef shape_ref() const override { return this; }
  double volume() const override;
  core::Aabb bounding_box() const override;
  std::array<bool, 3> periodic_axes() const override { return {false, false, periodic_z_}; }
  double inradius() const override;
  core::Vec3 sample_interior(core::RandomEngine& engine, double clearance) const override;
  double signed_distance(const core::Vec3& point, core::Vec3* inward_normal) const override;
  core::Vec3 push_inside(const core::Vec3& centre, double radius) const override;
  std::unique_ptr<Container> scaled(double factor) const override;
  std::unique_ptr<Container> clone() const override;

 private:
  double radius_;
  double height_;
  bool periodic_z_;
};

}  // namespace pebblepack::geometry
