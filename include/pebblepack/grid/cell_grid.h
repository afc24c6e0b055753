#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "pebblepack/core/aabb.h"
#include "pebblepack/core/vec3.h"

namespace pebblepack::grid {

/// A uniform cell grid over a box holding items (sphere indices) in intrusive per-cell lists,
/// so an item moves between cells in O(1). Cells are at least reach / span wide, so the block of
/// (2 span + 1)^3 cells around a point holds every item within `reach` of it. Periodic axes
/// wrap; on walled axes points outside the box fall into the border cells.
class CellGrid {
 public:
  /// Item sentinel: "no item".
  static constexpr std::uint32_t NONE = 0xffffffffu;

  /// A grid over `domain` for items 0 .. item_count-1, none inserted yet; `span` >= 1.
  CellGrid(const core::Aabb& domain, std::array<bool, 3> periodic, double reach,
           std::size_t item_count, int span = 1);

  /// Files `item` under the cell of `point` (the item must not be in the grid).
  void insert(std::uint32_t item, const core::Vec3& point);
  /// Refiles an inserted `item` under the cell of `point`.
  void move(std::uint32_t item, const core::Vec3& point);
  /// Number of cells along each axis.
  const std::array<int, 3>& cells_per_axis() const { return cells_; }
  /// Edge length of a cell along each axis.
  const core::Vec3& cell_width() const { return width_; }

  /// Calls f(item) for every item in the block of (2 span + 1)^3 cells around the cell of
  /// `point`, each cell once even where fewer cells than that span a periodic axis.
  template <class F>
  void for_each_near(const core::Vec3& point, F&& f) const {
    const std::array<int, 3> c = cell_coordinates(point);
    constexpr int MAX_BLOCK = 2 * MAX_SPAN + 1;
    std::array<std::array<int, MAX_BLOCK>, 3> axis_cells;
    std::array<int, 3> axis_count;
    for (int a = 0; a < 3; ++a) {
      int k = 0;
      if (periodic_[a] && cells_[a] <= 2 * span_) {
        for (int v = 0; v < cells_[a]; ++v) axis_cells[a][k++] = v;  // every cell, once
      } else {
        for (int offset = -span_; offset <= span_; ++offset) {
          int v = c[a] + offset;
          if (periodic_[a]) {
            v = (v + cells_[a]) % cells_[a];
          } else if (v < 0 || v >= cells_[a]) {
            continue;
          }
          axis_cells[a][k++] = v;
        }
      }
      axis_count[a] = k;
    }
    for (int iz = 0; iz < axis_count[2]; ++iz) {
      for (int iy = 0; iy < axis_count[1]; ++iy) {
        const std::size_t row =
            (static_cast<std::size_t>(axis_cells[2][iz]) * cells_[1] + axis_cells[1][iy]) *
            cells_[0];
        for (int ix = 0; ix < axis_count[0]; ++ix) {
          for (std::uint32_t item = head_[row + axis_cells[0][ix]]; item != NONE;
               item = next_[item]) {
            f(item);
          }
        }
      }
    }
  }

  /// Largest span.
  static constexpr int MAX_SPAN = 3;

 private:
  std::array<int, 3> cell_coordinates(const core::Vec3& point) const;
  std::size_t cell_index(const core::Vec3& point) const;
  void unlink(std::uint32_t item);

  core::Aabb domain_;
  std::array<bool, 3> periodic_;
  std::array<int, 3> cells_;
  int span_ = 1;
  core::Vec3 width_;
  core::Vec3 inverse_width_;
  std::vector<std::uint32_t> head_;
  std::vector<std::uint32_t> next_;
  std::vector<std::uint32_t> prev_;
  std::vector<std::uint32_t> cell_of_;
};

}  // namespace pebblepack::grid
