#pragma once

#include "pebblepack/geometry/container.h"

namespace pebblepack::geometry {

/// The box [0,Lx]x[0,Ly]x[0,Lz] of fixed size with rigid walls, each axis walled or periodic:
/// {x, y} periodic is a slab between two plates, all three periodic a fixed-size periodic box.
class Box final : public Container {
 public:
  /// A box with the given edge lengths (each finite and > 0) and periodic axes.
  explicit Box(const core::Vec3& edges, std::array<bool, 3> periodic = {false, false, false});

  /// Edge lengths Lx, Ly, Lz.
  const core::Vec3& edges() const { return edges_; }

  std::string shape() const override { return "box"; }
  ShapeRef shape_ref() const override { return this; }
  double volume() const override;
  core::Aabb bounding_box() const override;
  std::array<bool, 3> periodic_axes() const override { return periodic_; }
  double inradius() const override;
  core::Vec3 sample_interior(core::RandomEngine& engine, double clearance) const override;
  double signed_distance(const core::Vec3& point, core::Vec3* inward_normal) const override;
  core::Vec3 push_inside(const core::Vec3& centre, double radius) const override;
  std::unique_ptr<Container> scaled(double factor) const override;
  std::unique_ptr<Container> clone() const override;

 private:
  core::Vec3 edges_;
  std::array<bool, 3> periodic_;
};

}  // namespace pebblepack::geometry
