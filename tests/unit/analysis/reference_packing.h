#pragma once

// The reference packing of ../shared/reference/baranau-example (10 000 equal spheres in a
// periodic cube), read in place; tests that need it skip when the folder is absent.

#include <bit>
#include <filesystem>
#include <fstream>

#include "pebblepack/analysis/spheres.h"

namespace pebblepack::test {

/// The folder of the reference packing (absent on users' machines).
inline const std::filesystem::path BARANAU =
    std::filesystem::path(PEBBLEPACK_SHARED_DIR) / "reference" / "baranau-example";
/// Edge of its periodic cube.
constexpr double BARANAU_EDGE = 20.0823593086113;

/// The reference packing with d = 1 for every sphere (its README), or no spheres when absent.
inline analysis::Spheres read_baranau() {
  analysis::Spheres spheres;
  std::ifstream in(BARANAU / "packing.xyzd", std::ios::binary);
  if (!in) return spheres;
  static_assert(std::endian::native == std::endian::little);
  double xyzd[4];
  while (in.read(reinterpret_cast<char*>(xyzd), sizeof xyzd)) {
    spheres.centres.push_back({xyzd[0], xyzd[1], xyzd[2]});
    spheres.radii.push_back(0.5);
  }
  return spheres;
}

}  // namespace pebblepack::test
