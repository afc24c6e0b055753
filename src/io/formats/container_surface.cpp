#include "pebblepack/io/formats/container_surface.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "pebblepack/geometry/shapes.h"

namespace pebblepack::io {

namespace {

using Face = std::array<std::uint32_t, 3>;

core::Vec3 cross(const core::Vec3& a, const core::Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
using core::dot;
using core::norm;

/// Adds a quad a-b-c-d (counter-clockwise seen from the side its normal points to).
void quad(SurfaceMesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  m.faces.push_back({a, b, c});
  m.faces.push_back({a, c, d});
}

void box_surface(SurfaceMesh& m, const core::Vec3& e) {
  for (int k = 0; k < 8; ++k) {
    m.vertices.push_back({(k & 1) ? e.x : 0.0, (k & 2) ? e.y : 0.0, (k & 4) ? e.z : 0.0});
  }
  quad(m, 0, 2, 3, 1);  // z = 0, normal -z
  quad(m, 4, 5, 7, 6);  // z = H, normal +z
  quad(m, 0, 1, 5, 4);  // y = 0, normal -y
  quad(m, 2, 6, 7, 3);  // y = L, normal +y
  quad(m, 0, 4, 6, 2);  // x = 0, normal -x
  quad(m, 1, 3, 7, 5);  // x = L, normal +x
}

/// A prism wall of `n` sides around the z axis at vertex radius `r` from z = 0 to `h`, normals
/// outward (away from the axis) if `outward`, else towards it. Returns the index of its first
/// vertex: vertex base + 2 i is corner i at z = 0, base + 2 i + 1 the one above it at z = h.
std::uint32_t prism(SurfaceMesh& m, std::size_t n, double r, double h, bool outward) {
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    m.vertices.push_back({r * std::cos(a), r * std::sin(a), 0.0});
    m.vertices.push_back({r * std::cos(a), r * std::sin(a), h});
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto j = (i + 1) % n;
    const auto b0 = base + static_cast<std::uint32_t>(2 * i);
    const auto b1 = base + static_cast<std::uint32_t>(2 * j);
    if (outward) {
      quad(m, b0, b1, b1 + 1, b0 + 1);
    } else {
      quad(m, b0, b0 + 1, b1 + 1, b1);
    }
  }
  return base;
}

/// The ends z = 0 and z = h closing the prism at `outer` (prism's first vertex), around the
/// prism at `inner` if `has_inner` (an annulus) or a centre vertex (a cylinder); normals -z at
/// the bottom and +z at the top.
void caps(SurfaceMesh& m, std::size_t n, std::uint32_t outer, bool has_inner, std::uint32_t inner,
          double h) {
  for (std::uint32_t top = 0; top < 2; ++top) {
    if (has_inner) {
      for (std::size_t i = 0; i < n; ++i) {
        const auto o0 = outer + static_cast<std::uint32_t>(2 * i) + top;
        const auto o1 = outer + static_cast<std::uint32_t>(2 * ((i + 1) % n)) + top;
        const auto i0 = inner + static_cast<std::uint32_t>(2 * i) + top;
        const auto i1 = inner + static_cast<std::uint32_t>(2 * ((i + 1) % n)) + top;
        if (top) {
          quad(m, o0, o1, i1, i0);
        } else {
          quad(m, o0, i0, i1, o1);
        }
      }
    } else {
      const auto centre = static_cast<std::uint32_t>(m.vertices.size());
      m.vertices.push_back({0.0, 0.0, top ? h : 0.0});
      for (std::size_t i = 0; i < n; ++i) {
        const auto v0 = outer + static_cast<std::uint32_t>(2 * i) + top;
        const auto v1 = outer + static_cast<std::uint32_t>(2 * ((i + 1) % n)) + top;
        if (top) {
          m.faces.push_back({centre, v0, v1});
        } else {
          m.faces.push_back({centre, v1, v0});
        }
      }
    }
  }
}

/// A ring of `n` vertices at radius `r` and height `z` about the z axis (angle 2 pi i / n for
/// vertex i); returns the index of its first vertex.
std::uint32_t ring(SurfaceMesh& m, std::size_t n, double r, double z) {
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    m.vertices.push_back({r * std::cos(a), r * std::sin(a), z});
  }
  return base;
}

/// The band between the rings `lower` and `upper` (of `n` vertices each), normals away from the
/// axis.
void band(SurfaceMesh& m, std::size_t n, std::uint32_t lower, std::uint32_t upper) {
  for (std::size_t i = 0; i < n; ++i) {
    const auto j = static_cast<std::uint32_t>((i + 1) % n);
    const auto k = static_cast<std::uint32_t>(i);
    quad(m, lower + k, lower + j, upper + j, upper + k);
  }
}

/// The fan closing the ring `edge` at the point (0, 0, z): normal +z if `up`, else -z.
void fan(SurfaceMesh& m, std::size_t n, std::uint32_t edge, double z, bool up) {
  const auto centre = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back({0.0, 0.0, z});
  for (std::size_t i = 0; i < n; ++i) {
    const auto v0 = edge + static_cast<std::uint32_t>(i);
    const auto v1 = edge + static_cast<std::uint32_t>((i + 1) % n);
    if (up) {
      m.faces.push_back({centre, v0, v1});
    } else {
      m.faces.push_back({centre, v1, v0});
    }
  }
}

/// The cylinder with a conical bottom: the outlet plate (or the cone's tip), the cone, the side
/// and the lid as rings of `n` vertices at radii scaled by `outer_scale`, so that the flat
/// facets lie outside the curved walls.
void conical_cylinder_surface(SurfaceMesh& m, const geometry::ConicalCylinder& vessel,
                              std::size_t n, double outer_scale) {
  const double big_r = vessel.radius() * outer_scale;
  const std::uint32_t rim = ring(m, n, big_r, vessel.cone_height());
  const std::uint32_t top = ring(m, n, big_r, vessel.total_height());
  band(m, n, rim, top);
  fan(m, n, top, vessel.total_height(), true);
  if (vessel.outlet_radius() > 0.0) {
    const std::uint32_t outlet = ring(m, n, vessel.outlet_radius() * outer_scale, 0.0);
    band(m, n, outlet, rim);
    fan(m, n, outlet, 0.0, false);
  } else {
    fan(m, n, rim, 0.0, false);  // the cone from its tip
  }
}

/// An icosphere of radius `radius` whose faces all lie at distance >= radius from the centre,
/// refined until its edges are at most `edge`.
void sphere_surface(SurfaceMesh& m, double radius, double edge) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<core::Vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                               {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                               {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (core::Vec3& p : v) p = p * (1.0 / norm(p));
  std::vector<Face> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                         {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                         {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                         {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  // The icosahedron's edge on the unit sphere is 1.0515; halve until short enough (at most 7
  // times: 327 680 faces).
  double current = 1.0515 * radius;
  for (int level = 0; level < 7 && current > edge; ++level, current *= 0.5) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> middle;
    const auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto found = middle.find(key);
      if (found != middle.end()) return found->second;
      core::Vec3 p = v[a] + v[b];
      p = p * (1.0 / norm(p));
      v.push_back(p);
      const auto index = static_cast<std::uint32_t>(v.size() - 1);
      middle.emplace(key, index);
      return index;
    };
    std::vector<Face> refined;
    for (const Face& face : f) {
      const std::uint32_t a = mid(face[0], face[1]);
      const std::uint32_t b = mid(face[1], face[2]);
      const std::uint32_t c = mid(face[2], face[0]);
      refined.push_back({face[0], a, c});
      refined.push_back({face[1], b, a});
      refined.push_back({face[2], c, b});
      refined.push_back({a, b, c});
    }
    f = std::move(refined);
  }
  // Push the vertices out so that the nearest face plane is at distance `radius`.
  double nearest = 1.0;
  for (const Face& face : f) {
    const core::Vec3 n = cross(v[face[1]] - v[face[0]], v[face[2]] - v[face[0]]);
    nearest = std::min(nearest, std::abs(dot(n, v[face[0]])) / norm(n));
  }
  for (core::Vec3& p : v) m.vertices.push_back(p * (radius / nearest));
  m.faces = std::move(f);
}

}  // namespace

SurfaceMesh container_surface(const geometry::Container& container, std::size_t segments) {
  if (segments < 3) {
    throw std::invalid_argument(
        fmt::format("container surface: segments must be >= 3 (got {})", segments));
  }
  SurfaceMesh m;
  const double outer_scale = 1.0 / std::cos(std::numbers::pi / static_cast<double>(segments));
  const bool end_plates = !container.periodic_axes()[2];
  geometry::visit(
      container, [&](const geometry::PeriodicBox& box) { box_surface(m, box.edges()); },
      [&](const geometry::Box& box) { box_surface(m, box.edges()); },
      [&](const geometry::Cylinder& cylinder) {
        const double r = cylinder.radius() * outer_scale;
        const std::uint32_t side = prism(m, segments, r, cylinder.height(), true);
        if (end_plates) caps(m, segments, side, false, 0, cylinder.height());
      },
      [&](const geometry::Annulus& annulus) {
        const double ro = annulus.outer_radius() * outer_scale;
        const double ri = annulus.inner_radius();
        const std::uint32_t outer = prism(m, segments, ro, annulus.height(), true);
        const std::uint32_t inner = prism(m, segments, ri, annulus.height(), false);
        if (end_plates) caps(m, segments, outer, true, inner, annulus.height());
      },
      [&](const geometry::SphericalContainer& sphere) {
        sphere_surface(m, sphere.radius(),
                       2.0 * std::numbers::pi * sphere.radius() / static_cast<double>(segments));
      },
      [&](const geometry::TriangleMesh& mesh) {
        m.vertices = mesh.vertices();
        m.faces.assign(mesh.faces().begin(), mesh.faces().end());
      },
      [&](const geometry::ConicalCylinder& vessel) {
        conical_cylinder_surface(m, vessel, segments, outer_scale);
      });
  return m;
}

void write_ascii_stl(std::ostream& out, const SurfaceMesh& mesh, const std::string& name) {
  fmt::memory_buffer buffer;
  auto it = std::back_inserter(buffer);
  fmt::format_to(it, "solid {}\n", name);
  for (const Face& f : mesh.faces) {
    const core::Vec3& a = mesh.vertices[f[0]];
    const core::Vec3& b = mesh.vertices[f[1]];
    const core::Vec3& c = mesh.vertices[f[2]];
    core::Vec3 n = cross(b - a, c - a);
    const double length = norm(n);
    if (length > 0.0) n = n * (1.0 / length);
    fmt::format_to(it, "  facet normal {:.9g} {:.9g} {:.9g}\n    outer loop\n", n.x, n.y, n.z);
    for (const core::Vec3* p : {&a, &b, &c}) {
      fmt::format_to(it, "      vertex {:.17g} {:.17g} {:.17g}\n", p->x, p->y, p->z);
    }
    fmt::format_to(it, "    endloop\n  endfacet\n");
    if (buffer.size() > (1u << 16)) {
      out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      buffer.clear();
    }
  }
  fmt::format_to(it, "endsolid {}\n", name);
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

}  // namespace pebblepack::io
