#pragma once

// Internal to the Jodrey-Tory engine: the cell grid of the spheres' reference centres.

#include <algorithm>
#include <array>
#include <cstdlib>
#include <limits>
#include <cstdint>
#include <vector>

#include "pebblepack/grid/flat_lists.h"

namespace pebblepack::packing {

/// A sphere's reference centre in 32-bit position units (a periodic edge is 2^32 units; a walled
/// axis spans WALLED_FIRST to WALLED_FIRST + 2^30 units) and its index, as a cell of the
/// ReferenceGrid stores it.
struct ReferenceEntry {
  std::uint32_t x, y, z;
  std::uint32_t item;
};

/// A cell grid of reference centres, each cell's entries stored contiguously, so that rebuilding
/// a Verlet list reads the candidates' centres from a few consecutive cache lines rather than
/// from one line per candidate. Cells are found from the integer coordinates exactly: along a
/// periodic axis cell = (coordinate * cells) >> 32 and the cells wrap around; along a walled
/// axis the container spans [WALLED_FIRST, WALLED_FIRST + 2^30), cell =
/// ((coordinate - WALLED_FIRST) * cells) >> 30 (clamped to the grid), and the cells end there.
class ReferenceGrid {
 public:
  /// First 32-bit unit of the container along a walled axis (the engine maps a walled axis of
  /// extent L onto 4L, the container in the middle, so that differences never wrap).
  static constexpr std::uint32_t WALLED_FIRST = 0x60000000u;

  ReferenceGrid() = default;
  /// A grid of cells_per_axis[a] cells along axis a (each >= 1), periodic along the axes
  /// `periodic` names, holding `entries` filed by their coordinates, each cell with room for its
  /// entries and an eighth more.
  ReferenceGrid(std::array<std::uint32_t, 3> cells_per_axis,
                const std::vector<ReferenceEntry>& entries,
                std::array<bool, 3> periodic = {true, true, true})
      : cells_(cells_per_axis), periodic_(periodic) {
    std::vector<std::uint32_t> counts(static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2]);
    for (const ReferenceEntry& e : entries) ++counts[cell_of(e)];
    for (std::uint32_t& c : counts) c += c / 8 + 1;
    lists_ = grid::FlatLists<ReferenceEntry>(counts);
    for (const ReferenceEntry& e : entries) lists_.append(cell_of(e), e);
  }

  /// Index of the cell holding position units (x, y, z).
  std::uint32_t cell_of(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    return (axis_cell(z, 2) * cells_[1] + axis_cell(y, 1)) * cells_[0] + axis_cell(x, 0);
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
    for_each_cell_near(x, y, z, [&](const ReferenceEntry* first, const ReferenceEntry* last) {
      for (const ReferenceEntry* e = first; e != last; ++e) f(*e);
    });
  }

  /// Calls f(first, last) with the entries [first, last) of each cell in the 3x3x3 block of
  /// cells around the cell of (x, y, z), each cell once even where fewer than three cells span
  /// an axis (a whole cell at a time, so that the caller's loop over it can be branch-free).
  template <class F>
  void for_each_cell_near(std::uint32_t x, std::uint32_t y, std::uint32_t z, F&& f) const {
    for_each_cell_within(x, y, z, {1, 1, 1}, f);
  }

  /// As for_each_cell_near for the block of cells within `reach[a]` (>= 1) cells of the cell of
  /// (x, y, z) along each axis a: the (2 reach + 1)^3 cells around it, clipped at walls, wrapped
  /// along periodic axes, each cell once; in ascending order along each axis from the lowest.
  template <class F>
  void for_each_cell_within(std::uint32_t x, std::uint32_t y, std::uint32_t z,
                            std::array<std::uint32_t, 3> reach, F&& f) const {
    for_each_cell_within(x, y, z, reach, {0.0, 0.0, 0.0}, 0.0, f);
  }

  /// As above, skipping the cells of the block that lie wholly farther than sqrt(distance2)
  /// from every point of the query's own cell, given the cells' edge lengths `width` (so that a
  /// wide block is scanned as a ball rather than a cube); width 0 skips none.
  template <class F>
  void for_each_cell_within(std::uint32_t x, std::uint32_t y, std::uint32_t z,
                            std::array<std::uint32_t, 3> reach, std::array<double, 3> width,
                            double distance2, F&& f) const {
    const std::array<std::uint32_t, 3> c = {axis_cell(x, 0), axis_cell(y, 1), axis_cell(z, 2)};
    std::array<std::uint32_t, 3> first;  // lowest cell, before wrapping (may be "negative")
    std::array<std::uint32_t, 3> count;
    for (int a = 0; a < 3; ++a) {
      const std::uint32_t n = cells_[a];
      if (periodic_[a] && 2 * std::uint64_t{reach[a]} + 1 >= n) {
        first[a] = 0;  // the block wraps onto itself: every cell once
        count[a] = n;
      } else if (periodic_[a]) {
        first[a] = c[a] >= reach[a] ? c[a] - reach[a] : c[a] + n - reach[a];
        count[a] = 2 * reach[a] + 1;
      } else {
        first[a] = c[a] >= reach[a] ? c[a] - reach[a] : 0;
        count[a] = std::min(c[a] + reach[a], n - 1) - first[a] + 1;
      }
    }
    const auto wrap = [](std::uint32_t v, std::uint32_t n) { return v >= n ? v - n : v; };
    // Lower bound of the distance along axis a to the k-th cell of the block: (|offset| - 1)
    // cell widths, offset counted from the query's cell (0 where the block wraps onto itself).
    std::array<std::int64_t, 3> offset0;  // offset of the block's first cell
    for (int a = 0; a < 3; ++a) {
      const bool all = periodic_[a] && count[a] == cells_[a];
      offset0[a] = all || width[a] == 0.0
                       ? std::numeric_limits<std::int64_t>::min()
                       : (periodic_[a] ? -static_cast<std::int64_t>(reach[a])
                                       : static_cast<std::int64_t>(first[a]) - c[a]);
    }
    const auto gap2 = [&](int a, std::uint32_t k) {
      if (offset0[a] == std::numeric_limits<std::int64_t>::min()) return 0.0;
      const std::int64_t o = offset0[a] + k;
      const double cells_between = static_cast<double>(std::max<std::int64_t>(0, std::abs(o) - 1));
      return cells_between * cells_between * width[a] * width[a];
    };
    const bool cull = distance2 > 0.0;
    for (std::uint32_t iz = 0; iz < count[2]; ++iz) {
      const double gz = cull ? gap2(2, iz) : 0.0;
      if (cull && gz >= distance2) continue;
      const std::uint32_t cz = wrap(first[2] + iz, cells_[2]);
      for (std::uint32_t iy = 0; iy < count[1]; ++iy) {
        const double gyz = cull ? gz + gap2(1, iy) : 0.0;
        if (cull && gyz >= distance2) continue;
        const std::uint32_t row = (cz * cells_[1] + wrap(first[1] + iy, cells_[1])) * cells_[0];
        // Along x the cells kept form one run, found without testing each: those with
        // max(0, |o| - 1)^2 w^2 < distance2 - gyz, i.e. |o| <= 1 + the largest whole number
        // below sqrt(distance2 - gyz) / w (rounded up: a cell too many costs only time).
        std::uint32_t begin_x = 0;
        std::uint32_t end_x = count[0];
        if (cull && offset0[0] != std::numeric_limits<std::int64_t>::min()) {
          const double cells_within = std::sqrt(distance2 - gyz) / width[0] * (1.0 + 1e-12);
          const std::int64_t reach_x =
              static_cast<std::int64_t>(std::min(cells_within, 4294967296.0)) + 1;
          begin_x = static_cast<std::uint32_t>(std::max<std::int64_t>(0, -reach_x - offset0[0]));
          end_x = static_cast<std::uint32_t>(
              std::clamp<std::int64_t>(reach_x - offset0[0] + 1, 0, count[0]));
        }
        for (std::uint32_t ix = begin_x; ix < end_x; ++ix) {
          const std::uint32_t cell = row + wrap(first[0] + ix, cells_[0]);
          f(lists_.begin(cell), lists_.end(cell));
        }
      }
    }
  }

  /// Number of cells along each axis.
  const std::array<std::uint32_t, 3>& cells() const { return cells_; }

 private:
  /// The cell along axis a of coordinate v.
  std::uint32_t axis_cell(std::uint32_t v, int a) const {
    if (periodic_[a]) return static_cast<std::uint32_t>((std::uint64_t{v} * cells_[a]) >> 32);
    const std::int64_t offset = std::int64_t{v} - WALLED_FIRST;
    const std::uint64_t inside = static_cast<std::uint64_t>(
        std::clamp<std::int64_t>(offset, 0, (std::int64_t{1} << 30) - 1));
    return static_cast<std::uint32_t>((inside * cells_[a]) >> 30);
  }

  std::array<std::uint32_t, 3> cells_{1, 1, 1};
  std::array<bool, 3> periodic_{true, true, true};
  grid::FlatLists<ReferenceEntry> lists_;
};

}  // namespace pebblepack::packing
