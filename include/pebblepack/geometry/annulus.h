#pragma once

#include "pebblepack/geometry/container.h"

namespace pebblepack::geometry {

/// The annular gap R_i^2 <= x^2 + y^2 <= R_o^2, 0 <= z <= H between two coaxial cylinders,
/// axis z through the origin (the pin-type breeder bed); the ends rigid plates or (periodic_z)
/// wrapping around.
class Annulus final : public Container {
 public:
  /// An annulus with 0 < inner_radius < outer_radius and height > 0 (all finite).
  Annulus(double inner_radius, double outer_radius, double height, bool periodic_z = false);

  /// Inner radius R_i.
  double inner_radius() const { return inner_radius_; }
  /// Outer radius R_o.
  double outer_radius() const { return outer_radius_; }
  /// Height H.
  double height() const { return height_; }

  std::string shape() const override { return "annulus"; }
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
  double inner_radius_;
  double outer_radius_;
  double height_;
  bool periodic_z_;
};

}  // namespace pebblepack::geometry
