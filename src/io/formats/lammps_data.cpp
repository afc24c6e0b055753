#include "pebblepack/io/formats/lammps_data.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>

#include <fmt/format.h>

#include "pebblepack/io/formats/sphere_types.h"

namespace pebblepack::io {

namespace {

double& axis(core::Vec3& v, std::size_t k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }
double axis(const core::Vec3& v, std::size_t k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }

void check_sizes(const PackingCsv& spheres) {
  if (spheres.centres.size() != spheres.radii.size()) {
    throw std::invalid_argument(fmt::format("DEM data file: {} centres but {} radii",
                                            spheres.centres.size(), spheres.radii.size()));
  }
}

}  // namespace

DemBox dem_box(const geometry::Container& container, const PackingCsv& spheres) {
  check_sizes(spheres);
  DemBox box{container.bounding_box(), container.periodic_axes()};
  const core::Vec3 extent = box.bounds.extent();
  double largest_diameter = 0.0;
  for (double r : spheres.radii) largest_diameter = std::max(largest_diameter, 2.0 * r);
  const double margin =
      std::max(largest_diameter, 1e-3 * std::max({extent.x, extent.y, extent.z}));
  for (std::size_t k = 0; k < 3; ++k) {
    if (box.periodic[k]) continue;
    double lo = axis(box.bounds.lower, k);
    double hi = axis(box.bounds.upper, k);
    for (std::size_t i = 0; i < spheres.centres.size(); ++i) {
      lo = std::min(lo, axis(spheres.centres[i], k) - spheres.radii[i]);
      hi = std::max(hi, axis(spheres.centres[i], k) + spheres.radii[i]);
    }
    axis(box.bounds.lower, k) = lo - margin;
    axis(box.bounds.upper, k) = hi + margin;
  }
  return box;
}

void write_lammps_data(std::ostream& out, const PackingCsv& spheres,
                       const geometry::Container& container, const DemConfig& dem) {
  check_sizes(spheres);
  const DemBox box = dem_box(container, spheres);
  const SphereTypes types = sphere_types(spheres.radii);
  fmt::memory_buffer buffer;
  auto it = std::back_inserter(buffer);
  fmt::format_to(it, "LAMMPS data file written by pebblepack (atom_style sphere / granular)\n\n");
  fmt::format_to(it, "{} atoms\n{} atom types\n\n", spheres.centres.size(),
                 std::max(1, types.count()));
  const char* names[3] = {"x", "y", "z"};
  for (std::size_t k = 0; k < 3; ++k) {
    fmt::format_to(it, "{:.17g} {:.17g} {}lo {}hi\n", axis(box.bounds.lower, k),
                   axis(box.bounds.upper, k), names[k], names[k]);
  }
  fmt::format_to(it, "\nAtoms\n\n");
  for (std::size_t i = 0; i < spheres.centres.size(); ++i) {
    core::Vec3 c = spheres.centres[i];
    for (std::size_t k = 0; k < 3; ++k) {
      if (!box.periodic[k]) continue;
      const double lo = axis(box.bounds.lower, k);
      const double period = axis(box.bounds.upper, k) - lo;
      double x = axis(c, k) - period * std::floor((axis(c, k) - lo) / period);
      if (!(x < lo + period)) x = lo;  // rounding up to the upper bound
      if (x < lo) x = lo;
      axis(c, k) = x;
    }
    fmt::format_to(it, "{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, types.types[i],
                   2.0 * spheres.radii[i], dem.density, c.x, c.y, c.z);
    if (buffer.size() > (1u << 16)) {
      out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      buffer.clear();
    }
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

}  // namespace pebblepack::io
