#pragma once

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <variant>

#include "pebblepack/core/aabb.h"
#include "pebblepack/core/random.h"
#include "pebblepack/core/vec3.h"

namespace pebblepack::geometry {

class PeriodicBox;
class Box;
class Cylinder;
class Annulus;
class SphericalContainer;
class TriangleMesh;
class ConicalCylinder;

/// A container as its concrete shape: the closed set of shapes (docs/design.md, "Adding a
/// container shape"). Code with per-shape behaviour visits it (geometry::visit below), so the
/// compiler names every caller that does not handle a shape added here.
using ShapeRef = std::variant<const PeriodicBox*, const Box*, const Cylinder*, const Annulus*,
                              const SphericalContainer*, const TriangleMesh*,
                              const ConicalCylinder*>;

/// A region that spheres are packed into: rigid walls, periodic axes, or both.
/// The Jodrey-Tory engine talks to containers only through this interface.
class Container {
 public:
  virtual ~Container() = default;

  /// Short name of the shape as used in config files ("periodic_box", "cylinder", ...).
  virtual std::string shape() const = 0;
  /// This container as its concrete shape (see geometry::visit).
  virtual ShapeRef shape_ref() const = 0;
  /// Volume of the region.
  virtual double volume() const = 0;
  /// Smallest axis-aligned box holding the region; for periodic axes, one period.
  virtual core::Aabb bounding_box() const = 0;
  /// Which of x, y, z wrap around.
  virtual std::array<bool, 3> periodic_axes() const = 0;
  /// Whether the container's size follows from the final packing rather than being fixed: true
  /// only for the dimensionless periodic box (docs/design.md §1.9).
  virtual bool scales_with_packing() const { return false; }
  /// Radius of the largest sphere that fits inside (infinity where no wall bounds the region):
  /// the largest `clearance` sample_interior accepts.
  virtual double inradius() const = 0;
  /// A point drawn uniformly from the points of the region at least `clearance` from every wall
  /// (0 <= clearance <= inradius(), else std::invalid_argument). Coordinates along periodic axes
  /// lie in one period of the bounding box.
  virtual core::Vec3 sample_interior(core::RandomEngine& engine, double clearance) const = 0;
  /// Signed distance from `point` to the nearest wall, positive inside; `inward_normal`, if
  /// given, receives the unit normal of that wall pointing into the region.
  virtual double signed_distance(const core::Vec3& point, core::Vec3* inward_normal) const = 0;
  /// The centre of a sphere of `radius` (<= inradius()) at `centre` after shifting it along the
  /// inward wall normals until it no longer crosses any wall (paper section 4.1): the result has
  /// signed_distance >= radius. Returns `centre` unchanged, bit for bit, when the sphere already
  /// clears every wall. Coordinates along periodic axes are never changed.
  virtual core::Vec3 push_inside(const core::Vec3& centre, double radius) const = 0;
  /// The same container with every length multiplied by `factor` (> 0).
  virtual std::unique_ptr<Container> scaled(double factor) const = 0;
  /// A copy of this container.
  virtual std::unique_ptr<Container> clone() const = 0;
};

/// A visitor made of one handler per shape (lambdas taking `const Shape&`).
template <class... Handlers>
struct Overloaded : Handlers... {
  using Handlers::operator()...;
};

/// Calls the handler among `handlers` that takes `container`'s concrete shape, as
/// `handler(const Shape&)`, and returns its result. Without a catch-all (`const auto&`) handler,
/// a shape no handler takes is a compile error: that is the point.
template <class... Handlers>
decltype(auto) visit(const Container& container, Handlers&&... handlers) {
  Overloaded<std::decay_t<Handlers>...> overloaded{std::forward<Handlers>(handlers)...};
  return std::visit([&](const auto* shape) -> decltype(auto) { return overloaded(*shape); },
                    container.shape_ref());
}

}  // namespace pebblepack::geometry
