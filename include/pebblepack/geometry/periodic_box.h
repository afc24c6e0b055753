#pragma once

#include "pebblepack/geometry/container.h"

namespace pebblepack::geometry {

/// The box [0,Lx]x[0,Ly]x[0,Lz], periodic along all three axes: no walls.
class PeriodicBox final : public Container {
 public:
  /// A box with the given edge lengths (each > 0).
  explicit PeriodicBox(const core::Vec3& edges = {1.0, 1.0, 1.0});

  /// Edge lengths Lx, Ly, Lz.
  const core::Vec3& edges() const { return edges_; }
  /// `point` mapped into [0, L) along every axis.
  core::Vec3 wrap(const core::Vec3& point) const;
  /// The periodic image of b - a of smallest length (minimum image).
  core::Vec3 minimum_image(const core::Vec3& a, const core::Vec3& b) const;

  std::string shape() const override { return "periodic_box"; }
  ShapeRef shape_ref() const override { return this; }
  double volume() const override;
  core::Aabb bounding_box() const override;
  std::array<bool, 3> periodic_axes() const override { return {true, true, true}; }
  bool scales_with_packing() const override { return true; }
  double inradius() const override;
  core::Vec3 sample_interior(core::RandomEngine& engine, double clearance) const override;
  double signed_distance(const core::Vec3& point, core::Vec3* inward_normal) const override;
  core::Vec3 push_inside(const core::Vec3& centre, double radius) const override;
  std::unique_ptr<Container> scaled(double factor) const override;
  std::unique_ptr<Container> clone() const override;

 private:
  core::Vec3 edges_;
};

}  // namespace pebblepack::geometry
