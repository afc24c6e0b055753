#include "pebblepack/geometry/conical_cylinder.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "walls.h"

namespace pebblepack::geometry {

// The vessel is a convex solid of revolution. In the half-plane through the axis that holds a
// point, at distance rho from the axis and height z, it is the convex polygon with vertices
// (0, 0), (r_o, 0), (R, h_c), (R, T), (0, T), T = h_c + H, whose edges other than the axis are
// the walls: the outlet plate z = 0, the cone, the curved side rho = R and the lid z = T. The
// nearest point of the vessel, of its walls, or of any solid of revolution about z, lies in the
// point's own half-plane, so every question reduces to that polygon.

namespace {

constexpr double INF = std::numeric_limits<double>::infinity();

/// A point of a half-plane through the axis: distance `rho` from the axis, height `z`.
struct Meridian {
  double rho = 0.0;
  double z = 0.0;
};

/// A convex polygon in the (rho, z) half-plane, vertices counter-clockwise (a rectangle clipped
/// by one line has at most five). Degenerate edges (repeated vertices) may occur.
struct Profile {
  std::array<Meridian, 5> vertex;
  int count = 0;
};

/// Distance inside from (rho, z) to the cone's surface, the line rho = r_o + z tan(alpha) of the
/// half-plane: (r_o + z tan(alpha) - rho) cos(alpha). Its inward normal there is
/// (-cos(alpha), sin(alpha)). Every cone test goes through this one expression, so that
/// push_inside and sample_interior check exactly what signed_distance computes.
double cone_gap(double rho, double z, double outlet_radius, double sin_alpha, double cos_alpha) {
  return z * sin_alpha + (outlet_radius - rho) * cos_alpha;
}

/// The point of the segment [a, b] nearest to `q`; on the flat walls' and the side's segments
/// (a coordinate constant) the other coordinate clamped, so that q's is kept bit for bit.
Meridian nearest_on_segment(const Meridian& a, const Meridian& b, const Meridian& q) {
  const double dr = b.rho - a.rho;
  const double dz = b.z - a.z;
  if (dz == 0.0) return {std::clamp(q.rho, std::min(a.rho, b.rho), std::max(a.rho, b.rho)), a.z};
  if (dr == 0.0) return {a.rho, std::clamp(q.z, std::min(a.z, b.z), std::max(a.z, b.z))};
  const double length2 = dr * dr + dz * dz;
  if (!(length2 > 0.0)) return a;
  const double t = std::clamp(((q.rho - a.rho) * dr + (q.z - a.z) * dz) / length2, 0.0, 1.0);
  return {a.rho + t * dr, a.z + t * dz};
}

}  // namespace

ConicalCylinder::ConicalCylinder(double radius, double height, double cone_half_angle,
                                 double outlet_radius)
    : radius_(radius),
      height_(height),
      cone_half_angle_(cone_half_angle),
      outlet_radius_(outlet_radius) {
  detail::require_positive("ConicalCylinder", "radius", radius);
  detail::require_positive("ConicalCylinder", "height", height);
  if (!(cone_half_angle > 0.0 && cone_half_angle < 0.5 * std::numbers::pi)) {
    throw std::invalid_argument(fmt::format(
        "ConicalCylinder: cone_half_angle must be a finite number in (0, pi/2) radians (got {})",
        cone_half_angle));
  }
  if (!(outlet_radius >= 0.0) || !std::isfinite(outlet_radius)) {
    throw std::invalid_argument(fmt::format(
        "ConicalCylinder: outlet_radius must be a finite number >= 0 (got {})", outlet_radius));
  }
  if (!(outlet_radius < radius)) {
    throw std::invalid_argument(fmt::format(
        "ConicalCylinder: outlet_radius must be < radius (got {} and {})", outlet_radius, radius));
  }
  sin_ = std::sin(cone_half_angle);
  cos_ = std::cos(cone_half_angle);
  cone_height_ = (radius_ - outlet_radius_) * cos_ / sin_;
  total_height_ = cone_height_ + height_;
  slant_ = (radius_ - outlet_radius_) / sin_;
  // The largest inscribed ball. Its centre can be taken on the axis: the clearance
  // p -> signed_distance(p) is concave on a convex body, so the average of the rotated copies of
  // a best centre, which lies on the axis, is no worse. On the axis at height z the four walls
  // are at z (outlet plate), T - z (lid), R (side) and z sin(alpha) + r_o cos(alpha) (cone), and
  // f(z) = min of the four is maximised exactly where the decreasing T - z meets the rising
  // min(z, z sin(alpha) + r_o cos(alpha)): at z* = max(T / 2, (T - r_o cos(alpha)) /
  // (1 + sin(alpha))), f(z*) = min(R, T / 2, (R cos(alpha) + H sin(alpha)) / (1 + sin(alpha)))
  // (using h_c sin(alpha) = (R - r_o) cos(alpha)); where R is the least, z* is one of the best
  // centres. The inradius is taken as the computed signed_distance at z*, within rounding of
  // the closed form, so that this centre clears it exactly in floating point: push_inside and
  // sample_interior fall back on it when rounding leaves nothing else.
  centre_z_ = std::max(0.5 * total_height_, (total_height_ - outlet_radius_ * cos_) / (1.0 + sin_));
  inradius_ = signed_distance({0.0, 0.0, centre_z_}, nullptr);
}

double ConicalCylinder::volume() const {
  const double r = radius_;
  const double ro = outlet_radius_;
  return std::numbers::pi * (r * r * height_ + cone_height_ * (r * r + r * ro + ro * ro) / 3.0);
}

core::Aabb ConicalCylinder::bounding_box() const {
  return {{-radius_, -radius_, 0.0}, {radius_, radius_, total_height_}};
}

namespace {

/// The inset profile: the points of the (rho, z) half-plane at least `clearance` from every
/// wall, by the very expressions signed_distance tests inside. It is the rectangle
/// 0 <= rho <= R - clearance, clearance <= z <= T - clearance clipped by the inset cone line
/// cone_gap = clearance (Sutherland-Hodgman with one half-plane); count 0 when rounding leaves
/// it empty (clearance at the inradius). The rounded cone_gap is still monotone in rho and in z,
/// so at most two of the rectangle's edges cross the line: at most five vertices.
Profile inset_profile(double radius, double total_height, double outlet_radius, double sin_alpha,
                      double cos_alpha, double clearance) {
  const double rho_max = std::max(0.0, radius - clearance);
  const double z_low = clearance;
  const double z_high = std::max(clearance, total_height - clearance);
  const std::array<Meridian, 4> box{
      {{0.0, z_low}, {rho_max, z_low}, {rho_max, z_high}, {0.0, z_high}}};
  auto excess = [&](const Meridian& m) {
    return cone_gap(m.rho, m.z, outlet_radius, sin_alpha, cos_alpha) - clearance;
  };
  Profile clipped;
  for (int i = 0; i < 4; ++i) {
    const Meridian& a = box[i];
    const Meridian& b = box[(i + 1) % 4];
    const double ea = excess(a);
    const double eb = excess(b);
    assert(clipped.count < 5);
    if (ea >= 0.0) clipped.vertex[clipped.count++] = a;
    if ((ea >= 0.0) != (eb >= 0.0)) {
      assert(clipped.count < 5);
      const double t = ea / (ea - eb);
      clipped.vertex[clipped.count++] = {a.rho + t * (b.rho - a.rho), a.z + t * (b.z - a.z)};
    }
  }
  return clipped;
}

}  // namespace

core::Vec3 ConicalCylinder::sample_interior(core::RandomEngine& engine, double clearance) const {
  detail::require_clearance("ConicalCylinder", clearance, inradius());
  // Rejection from the bounding box of the admissible region, the inset profile turned about the
  // axis. That profile holds the corner (0, z_high) of its bounding rectangle and reaches its
  // other three sides, so it holds the right triangle on the axis and the top edge of the
  // rectangle: the acceptance is at least that triangle's cone's share pi / 12 of the box,
  // however thin the region. Accepted within `slack` (64 ulps of the vessel's size) below the
  // clearance, so that a region that rounding reduces to a point (clearance at the inradius)
  // still accepts, and then pushed onto the clearance exactly.
  const Profile inset =
      inset_profile(radius_, total_height_, outlet_radius_, sin_, cos_, clearance);
  if (inset.count == 0) return {0.0, 0.0, centre_z_};
  double reach = 0.0;
  double z_low = INF;
  double z_high = -INF;
  for (int i = 0; i < inset.count; ++i) {
    reach = std::max(reach, inset.vertex[i].rho);
    z_low = std::min(z_low, inset.vertex[i].z);
    z_high = std::max(z_high, inset.vertex[i].z);
  }
  const double slack = 64.0 * std::numeric_limits<double>::epsilon() * (radius_ + total_height_);
  // Never reached but where rounding defeats the bound above; then the last candidate, pushed.
  constexpr int MAX_ATTEMPTS = 1 << 20;
  core::Vec3 p;
  for (int attempt = 0;; ++attempt) {
    p.x = (2.0 * core::uniform01(engine) - 1.0) * reach;
    p.y = (2.0 * core::uniform01(engine) - 1.0) * reach;
    p.z = z_low + core::uniform01(engine) * (z_high - z_low);
    if (signed_distance(p, nullptr) >= clearance - slack || attempt == MAX_ATTEMPTS) break;
  }
  return push_inside(p, clearance);
}

double ConicalCylinder::signed_distance(const core::Vec3& point, core::Vec3* inward_normal) const {
  const double rho = detail::distance_from_axis(point.x, point.y);
  // Radial unit vector e_r. On the axis the side wall is nearest everywhere; the point (-R, 0)
  // is taken, as Cylinder does, so that the side's normal there is +x.
  const double ex = rho > 0.0 ? point.x / rho : -1.0;
  const double ey = rho > 0.0 ? point.y / rho : 0.0;
  const double side = radius_ - rho;  // inward normal -e_r
  const double cone = cone_gap(rho, point.z, outlet_radius_, sin_, cos_);
  const double lower = point.z;                  // the outlet plate, inward normal +z
  const double upper = total_height_ - point.z;  // the lid, inward normal -z
  // The nearest wall by the four tests; ties go to the side, then the cone, the outlet plate,
  // the lid.
  auto nearest_wall = [&] {
    double distance = side;
    core::Vec3 normal{-ex, -ey, 0.0};
    if (cone < distance) {
      distance = cone;
      normal = {-cos_ * ex, -cos_ * ey, sin_};
    }
    detail::nearer_end_plate(lower, upper, distance, normal);
    if (inward_normal != nullptr) *inward_normal = normal;
    return distance;
  };
  if (side >= 0.0 && cone >= 0.0 && lower >= 0.0 && upper >= 0.0) {
    // Inside. The vessel is the intersection of four convex sets (the half-spaces z >= 0 and
    // z <= T, the solid cylinder rho <= R, the solid cone rho <= r_o + z tan(alpha)), so the
    // distance to its outside is the least distance to the outside of one of them, each measured
    // to its whole supporting surface. For the cone that is `cone`: the foot on the line in the
    // half-plane, p + cone (cos(alpha), -sin(alpha)), is no nearer to the axis than p, hence on
    // the nappe that bounds the solid cone (never the other nappe, never past its apex). Where a
    // foot falls past the end of its own face, another face is nearer.
    return nearest_wall();
  }
  // Outside: the nearest point of the polygon's four wall edges (its axis edge is reached only
  // at its ends, which the plate and the lid share). Displacements along e_r and z, starting
  // from the side's (so that NaN and infinite coordinates carry through).
  double radial = side;
  double axial = std::clamp(point.z, cone_height_, total_height_) - point.z;
  double best2 = radial * radial + axial * axial;
  auto consider = [&](double dr, double dz) {
    const double d2 = dr * dr + dz * dz;
    if (d2 < best2) {
      best2 = d2;
      radial = dr;
      axial = dz;
    }
  };
  // The cone edge from (r_o, 0) to (R, h_c), at `along` from its lower end in the direction
  // (sin(alpha), cos(alpha)); between its ends the foot, as inside.
  const double along = (rho - outlet_radius_) * sin_ + point.z * cos_;
  if (along <= 0.0) {
    consider(outlet_radius_ - rho, -point.z);
  } else if (along >= slant_) {
    consider(side, cone_height_ - point.z);
  } else {
    consider(cone * cos_, -cone * sin_);
  }
  consider(std::min(rho, outlet_radius_) - rho, -lower);
  consider(std::min(rho, radius_) - rho, upper);
  if (!(best2 > 0.0)) {
    // On the boundary itself, outside only by the rounding of a wall test (at the rim (R, h_c),
    // which the cone's rounded line can miss by an ulp): that wall's negative distance.
    return nearest_wall();
  }
  return detail::outside_distance_of_revolution(radial, axial, ex, ey, inward_normal);
}

core::Vec3 ConicalCylinder::push_inside(const core::Vec3& centre, double radius) const {
  assert(radius <= inradius());
  if (signed_distance(centre, nullptr) >= radius) return centre;
  // The nearest admissible centre: the projection onto the inset body {signed_distance >=
  // radius}, convex and of revolution, so in the centre's half-plane the projection onto the
  // inset profile (onto the nearest point of its boundary: the centre lies outside it). From
  // the axis the projection is on the axis (it is unique and the set is symmetric about it).
  const core::Vec3 middle{0.0, 0.0, centre_z_};  // clears the inradius exactly
  const Profile inset = inset_profile(radius_, total_height_, outlet_radius_, sin_, cos_, radius);
  if (inset.count == 0) return middle;
  const double rho = detail::distance_from_axis(centre.x, centre.y);
  const double ex = rho > 0.0 ? centre.x / rho : -1.0;
  const double ey = rho > 0.0 ? centre.y / rho : 0.0;
  const Meridian here{rho, centre.z};
  Meridian target = inset.vertex[0];
  double best2 = INF;
  for (int i = 0; i < inset.count; ++i) {
    const Meridian m =
        nearest_on_segment(inset.vertex[i], inset.vertex[(i + 1) % inset.count], here);
    const double d2 = (m.rho - rho) * (m.rho - rho) + (m.z - centre.z) * (m.z - centre.z);
    if (d2 < best2) {
      best2 = d2;
      target = m;
    }
  }
  // Back to 3-D; a centre moved only along z keeps its x and y bit for bit.
  auto lift = [&](const Meridian& m) {
    return m.rho == rho ? core::Vec3{centre.x, centre.y, m.z}
                        : core::Vec3{ex * m.rho, ey * m.rho, m.z};
  };
  core::Vec3 pushed = lift(target);
  // Rounding can leave the result a hair short of the clearance (T - (T - radius) < radius, or
  // the lifted point an ulp farther from the axis). First a few tiny steps, of an ulp or so of
  // the vessel's size and doubling, along the inward normal of the one wall too near, which
  // keeps the coordinates a flat wall does not touch; given up as soon as another wall becomes
  // the nearest (at an acute corner of the inset profile such steps would trade one wall for
  // the other). Then, should that not do, steps towards the centre of the largest ball (inside
  // the convex inset body, so every point between stays admissible and every wall's clearance
  // grows) by fractions 2^-52, 2^-51, ... of the way, and at worst that centre itself.
  core::Vec3 normal;
  if (signed_distance(pushed, &normal) < radius) {
    constexpr int NORMAL_STEPS = 8;
    const double ulp = std::numeric_limits<double>::epsilon() * (radius_ + total_height_);
    const core::Vec3 wall = normal;
    Meridian nudged = target;
    for (int k = 0; k < NORMAL_STEPS; ++k) {
      const double step = std::ldexp(ulp, k);
      nudged = {std::max(0.0, nudged.rho + step * (wall.x * ex + wall.y * ey)),
                nudged.z + step * wall.z};
      const core::Vec3 candidate = lift(nudged);
      if (signed_distance(candidate, &normal) >= radius) {
        pushed = candidate;
        break;
      }
      if (core::dot(normal, wall) < 0.999) break;
    }
  }
  for (double step = 0x1p-52; signed_distance(pushed, nullptr) < radius; step *= 2.0) {
    if (step >= 1.0) return middle;
    pushed =
        lift({target.rho + step * (0.0 - target.rho), target.z + step * (centre_z_ - target.z)});
  }
  return pushed;
}

std::array<double, 4> ConicalCylinder::wall_distances(const core::Vec3& point) const {
  const Meridian q{detail::distance_from_axis(point.x, point.y), point.z};
  const Meridian axis_bottom{0.0, 0.0};
  const Meridian outlet{outlet_radius_, 0.0};
  const Meridian rim{radius_, cone_height_};
  const Meridian top{radius_, total_height_};
  const Meridian axis_top{0.0, total_height_};
  const auto to = [&](const Meridian& a, const Meridian& b) {
    const Meridian n = nearest_on_segment(a, b, q);
    return std::hypot(q.rho - n.rho, q.z - n.z);
  };
  return {to(axis_bottom, outlet), to(outlet, rim), to(rim, top), to(top, axis_top)};
}

std::unique_ptr<Container> ConicalCylinder::scaled(double factor) const {
  detail::require_positive("ConicalCylinder", "scale factor", factor);
  return std::make_unique<ConicalCylinder>(radius_ * factor, height_ * factor, cone_half_angle_,
                                           outlet_radius_ * factor);
}

std::unique_ptr<Container> ConicalCylinder::clone() const {
  return std::make_unique<ConicalCylinder>(*this);
}

}  // namespace pebblepack::geometry
