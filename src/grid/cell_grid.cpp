#include "pebblepack/grid/cell_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace pebblepack::grid {

CellGrid::CellGrid(const core::Aabb& domain, std::array<bool, 3> periodic, double reach,
                   std::size_t item_count, int span)
    : domain_(domain), periodic_(periodic), span_(span) {
  if (!(reach > 0.0) || !std::isfinite(reach)) {
    throw std::invalid_argument(
        fmt::format("CellGrid: reach must be a finite number > 0 (got {})", reach));
  }
  if (span < 1 || span > MAX_SPAN) {
    throw std::invalid_argument(
        fmt::format("CellGrid: span must lie in [1, {}] (got {})", MAX_SPAN, span));
  }
  const double min_cell_width = reach / span;
  const core::Vec3 extent = domain.extent();
  std::size_t total = 1;
  for (int a = 0; a < 3; ++a) {
    if (!(extent[a] > 0.0)) {
      throw std::invalid_argument(
          fmt::format("CellGrid: domain extent along axis {} must be > 0 (got {})", a, extent[a]));
    }
    // At most ~2^10 cells per axis and 2^24 in all keeps the head array small.
    const double wanted = std::floor(extent[a] / min_cell_width);
    cells_[a] = static_cast<int>(std::clamp(wanted, 1.0, 1024.0));
    total *= static_cast<std::size_t>(cells_[a]);
  }
  while (total > (std::size_t{1} << 24)) {
    total = 1;
    for (int a = 0; a < 3; ++a) {
      cells_[a] = std::max(1, cells_[a] / 2);
      total *= static_cast<std::size_t>(cells_[a]);
    }
  }
  for (int a = 0; a < 3; ++a) {
    width_[a] = extent[a] / cells_[a];
    inverse_width_[a] = 1.0 / width_[a];
  }
  head_.assign(total, NONE);
  next_.assign(item_count, NONE);
  prev_.assign(item_count, NONE);
  cell_of_.assign(item_count, NONE);
}

std::array<int, 3> CellGrid::cell_coordinates(const core::Vec3& point) const {
  std::array<int, 3> c;
  for (int a = 0; a < 3; ++a) {
    const double t = (point[a] - domain_.lower[a]) * inverse_width_[a];
    const int n = cells_[a];
    // The common case, a point inside the domain, costs one truncation; only points outside it
    // (periodic: a whole number of periods away) take the slow path.
    if (t >= 0.0 && t < n) {
      c[a] = std::min(static_cast<int>(t), n - 1);
    } else if (periodic_[a]) {
      const double cell = std::floor(t);
      double w = cell - n * std::floor(cell / n);
      if (w >= n) w -= n;
      c[a] = std::clamp(static_cast<int>(w), 0, n - 1);
    } else {
      c[a] = t < 0.0 || std::isnan(t) ? 0 : n - 1;
    }
  }
  return c;
}

std::size_t CellGrid::cell_index(const core::Vec3& point) const {
  const std::array<int, 3> c = cell_coordinates(point);
  return (static_cast<std::size_t>(c[2]) * cells_[1] + c[1]) * cells_[0] + c[0];
}

void CellGrid::insert(std::uint32_t item, const core::Vec3& point) {
  const auto cell = static_cast<std::uint32_t>(cell_index(point));
  cell_of_[item] = cell;
  prev_[item] = NONE;
  next_[item] = head_[cell];
  if (head_[cell] != NONE) prev_[head_[cell]] = item;
  head_[cell] = item;
}

void CellGrid::unlink(std::uint32_t item) {
  const std::uint32_t cell = cell_of_[item];
  if (prev_[item] != NONE) {
    next_[prev_[item]] = next_[item];
  } else {
    head_[cell] = next_[item];
  }
  if (next_[item] != NONE) prev_[next_[item]] = prev_[item];
}

void CellGrid::move(std::uint32_t item, const core::Vec3& point) {
  const auto cell = static_cast<std::uint32_t>(cell_index(point));
  if (cell == cell_of_[item]) return;
  unlink(item);
  insert(item, point);
}

}  // namespace pebblepack::grid
