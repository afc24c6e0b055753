#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "pebblepack/core/aabb.h"
#include "pebblepack/core/vec3.h"

namespace pebblepack::grid {

/// A uniform cell grid over a box, each cell at least `min_cell_width` wide, holding items
/// (sphere indices) in intrusive per-cell lists so an item moves between cells in O(1).
/// Periodic axes wrap; on walled axes points outside the box fall into the border cells.
class CellGrid {
 public:
  /// Item sentinel: "no item".
  static constexpr std::uint32_t NONE = 0xffffffffu;

  /// A grid over `domain` for items 0 .. item_count-1, none inserted yet.
  CellGrid(const core::Aabb& domain, std::array<bool, 3> periodic, double min_cell_width,
           std::size_t item_count);

  /// Files `item` under the cell of `point` (the item must not be in the grid).
  void insert(std::uint32_t item, const core::Vec3& point);
  /// Refiles an inserted `item` under the cell of `point`.
  void move(std::uint32_t item, const core::Vec3& point);
  /// Number of cells along each axis.
  const std::array<int, 3>& cells_per_axis() const { return cells_; }
  /// Edge length of a cell along each axis.
  const core::Vec3& cell_width() const { return width_; }

  /// Calls f(item) for every item in the 3x3x3 block of cells around the cell of `point`, each
  /// cell once even where fewer than three cells span a periodic axis.
  template <class F>
  void for_each_near(const core::Vec3& point, F&& f) const {
    const std::array<int, 3> c = cell_coordinates(point);
    std::array<std::array<int, 3>, 3> axis_cells;
    std::array<int, 3> axis_count;
    for (int a = 0; a < 3; ++a) {
      int k = 0;
      for (int offset = -1; offset <= 1; ++offset) {
        int v = c[a] + offset;
        if (periodic_[a]) {
          if (cells_[a] < 3 && offset == -1) continue;  // -1 and +1 name the same cell, or c
          if (cells_[a] == 1 && offset == 1) continue;
          v = (v + cells_[a]) % cells_[a];
        } else if (v < 0 || v >= cells_[a]) {
          continue;
        }
        axis_cells[a][k++] = v;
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

 private:
  std::array<int, 3> cell_coordinates(const core::Vec3& point) const;
  std::size_t cell_index(const core::Vec3& point) const;
  void unlink(std::uint32_t item);

  core::Aabb domain_;
  std::array<bool, 3> periodic_;
  std::array<int, 3> cells_;
  core::Vec3 width_;
  core::Vec3 inverse_width_;
  std::vector<std::uint32_t> head_;
  std::vector<std::uint32_t> next_;
  std::vector<std::uint32_t> prev_;
  std::vector<std::uint32_t> cell_of_;
};

}  // namespace pebblepack::grid
