#include "pebblepack/analysis/coordination.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "pebblepack/geometry/shapes.h"
#include "pebblepack/grid/close_pairs.h"

namespace pebblepack::analysis {

namespace {

/// Number of walls of `container` that a sphere of `radius` at `centre` touches: walls whose gap
/// to the sphere's surface is below `shell` * radius. Each plane of a box, the curved wall and
/// each end plate of a cylinder, the inner and outer wall and each end plate of an annulus count
/// separately; a sphere container has one wall; a conical-bottom cylinder has four (outlet plate,
/// cone, side, lid); a mesh is one wall, the one signed_distance reports.
std::uint32_t walls_touched(const geometry::Container& container, const core::Vec3& centre,
                            double radius, double shell) {
  const double reach = radius * (1.0 + shell);  // centre-to-wall distance below which it touches
  std::uint32_t count = 0;
  const auto touch = [&](double centre_to_wall) {
    if (centre_to_wall < reach) ++count;
  };
  const double rho = std::hypot(centre.x, centre.y);
  const auto end_plates = [&](double height, bool periodic_z) {
    if (periodic_z) return;
    touch(centre.z);
    touch(height - centre.z);
  };
  geometry::visit(
      container, [](const geometry::PeriodicBox&) {},
      [&](const geometry::Box& box) {
        const std::array<bool, 3> periodic = box.periodic_axes();
        for (int a = 0; a < 3; ++a) {
          if (periodic[a]) continue;
          touch(centre[a]);
          touch(box.edges()[a] - centre[a]);
        }
      },
      [&](const geometry::Cylinder& cylinder) {
        touch(cylinder.radius() - rho);
        end_plates(cylinder.height(), cylinder.periodic_axes()[2]);
      },
      [&](const geometry::Annulus& annulus) {
        touch(annulus.outer_radius() - rho);
        touch(rho - annulus.inner_radius());
        end_plates(annulus.height(), annulus.periodic_axes()[2]);
      },
      [&](const geometry::SphericalContainer& sphere) {
        touch(sphere.radius() - core::norm(centre));
      },
      [&](const geometry::TriangleMesh& mesh) { touch(mesh.signed_distance(centre, nullptr)); },
      [&](const geometry::ConicalCylinder& vessel) {
        for (const double d : vessel.wall_distances(centre)) touch(d);
      });
  return count;
}

}  // namespace

Coordination coordination(const Spheres& spheres, const geometry::Container& container,
                          const CoordinationParameters& parameters) {
  const double shell = parameters.contact_shell;
  if (!(shell >= 0.0) || !std::isfinite(shell)) {
    throw std::invalid_argument(fmt::format(
        "coordination: contact_shell must be a finite number >= 0 (got {})", shell));
  }
  if (!std::isfinite(parameters.interior_wall_distance)) {
    throw std::invalid_argument(
        fmt::format("coordination: interior_wall_distance must be finite (got {})",
                    parameters.interior_wall_distance));
  }
  const std::size_t n = spheres.centres.size();
  if (spheres.radii.size() != n) {
    throw std::invalid_argument(fmt::format(
        "coordination: radii must be as many as centres ({}) (got {})", n, spheres.radii.size()));
  }
  // Touching: gap < shell (r_I + r_J) / 2, i.e. centre distance < (r_I + r_J)(1 + shell / 2):
  // each sphere enlarged by the factor 1 + shell / 2.
  std::vector<double> sizes(n);
  double largest = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = spheres.radii[i];
    if (!(r > 0.0) || !std::isfinite(r)) {
      throw std::invalid_argument(fmt::format(
          "coordination: every radius must be a finite number > 0 (got {} for sphere {})", r, i));
    }
    sizes[i] = r * (1.0 + 0.5 * shell);
    largest = std::max(largest, sizes[i]);
  }
  const core::Aabb domain = container.bounding_box();
  const std::array<bool, 3> periodic = container.periodic_axes();
  for (int a = 0; a < 3; ++a) {
    const double edge = domain.extent()[a];
    if (periodic[a] && !(4.0 * largest < edge)) {
      throw std::invalid_argument(fmt::format(
          "coordination: the largest contact diameter must be < half the periodic edge {} (got {})",
          edge, 2.0 * largest));
    }
  }

  Coordination result;
  result.contacts.assign(n, 0);
  result.wall_contacts.assign(n, 0);
  grid::for_each_contact_pair(spheres.centres, sizes, domain, periodic,
                              [&](std::uint32_t i, std::uint32_t j, double /*distance*/) {
                                ++result.contacts[i];
                                ++result.contacts[j];
                                ++result.contact_count;
                              });

  const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < count; ++i) {
    result.wall_contacts[i] =
        walls_touched(container, spheres.centres[i], spheres.radii[i], shell);
  }
  for (std::uint32_t w : result.wall_contacts) result.wall_contact_count += w;

  result.interior = interior_spheres(spheres, container,
                                     parameters.interior_wall_distance * mean_diameter(spheres));
  std::size_t sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!result.interior[i]) continue;
    const std::uint32_t k = result.contacts[i];
    if (result.histogram.size() <= k) result.histogram.resize(k + 1, 0);
    ++result.histogram[k];
    ++result.interior_count;
    sum += k;
  }
  if (result.interior_count > 0) {
    result.mean = static_cast<double>(sum) / static_cast<double>(result.interior_count);
  }
  return result;
}

}  // namespace pebblepack::analysis
