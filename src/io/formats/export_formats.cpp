#include "pebblepack/io/formats/export_formats.h"

#include <algorithm>
#include <iterator>
#include <stdexcept>

#include <fmt/format.h>

#include "pebblepack/io/formats/container_surface.h"
#include "pebblepack/io/formats/lammps_data.h"
#include "pebblepack/io/formats/liggghts_script.h"
#include "pebblepack/io/formats/vtk_polydata.h"
#include "pebblepack/io/formats/xyzr_text.h"

namespace pebblepack::io {

namespace fs = std::filesystem;

namespace {

void check_format(std::string_view format) {
  const std::vector<std::string>& names = output_format_names();
  if (std::find(names.begin(), names.end(), format) == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument(
        fmt::format("format: must be one of {} (got '{}')", list, format));
  }
}

fs::path with_suffix(const fs::path& main_file, const std::string& suffix) {
  return main_file.parent_path() / (main_file.stem().string() + suffix);
}

/// Our CSV (`id,x,y,z,r`, 17 significant digits) of spheres with their ids.
void write_csv(std::ostream& out, const PackingCsv& spheres) {
  fmt::memory_buffer buffer;
  auto it = std::back_inserter(buffer);
  fmt::format_to(it, "id,x,y,z,r\n");
  for (std::size_t i = 0; i < spheres.centres.size(); ++i) {
    const core::Vec3& c = spheres.centres[i];
    const std::int64_t id = spheres.ids.empty() ? static_cast<std::int64_t>(i) + 1 : spheres.ids[i];
    fmt::format_to(it, "{},{:.17g},{:.17g},{:.17g},{:.17g}\n", id, c.x, c.y, c.z,
                   spheres.radii[i]);
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

}  // namespace

bool export_needs_container(std::string_view format) {
  return format != "csv" && format != "yade";
}

fs::path export_main_file(std::string_view format, const fs::path& base) {
  check_format(format);
  const std::string stem = base.filename().string();
  const char* extension = format == "csv"        ? ".csv"
                          : format == "lammps"   ? ".data"
                          : format == "liggghts" ? ".liggghts"
                          : format == "yade"     ? ".xyzr"
                                                 : ".vtp";
  return base.parent_path() / (stem + extension);
}

std::vector<fs::path> export_files(std::string_view format, const fs::path& main_file,
                                   const geometry::Container& container) {
  check_format(format);
  std::vector<fs::path> files = {main_file};
  if (format == "liggghts") {
    files.push_back(with_suffix(main_file, ".data"));
    if (liggghts_wall_is_mesh(container)) files.push_back(with_suffix(main_file, "_wall.stl"));
  } else if (format == "vtk") {
    files.push_back(with_suffix(main_file, "_container.vtp"));
  }
  return files;
}

void add_export(AtomicFileSet& files, std::string_view format, const fs::path& main_file,
                const ExportData& data, std::vector<fs::path>& written) {
  const std::vector<fs::path> paths = export_files(format, main_file, data.container);
  const auto add = [&](const fs::path& path, const AtomicFileSet::Writer& write) {
    if (std::find(written.begin(), written.end(), path) != written.end()) return;
    files.add(path, write);
    written.push_back(path);
  };
  if (format == "csv") {
    add(paths[0], [&](std::ostream& out) { write_csv(out, data.spheres); });
  } else if (format == "lammps") {
    add(paths[0], [&](std::ostream& out) {
      write_lammps_data(out, data.spheres, data.container, data.dem);
    });
  } else if (format == "liggghts") {
    // The script names its data file and wall mesh as they lie beside it.
    const std::string wall = paths.size() > 2 ? paths[2].filename().string() : std::string();
    add(paths[0], [&](std::ostream& out) {
      write_liggghts_script(out, data.spheres, data.container, data.dem,
                            paths[1].filename().string(), wall);
    });
    add(paths[1], [&](std::ostream& out) {
      write_lammps_data(out, data.spheres, data.container, data.dem);
    });
    if (paths.size() > 2) {
      add(paths[2], [&](std::ostream& out) {
        write_ascii_stl(out, container_surface(data.container), "pebblepack_wall");
      });
    }
  } else if (format == "yade") {
    add(paths[0], [&](std::ostream& out) { write_xyzr_text(out, data.spheres); });
  } else {
    add(paths[0], [&](std::ostream& out) { write_vtk_spheres(out, data.spheres); });
    add(paths[1], [&](std::ostream& out) {
      write_vtk_surface(out, container_surface(data.container));
    });
  }
}

}  // namespace pebblepack::io
