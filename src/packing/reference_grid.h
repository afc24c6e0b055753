#pragma once

// Internal to the Jodrey-Tory engine: the cell grid of the spheres' reference centres.

#include <array>
#include <cstdint>
#include <vector>

#include "pebblepack/grid/flat_lists.h"

namespace pebblepack::packing {

/// A sphere's reference centre in 32-bit position units (a periodic edge is 2^32 units) and
/// its index, as a cell of the ReferenceGrid stores it.
struct ReferenceEntry {
  std::uint32_t x, y, z;
  std::uint32_t item;
};

/// A periodic cell grid of reference centres, each cell's entries stored contiguously, so that
/// rebuilding a Verlet list reads the candidates' centres from a few consecutive cache lines
/// rather than from one line per candidate. Cells are found from the integer coordinates
/// exactly: cell = (coordinate * cells) >> 32.
class ReferenceGrid {
 public:
  ReferenceGrid() = default;
  /// A grid of cells_per_axis[a] cells along axis a (each >= 1), holding `entries` filed by
  /// their coordinates, each cell with room for its entries and an eighth more.
  ReferenceGrid(std::array<std::uint32_t, 3> cells_per_axis,
                const std::vector<ReferenceEntry>& entries)
      : cells_(cells_per_axis) {
    std::vector<std::uint32_t> counts(static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2]);
    for (const ReferenceEntry& e : entries) ++counts[cell_of(e)];
    for (std::uint32_t& c : counts) c += c / 8 + 1;
    lists_ = grid::FlatLists<ReferenceEntry>(counts);
    for (const ReferenceEntry& e : entries) lists_.append(cell_of(e), e);
  }

  /// Index of the cell holding position units (x, y, z).
  std::uint32_t cell_of(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    const auto cx = static_cast<std::uint32_t>((std::uint64_t{x} * cells_[0]) >> 32);
    const auto cy = static_cast<std::uint32_t>((std::uint64_t{y} * cells_[1]) >> 32);
    const auto cz = static_cast<std::uint32_t>((std::uint64_t{z} * cells_[2]) >> 32);
    return (cz * cells_[1] + cy) * cells_[0] + cx;
  }
  /// Index of the cell holding entry e.
  std::uint32_t cell_of(const ReferenceEntry& e) const { return cell_of(e.x, e.y, e.z); }

  /// Moves the entry of e.item, filed under `old_cell`, to e's coordinates.
  void move(std::uint32_t old_cell, const ReferenceEntry& e) {
    const std::uint32_t new_cell = cell_of(e);
    ReferenceEntry* first = lists_.begin(old_cell);
    const std::uint32_t n = lists_.size(old_cell);
    for (std::uint32_t k = 0; k < n; ++k) {
      if (first[k].item == e.item) {
        if (new_cell == old_cell) {
          first[k] = e;
        } else {
          lists_.remove_at(old_cell, k);
          lists_.append(new_cell, e);
        }
        return;
      }
    }
  }

  /// Calls f(entry) for every entry in the 3x3x3 block of cells around the cell of (x, y, z),
  /// each cell once even where fewer than three cells span an axis.
  template <class F>
  void for_each_near(std::uint32_t x, std::uint32_t y, std::uint32_t z, F&& f) const {
    const std::array<std::uint32_t, 3> c = {
        static_cast<std::uint32_t>((std::uint64_t{x} * cells_[0]) >> 32),
        static_cast<std::uint32_t>((std::uint64_t{y} * cells_[1]) >> 32),
        static_cast<std::uint32_t>((std::uint64_t{z} * cells_[2]) >> 32)};
    std::array<std::array<std::uint32_t, 3>, 3> axis_cells;
    std::array<int, 3> axis_count;
    for (int a = 0; a < 3; ++a) {
      const std::uint32_t n = cells_[a];
      if (n < 3) {
        for (std::uint32_t v = 0; v < n; ++v) axis_cells[a][v] = v;
        axis_count[a] = static_cast<int>(n);
      } else {
        axis_cells[a] = {c[a] == 0 ? n - 1 : c[a] - 1, c[a], c[a] + 1 == n ? 0 : c[a] + 1};
        axis_count[a] = 3;
      }
    }
    for (int iz = 0; iz < axis_count[2]; ++iz) {
      for (int iy = 0; iy < axis_count[1]; ++iy) {
        const std::uint32_t row = (axis_cells[2][iz] * cells_[1] + axis_cells[1][iy]) * cells_[0];
        for (int ix = 0; ix < axis_count[0]; ++ix) {
          const std::uint32_t cell = row + axis_cells[0][ix];
          for (const ReferenceEntry *e = lists_.begin(cell), *end = lists_.end(cell); e != end;
               ++e) {
            f(*e);
          }
        }
      }
    }
  }

 private:
  std::array<std::uint32_t, 3> cells_{1, 1, 1};
  grid::FlatLists<ReferenceEntry> lists_;
};

}  // namespace pebblepack::packing
