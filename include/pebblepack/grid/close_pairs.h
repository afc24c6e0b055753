#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "pebblepack/core/aabb.h"
#include "pebblepack/core/vec3.h"
#include "pebblepack/grid/cell_grid.h"

namespace pebblepack::grid {

/// Calls f(i, j, d) once for every pair i < j of `points` closer than `max_distance`, where d is
/// the separation (minimum image along the periodic axes of `domain`). Built on a fresh CellGrid;
/// needs max_distance < half of every periodic edge.
template <class F>
void for_each_close_pair(const std::vector<core::Vec3>& points, const core::Aabb& domain,
                         std::array<bool, 3> periodic, double max_distance, F&& f) {
  const core::Vec3 edges = domain.extent();
  CellGrid grid(domain, periodic, max_distance, points.size());
  const double max2 = max_distance * max_distance;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const core::Vec3& p = points[i];
    grid.for_each_near(p, [&](std::uint32_t j) {
      core::Vec3 d = points[j] - p;
      for (int a = 0; a < 3; ++a) {
        if (periodic[a]) d[a] -= edges[a] * std::nearbyint(d[a] / edges[a]);
      }
      const double d2 = core::norm2(d);
      if (d2 < max2) f(j, i, std::sqrt(d2));
    });
    grid.insert(i, p);
  }
}

}  // namespace pebblepack::grid
