#pragma once

#include "pebblepack/geometry/container.h"

namespace pebblepack::geometry {

/// The vessel of a pebble-bed reactor core with its discharge cone, axis z through the origin:
/// a cone frustum widening from the outlet radius r_o at z = 0 to the radius R at
/// z = h_c = (R - r_o) / tan(alpha), alpha the angle between the cone's surface and the axis,
/// topped by the circular cylinder of radius R from z = h_c to z = h_c + H. Every wall is rigid:
/// the cone, the curved side, the flat lid at the top and the flat outlet plate (a closed
/// outlet) at z = 0, which for r_o = 0 shrinks to the cone's tip.
class ConicalCylinder final : public Container {
 public:
  /// A vessel whose cylinder has `radius` and `height` (each finite and > 0), whose cone makes
  /// `cone_half_angle` (radians, in (0, pi/2)) with the axis and ends at `outlet_radius`
  /// (finite, in [0, radius)).
  ConicalCylinder(double radius, double height, double cone_half_angle, double outlet_radius);

  /// Radius R of the cylindrical part (the cone's widest).
  double radius() const { return radius_; }
  /// Height H of the cylindrical part.
  double height() const { return height_; }
  /// Angle alpha between the cone's surface and the axis, in radians.
  double cone_half_angle() const { return cone_half_angle_; }
  /// Radius r_o of the outlet plate at z = 0 (0: the cone comes to a point).
  double outlet_radius() const { return outlet_radius_; }
  /// Height h_c = (R - r_o) / tan(alpha) of the cone.
  double cone_height() const { return cone_height_; }
  /// Height h_c + H of the whole vessel.
  double total_height() const { return total_height_; }

  /// Distances from `point` to each of the four walls, each to its nearest point on that wall
  /// (the face itself, not its extension): the outlet plate, the cone, the curved side and the
  /// lid, in that order. An outlet of radius 0 is a point, the cone's tip.
  std::array<double, 4> wall_distances(const core::Vec3& point) const;

  std::string shape() const override { return "conical_cylinder"; }
  ShapeRef shape_ref() const override { return this; }
  double volume() const override;
  core::Aabb bounding_box() const override;
  std::array<bool, 3> periodic_axes() const override { return {false, false, false}; }
  double inradius() const override { return inradius_; }
  core::Vec3 sample_interior(core::RandomEngine& engine, double clearance) const override;
  double signed_distance(const core::Vec3& point, core::Vec3* inward_normal) const override;
  core::Vec3 push_inside(const core::Vec3& centre, double radius) const override;
  std::unique_ptr<Container> scaled(double factor) const override;
  std::unique_ptr<Container> clone() const override;

 private:
  double radius_;
  double height_;
  double cone_half_angle_;
  double outlet_radius_;
  double sin_;           // sin(alpha)
  double cos_;           // cos(alpha)
  double cone_height_;   // h_c
  double total_height_;  // h_c + H
  double slant_;         // length (R - r_o) / sin(alpha) of the cone's generatrix
  double centre_z_;      // height of the centre of the largest inscribed ball, on the axis
  double inradius_;      // signed_distance at that centre
};

}  // namespace pebblepack::geometry
