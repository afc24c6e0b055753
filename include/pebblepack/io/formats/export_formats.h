#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "pebblepack/geometry/container.h"
#include "pebblepack/io/atomic_file.h"
#include "pebblepack/io/config/config.h"
#include "pebblepack/io/formats/packing_csv.h"

namespace pebblepack::io {

/// What a packing is exported from: its spheres, the container as packed (a periodic box at
/// its final edges) and the [dem] material.
struct ExportData {
  const PackingCsv& spheres;
  const geometry::Container& container;
  const DemConfig& dem;
};

/// Whether `format` needs the packing's container (its walls or its box): all but csv and yade,
/// which hold the spheres only.
bool export_needs_container(std::string_view format);

/// The main file of `format` (one of output_format_names()) for the base path `base` (folder
/// and stem, e.g. out/packing): base + ".csv", ".data" (lammps), ".liggghts", ".xyzr" (yade),
/// ".vtp". Throws std::invalid_argument "format: must be one of ... (got ...)".
std::filesystem::path export_main_file(std::string_view format, const std::filesystem::path& base);

/// Every file `format` writes when its main file is `main_file`: the main file first, then
/// liggghts: the data file (main file with extension ".data") and, for a mesh wall
/// (liggghts_wall_is_mesh), <stem>_wall.stl; vtk: <stem>_container.vtp (the container
/// surface). Beside the main file.
std::vector<std::filesystem::path> export_files(std::string_view format,
                                                const std::filesystem::path& main_file,
                                                const geometry::Container& container);

/// Adds the files of `format` with main file `main_file` to `files` (written now, renamed into
/// place by files.commit()), skipping those in `written` (a data file that both lammps and
/// liggghts write); appends the paths added to `written`.
void add_export(AtomicFileSet& files, std::string_view format,
                const std::filesystem::path& main_file, const ExportData& data,
                std::vector<std::filesystem::path>& written);

}  // namespace pebblepack::io
