#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "pebblepack/geometry/container.h"
#include "pebblepack/packing/jodrey_tory_parameters.h"

namespace pebblepack::io {

/// The `[container]` section of a pack config.
struct ContainerConfig {
  std::string shape = "periodic_box";  ///< container.shape (see geometry::Container::shape)
  /// The container built from the keys, in physical units; a periodic box has unit edges (it is
  /// dimensionless, DESIGN.md section 1).
  std::shared_ptr<const geometry::Container> container;
  std::filesystem::path file;  ///< mesh: the STL file as resolved (container.file)
  double scale = 1.0;          ///< mesh: container.scale, applied to the file's coordinates
};

/// The `[particles]` section as understood, echoed to summary.json.
struct SizeDistributionConfig {
  std::string kind;                      ///< "mono", "binary" or "file"
  std::size_t count = 0;                 ///< number of spheres N
  std::vector<double> diameters;         ///< distinct diameters, largest first (see `kind`)
  std::vector<std::size_t> counts;       ///< number of spheres of each of `diameters`
  std::vector<double> volume_fractions;  ///< realised share of the sphere volume
  std::vector<double> requested_volume_fractions;  ///< binary: the fractions asked for
  std::filesystem::path file;                      ///< kind "file": the diameters file as resolved
  /// particles.packing_fraction when N was derived from it (0 otherwise).
  double requested_packing_fraction = 0.0;
};

/// A validated `pebblepack pack` configuration (TOML file plus `--set` overrides).
struct PackConfig {
  std::filesystem::path source;                    ///< the config file read
  std::vector<std::string> overrides;              ///< the `--set section.key=value` texts applied
  ContainerConfig container;                       ///< container specification
  SizeDistributionConfig size_distribution;        ///< what the diameters were made from
  std::vector<double> diameters;                   ///< physical diameter of every sphere, in order
  packing::JodreyToryParameters jodrey_tory;       ///< algorithm parameters (validated)
  std::filesystem::path output_directory = "out";  ///< relative to the working directory
};

/// Reads the TOML file `path`, applies `overrides` (each "section.key=value", the value parsed
/// as a TOML value or else taken as a string), validates everything and builds the container
/// (reading its STL file for a mesh). Relative paths inside the file (particles.diameters_file,
/// container.file) are taken relative to the file's folder. With particles.packing_fraction,
/// N = floor(phi V / mean sphere volume) (to a relative 1e-12).
/// Throws std::invalid_argument naming the file, key, rule and offending value.
PackConfig read_pack_config(const std::filesystem::path& path,
                            const std::vector<std::string>& overrides = {});

/// As read_pack_config, for config text already in memory; `source` names it in messages and
/// its folder anchors relative paths.
PackConfig parse_pack_config(std::string_view text, const std::filesystem::path& source,
                             const std::vector<std::string>& overrides = {});

/// Levenshtein edit distance between `a` and `b` (insertions, deletions, substitutions).
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace pebblepack::io
