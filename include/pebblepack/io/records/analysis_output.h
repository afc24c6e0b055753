#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "pebblepack/analysis/analysis.h"
#include "pebblepack/io/config/config.h"

namespace pebblepack::io {

/// Writes the results of `analysis` of `spheres` into `directory` (which must exist): analysis.json (the
/// global figures, the parameters and the name of every other file), one CSV per profile and
/// histogram (profile_radial.csv, profile_axial.csv, profile_wall_distance.csv,
/// coordination_histogram.csv, pair_correlation.csv, q6_histogram.csv,
/// local_packing_fraction_histogram.csv), section_K.csv per cross-section, projections.csv and
/// spheres.csv (per sphere: contacts, wall contacts, interior, q4, q6, Voronoi cell). `ids` are
/// the sphere ids to write (1..N when empty). All files appear together or not at all
/// (AtomicFileSet). Returns the files written, analysis.json first. Formats: docs/analysis.md.
std::vector<std::filesystem::path> write_analysis(const std::filesystem::path& directory,
                                                  const analysis::Spheres& spheres,
                                                  const analysis::Analysis& analysis,
                                                  const AnalysisConfig& config,
                                                  const geometry::Container& container,
                                                  const ContainerConfig& container_config,
                                                  const std::vector<std::int64_t>& ids = {});

}  // namespace pebblepack::io
