#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "pebblepack/core/aabb.h"
#include "pebblepack/core/minimum_image.h"
#include "pebblepack/core/vec3.h"
#include "pebblepack/grid/cell_grid.h"
#include "pebblepack/grid/size_class.h"

namespace pebblepack::grid {

/// Calls f(i, j, d) once for every pair i < j of `points` that is closer than
/// sizes[i] + sizes[j] (each size > 0), d the separation (minimum image along the periodic axes
/// of `domain`). For wide ranges of sizes: the points are sorted into size classes (a factor 2
/// apart) with a grid each, and a point is looked up only in the grids of its own and larger
/// classes, whose cells are sized for them, so that a small point never scans the many small
/// points of a cell sized for the largest. Needs twice the largest size < half of every periodic
/// edge.
template <class F>
void for_each_contact_pair(const std::vector<core::Vec3>& points, const std::vector<double>& sizes,
                           const core::Aabb& domain, std::array<bool, 3> periodic, F&& f) {
  const std::size_t n = points.size();
  if (n < 2) return;
  const core::Vec3 edges = domain.extent();
  double largest = 0.0;
  for (double s : sizes) largest = std::max(largest, s);
  std::vector<std::vector<std::uint32_t>> members;  // the points of each size class
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto c = static_cast<std::size_t>(size_class(sizes[i], largest));
    if (members.size() <= c) members.resize(c + 1);
    members[c].push_back(i);
  }
  const auto visit = [&](std::uint32_t i, std::uint32_t j) {
    const double d2 = core::norm2(core::minimum_image(points[j] - points[i], edges, periodic));
    const double contact = sizes[i] + sizes[j];
    if (d2 < contact * contact) f(std::min(i, j), std::max(i, j), std::sqrt(d2));
  };
  for (std::size_t b = 0; b < members.size(); ++b) {
    if (members[b].empty()) continue;
    double class_largest = 0.0;
    for (std::uint32_t i : members[b]) class_largest = std::max(class_largest, sizes[i]);
    // Cells 2 s_max(b) wide hold every partner of a point no larger than the class's largest.
    CellGrid grid(domain, periodic, 2.0 * class_largest, n);
    for (std::uint32_t i : members[b]) {
      grid.for_each_near(points[i], [&](std::uint32_t j) { visit(i, j); });
      grid.insert(i, points[i]);
    }
    for (std::size_t a = b + 1; a < members.size(); ++a) {
      for (std::uint32_t i : members[a]) {
        grid.for_each_near(points[i], [&](std::uint32_t j) { visit(i, j); });
      }
    }
  }
}

}  // namespace pebblepack::grid
