#include "pebblepack/io/liggghts_script.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "pebblepack/geometry/annulus.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/geometry/sphere.h"
#include "pebblepack/geometry/triangle_mesh.h"
#include "pebblepack/io/lammps_data.h"
#include "pebblepack/io/sphere_types.h"

namespace pebblepack::io {

double dem_timestep(const std::vector<double>& radii, const DemConfig& dem) {
  if (dem.timestep > 0.0) return dem.timestep;
  if (radii.empty()) throw std::invalid_argument("DEM time step: no spheres (got 0)");
  const double r_min = *std::min_element(radii.begin(), radii.end());
  if (!(r_min > 0.0)) {
    throw std::invalid_argument(fmt::format("DEM time step: radii must be > 0 (got {})", r_min));
  }
  const double shear_modulus = dem.youngs_modulus / (2.0 * (1.0 + dem.poisson_ratio));
  const double rayleigh = std::numbers::pi * r_min * std::sqrt(dem.density / shear_modulus) /
                          (0.1631 * dem.poisson_ratio + 0.8766);
  return 0.1 * rayleigh;
}

bool liggghts_wall_is_mesh(const geometry::Container& container) {
  return dynamic_cast<const geometry::TriangleMesh*>(&container) != nullptr ||
         dynamic_cast<const geometry::Sphere*>(&container) != nullptr;
}

namespace {

/// `value` repeated `n` times, separated by spaces.
std::string repeated(double value, std::size_t n) {
  std::string text;
  for (std::size_t i = 0; i < n; ++i) text += fmt::format(" {:.10g}", value);
  return text;
}

}  // namespace

void write_liggghts_script(std::ostream& out, const PackingCsv& spheres,
                           const geometry::Container& container, const DemConfig& dem,
                           const std::string& data_file, const std::string& wall_mesh_file) {
  const DemBox box = dem_box(container, spheres);
  const SphereTypes types = sphere_types(spheres.radii);
  const std::size_t n = static_cast<std::size_t>(std::max(1, types.count()));
  const double largest = types.diameters.empty() ? 0.0 : types.diameters.front();
  const double dt = dem_timestep(spheres.radii, dem);

  fmt::memory_buffer buffer;
  auto it = std::back_inserter(buffer);
  fmt::format_to(it,
                 "# LIGGGHTS input script written by pebblepack for a packing of {} spheres in {}.\n"
                 "# Run: liggghts -in THIS_FILE [-var nsteps 1000]\n"
                 "# No gravity: a packing free of overlaps stays at rest (kinetic energy 0).\n\n",
                 spheres.centres.size(), container.shape());
  fmt::format_to(it, "variable nsteps index 1000\n\n");
  fmt::format_to(it, "atom_style granular\natom_modify map array\n");
  fmt::format_to(it, "boundary {} {} {}\n", box.periodic[0] ? "p" : "f",
                 box.periodic[1] ? "p" : "f", box.periodic[2] ? "p" : "f");
  fmt::format_to(it,
                 "newton off\ncommunicate single vel yes\nunits si\n"
                 "# Young's modulus above 1e9 Pa needs hard_particles\nhard_particles yes\n\n");
  fmt::format_to(it, "read_data {}\n\n", data_file);
  fmt::format_to(it, "neighbor {:.10g} bin\nneigh_modify delay 0\n\n", 0.1 * largest);
  fmt::format_to(it,
                 "# Material of every atom type (1..{}) and of the walls (type 1): [dem] of the "
                 "config\n",
                 n);
  fmt::format_to(it, "fix m1 all property/global youngsModulus peratomtype{}\n",
                 repeated(dem.youngs_modulus, n));
  fmt::format_to(it, "fix m2 all property/global poissonsRatio peratomtype{}\n",
                 repeated(dem.poisson_ratio, n));
  fmt::format_to(it, "fix m3 all property/global coefficientRestitution peratomtypepair {}{}\n",
                 n, repeated(dem.restitution, n * n));
  fmt::format_to(it, "fix m4 all property/global coefficientFriction peratomtypepair {}{}\n\n", n,
                 repeated(dem.friction, n * n));
  fmt::format_to(it, "# Hertz contacts with tangential history (Mindlin)\n"
                     "pair_style gran model hertz tangential history\npair_coeff * *\n\n");
  fmt::format_to(it, "timestep {:.6g}\n\n", dt);

  const std::string wall = "wall/gran model hertz tangential history";
  fmt::format_to(it, "# Walls matching the container\n");
  if (liggghts_wall_is_mesh(container)) {
    fmt::format_to(it, "fix cad all mesh/surface file {} type 1\n", wall_mesh_file);
    fmt::format_to(it, "fix walls all {} mesh n_meshes 1 meshes cad\n", wall);
  } else if (const auto* cylinder = dynamic_cast<const geometry::Cylinder*>(&container)) {
    fmt::format_to(it, "fix wall_side all {} primitive type 1 zcylinder {:.17g} 0.0 0.0\n", wall,
                   cylinder->radius());
    if (!box.periodic[2]) {
      fmt::format_to(it, "fix wall_bottom all {} primitive type 1 zplane 0.0\n", wall);
      fmt::format_to(it, "fix wall_top all {} primitive type 1 zplane {:.17g}\n", wall,
                     cylinder->height());
    }
  } else if (const auto* annulus = dynamic_cast<const geometry::Annulus*>(&container)) {
    fmt::format_to(it, "fix wall_outer all {} primitive type 1 zcylinder {:.17g} 0.0 0.0\n", wall,
                   annulus->outer_radius());
    fmt::format_to(it, "fix wall_inner all {} primitive type 1 zcylinder {:.17g} 0.0 0.0\n", wall,
                   annulus->inner_radius());
    if (!box.periodic[2]) {
      fmt::format_to(it, "fix wall_bottom all {} primitive type 1 zplane 0.0\n", wall);
      fmt::format_to(it, "fix wall_top all {} primitive type 1 zplane {:.17g}\n", wall,
                     annulus->height());
    }
  } else if (const auto* walled = dynamic_cast<const geometry::Box*>(&container)) {
    const core::Vec3& e = walled->edges();
    const double edges[3] = {e.x, e.y, e.z};
    const char* axes[3] = {"x", "y", "z"};
    for (std::size_t k = 0; k < 3; ++k) {
      if (box.periodic[k]) continue;
      fmt::format_to(it, "fix wall_{}lo all {} primitive type 1 {}plane 0.0\n", axes[k], wall,
                     axes[k]);
      fmt::format_to(it, "fix wall_{}hi all {} primitive type 1 {}plane {:.17g}\n", axes[k], wall,
                     axes[k], edges[k]);
    }
  } else if (dynamic_cast<const geometry::PeriodicBox*>(&container) != nullptr) {
    fmt::format_to(it, "# (none: periodic in x, y and z)\n");
  } else {
    throw std::invalid_argument(
        fmt::format("LIGGGHTS script: container shape not supported (got {})", container.shape()));
  }
  fmt::format_to(it, "\n# No gravity; plain NVE integration of translation and rotation\n"
                     "fix integr all nve/sphere\n\n");
  fmt::format_to(it, "compute rke all erotate/sphere\n"
                     "thermo_style custom step atoms ke c_rke\n"
                     "thermo_modify lost ignore norm no\nthermo 10\n\n");
  fmt::format_to(it, "run ${{nsteps}}\n");
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

}  // namespace pebblepack::io
