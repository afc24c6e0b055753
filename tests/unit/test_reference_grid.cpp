// Tests of the Jodrey-Tory engine's reference grid (src/packing/engine/reference_grid.h) against brute
// force: every entry within one cell width of a query point (periodic, 32-bit units) is visited
// exactly once, also after entries have been moved between cells and with fewer than three
// cells along an axis.

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "packing/engine/reference_grid.h"
#include "pebblepack/core/random.h"

namespace {

using pebblepack::core::make_random_engine;
using pebblepack::core::RandomEngine;
using pebblepack::packing::ReferenceEntry;
using pebblepack::packing::ReferenceGrid;

constexpr double UNITS = 4294967296.0;  // 2^32 units per periodic edge

ReferenceEntry random_entry(RandomEngine& engine, std::uint32_t item) {
  auto coordinate = [&] { return static_cast<std::uint32_t>(engine() >> 32); };
  const std::uint32_t x = coordinate();
  const std::uint32_t y = coordinate();
  const std::uint32_t z = coordinate();
  return {x, y, z, item};
}

/// Periodic separation along one axis in units of the edge, by brute force over the images.
double axis_separation(std::uint32_t a, std::uint32_t b) {
  const double d = (static_cast<double>(b) - static_cast<double>(a)) / UNITS;
  double best = d;
  for (double shift : {-1.0, 1.0}) {
    if (std::abs(d + shift) < std::abs(best)) best = d + shift;
  }
  return best;
}

void expect_block_complete(const ReferenceGrid& grid, const std::vector<ReferenceEntry>& entries,
                           std::array<std::uint32_t, 3> cells, const ReferenceEntry& query) {
  std::map<std::uint32_t, int> seen;
  grid.for_each_near(query.x, query.y, query.z, [&](const ReferenceEntry& e) {
    ++seen[e.item];
    EXPECT_EQ(e.x, entries[e.item].x);
    EXPECT_EQ(e.y, entries[e.item].y);
    EXPECT_EQ(e.z, entries[e.item].z);
  });
  for (const auto& [item, count] : seen) EXPECT_EQ(count, 1) << "item " << item;
  for (const ReferenceEntry& e : entries) {
    // Anything within one cell width along every axis must be found (the engine's cells are at
    // least one reach wide, so this is its completeness condition).
    bool near = true;
    const std::array<std::uint32_t, 3> q = {query.x, query.y, query.z};
    const std::array<std::uint32_t, 3> p = {e.x, e.y, e.z};
    for (int a = 0; a < 3; ++a) {
      if (std::abs(axis_separation(q[a], p[a])) >= 1.0 / cells[a]) near = false;
    }
    if (near) {
      EXPECT_EQ(seen.count(e.item), 1u) << "missed item " << e.item;
    }
  }
}

TEST(ReferenceGrid, FindsEveryEntryWithinACellWidthExactlyOnce) {
  for (const std::array<std::uint32_t, 3> cells :
       {std::array<std::uint32_t, 3>{7, 7, 7}, {5, 3, 9}, {2, 4, 1}, {1, 1, 1}}) {
    RandomEngine engine = make_random_engine(3, cells[0] * 100 + cells[1] * 10 + cells[2]);
    std::vector<ReferenceEntry> entries;
    for (std::uint32_t i = 0; i < 600; ++i) entries.push_back(random_entry(engine, i));
    const ReferenceGrid grid(cells, entries);
    for (int q = 0; q < 40; ++q) {
      expect_block_complete(grid, entries, cells, random_entry(engine, 0));
    }
  }
}

TEST(ReferenceGrid, MovedEntriesAreFoundAtTheirNewPlaceOnly) {
  const std::array<std::uint32_t, 3> cells = {6, 6, 6};
  RandomEngine engine = make_random_engine(5, 0);
  std::vector<ReferenceEntry> entries;
  for (std::uint32_t i = 0; i < 400; ++i) entries.push_back(random_entry(engine, i));
  ReferenceGrid grid(cells, entries);
  for (int round = 0; round < 2000; ++round) {
    const auto item = static_cast<std::uint32_t>(pebblepack::core::uniform_index(engine, 400));
    const std::uint32_t old_cell = grid.cell_of(entries[item]);
    // Small moves (same cell, mostly) and jumps anywhere, so cells fill past their room.
    ReferenceEntry moved = round % 3 == 0 ? random_entry(engine, item) : entries[item];
    if (round % 3 != 0) moved.x += static_cast<std::uint32_t>(engine() >> 40);
    grid.move(old_cell, moved);
    entries[item] = moved;
  }
  for (int q = 0; q < 60; ++q) expect_block_complete(grid, entries, cells, random_entry(engine, 0));
}

TEST(ReferenceGrid, CellOfSplitsTheEdgeEvenly) {
  const ReferenceGrid grid({4, 1, 3}, {});
  EXPECT_EQ(grid.cell_of(0, 0, 0), 0u);
  EXPECT_EQ(grid.cell_of(0x3fffffffu, 0xffffffffu, 0), 0u);
  EXPECT_EQ(grid.cell_of(0x40000000u, 0, 0), 1u);
  EXPECT_EQ(grid.cell_of(0xffffffffu, 0, 0), 3u);
  EXPECT_EQ(grid.cell_of(0, 0, 0xffffffffu), 2u * 4u + 0u);
}

/// An entry with walled axes (per `periodic`) inside the container's span [WALLED_FIRST,
/// WALLED_FIRST + 2^30), periodic axes anywhere.
ReferenceEntry random_mixed_entry(RandomEngine& engine, std::uint32_t item,
                                  std::array<bool, 3> periodic) {
  std::array<std::uint32_t, 3> c;
  for (int a = 0; a < 3; ++a) {
    const auto r = static_cast<std::uint32_t>(engine() >> 32);
    c[a] = periodic[a] ? r : ReferenceGrid::WALLED_FIRST + (r >> 2);
  }
  return {c[0], c[1], c[2], item};
}

TEST(ReferenceGrid, WalledAxesFindEveryNeighbourOnceAndNeverWrap) {
  for (const std::array<bool, 3> periodic :
       {std::array<bool, 3>{false, false, false}, {true, true, false}, {false, false, true}}) {
    for (const std::array<std::uint32_t, 3> cells :
         {std::array<std::uint32_t, 3>{6, 5, 7}, {2, 3, 1}, {9, 9, 3}}) {
      RandomEngine engine = make_random_engine(11, cells[0] * 10 + periodic[0] + 2 * periodic[2]);
      std::vector<ReferenceEntry> entries;
      for (std::uint32_t i = 0; i < 500; ++i) {
        entries.push_back(random_mixed_entry(engine, i, periodic));
      }
      const ReferenceGrid grid(cells, entries, periodic);
      for (int q = 0; q < 40; ++q) {
        const ReferenceEntry query = random_mixed_entry(engine, 0, periodic);
        std::map<std::uint32_t, int> seen;
        grid.for_each_near(query.x, query.y, query.z,
                           [&](const ReferenceEntry& e) { ++seen[e.item]; });
        const std::array<std::uint32_t, 3> qc = {query.x, query.y, query.z};
        for (const ReferenceEntry& e : entries) {
          const std::array<std::uint32_t, 3> pc = {e.x, e.y, e.z};
          bool near = true;    // within a cell width along every axis: must be found
          bool across = false;  // walled axis farther than two cell widths: must not be
          for (int a = 0; a < 3; ++a) {
            // Separation in units of the axis span (2^32 periodic, 2^30 walled, no wrap).
            const double s = periodic[a] ? axis_separation(qc[a], pc[a])
                                         : (static_cast<double>(pc[a]) - qc[a]) / (UNITS / 4);
            if (std::abs(s) >= 1.0 / cells[a]) near = false;
            if (!periodic[a] && cells[a] >= 3 && std::abs(s) >= 2.0 / cells[a]) across = true;
          }
          if (near) {
            EXPECT_EQ(seen.count(e.item), 1u) << "missed item " << e.item;
          }
          if (across) {
            EXPECT_EQ(seen.count(e.item), 0u) << "wrapped to item " << e.item;
          }
        }
        for (const auto& [item, count] : seen) EXPECT_EQ(count, 1) << "item " << item;
      }
    }
  }
}

TEST(ReferenceGrid, WiderBlocksFindEveryEntryWithinTheirReachOnce) {
  // The engine's queries across size classes: reach[a] cells along each axis, wrapping along
  // periodic axes (each cell once when the block wraps onto itself), clipped at walls.
  for (const std::array<bool, 3> periodic :
       {std::array<bool, 3>{true, true, true}, {false, true, false}}) {
    for (const std::array<std::uint32_t, 3> reach :
         {std::array<std::uint32_t, 3>{2, 3, 1}, {4, 4, 4}, {1, 6, 2}}) {
      const std::array<std::uint32_t, 3> cells = {9, 8, 7};
      RandomEngine engine = make_random_engine(13, reach[0] * 100 + reach[1] * 10 + reach[2]);
      std::vector<ReferenceEntry> entries;
      for (std::uint32_t i = 0; i < 800; ++i) {
        entries.push_back(random_mixed_entry(engine, i, periodic));
      }
      const ReferenceGrid grid(cells, entries, periodic);
      for (int q = 0; q < 30; ++q) {
        const ReferenceEntry query = random_mixed_entry(engine, 0, periodic);
        std::map<std::uint32_t, int> seen;
        grid.for_each_cell_within(query.x, query.y, query.z, reach,
                                  [&](const ReferenceEntry* e, const ReferenceEntry* last) {
                                    for (; e != last; ++e) ++seen[e->item];
                                  });
        for (const auto& [item, count] : seen) EXPECT_EQ(count, 1) << "item " << item;
        const std::array<std::uint32_t, 3> qc = {query.x, query.y, query.z};
        for (const ReferenceEntry& e : entries) {
          const std::array<std::uint32_t, 3> pc = {e.x, e.y, e.z};
          bool near = true;     // within reach cell widths along every axis: must be found
          bool far = false;     // beyond reach + 1 cell widths along some axis: must not be
          for (int a = 0; a < 3; ++a) {
            const double s = periodic[a] ? axis_separation(qc[a], pc[a])
                                         : (static_cast<double>(pc[a]) - qc[a]) / (UNITS / 4);
            const double width = 1.0 / cells[a];
            if (std::abs(s) >= reach[a] * width) near = false;
            if (2 * reach[a] + 1 < cells[a] && std::abs(s) >= (reach[a] + 1) * width) far = true;
          }
          if (near) {
            EXPECT_EQ(seen.count(e.item), 1u) << "missed item " << e.item;
          }
          if (far) {
            EXPECT_EQ(seen.count(e.item), 0u) << "too far, item " << e.item;
          }
        }
      }
    }
  }
}

TEST(ReferenceGrid, BallScanFindsEveryEntryWithinItsRadiusOnce) {
  // The cube of cells culled to a ball: given the cell widths (here in units of the axis span),
  // every entry within the radius of the query is still visited, and exactly once.
  for (const std::array<bool, 3> periodic :
       {std::array<bool, 3>{true, true, true}, {false, true, false}}) {
    const std::array<std::uint32_t, 3> cells = {17, 15, 13};
    const std::array<double, 3> width = {1.0 / 17, 1.0 / 15, 1.0 / 13};
    const std::array<std::uint32_t, 3> reach = {5, 5, 4};
    const double radius = 0.29;  // below reach * width along every axis (5/17, 5/15, 4/13)
    RandomEngine engine = make_random_engine(17, periodic[0]);
    std::vector<ReferenceEntry> entries;
    for (std::uint32_t i = 0; i < 3000; ++i) entries.push_back(random_mixed_entry(engine, i, periodic));
    const ReferenceGrid grid(cells, entries, periodic);
    std::size_t visited = 0;
    std::size_t cube = 0;
    for (int q = 0; q < 30; ++q) {
      const ReferenceEntry query = random_mixed_entry(engine, 0, periodic);
      std::map<std::uint32_t, int> seen;
      grid.for_each_cell_within(query.x, query.y, query.z, reach, width, radius * radius,
                                [&](const ReferenceEntry* e, const ReferenceEntry* last) {
                                  for (; e != last; ++e) ++seen[e->item];
                                });
      grid.for_each_cell_within(query.x, query.y, query.z, reach,
                                [&](const ReferenceEntry* e, const ReferenceEntry* last) {
                                  cube += static_cast<std::size_t>(last - e);
                                });
      visited += seen.size();
      for (const auto& [item, count] : seen) EXPECT_EQ(count, 1) << "item " << item;
      const std::array<std::uint32_t, 3> qc = {query.x, query.y, query.z};
      for (const ReferenceEntry& e : entries) {
        const std::array<std::uint32_t, 3> pc = {e.x, e.y, e.z};
        double d2 = 0.0;
        for (int a = 0; a < 3; ++a) {
          const double s = periodic[a] ? axis_separation(qc[a], pc[a])
                                       : (static_cast<double>(pc[a]) - qc[a]) / (UNITS / 4);
          d2 += s * s;
        }
        if (d2 < radius * radius) {
          EXPECT_EQ(seen.count(e.item), 1u) << "missed item " << e.item;
        }
      }
    }
    EXPECT_LT(visited, cube) << "the ball scan culled nothing";
  }
}

TEST(ReferenceGrid, WalledAxisCellsSpanTheContainerAndClampOutside) {
  const ReferenceGrid grid({4, 1, 1}, {}, {false, true, true});
  const std::uint32_t first = ReferenceGrid::WALLED_FIRST;
  EXPECT_EQ(grid.cell_of(first, 0, 0), 0u);
  EXPECT_EQ(grid.cell_of(first + 0x0fffffffu, 0, 0), 0u);
  EXPECT_EQ(grid.cell_of(first + 0x10000000u, 0, 0), 1u);
  EXPECT_EQ(grid.cell_of(first + 0x3fffffffu, 0, 0), 3u);
  EXPECT_EQ(grid.cell_of(first - 5, 0, 0), 0u);            // just outside, below
  EXPECT_EQ(grid.cell_of(first + 0x40000005u, 0, 0), 3u);  // just outside, above
}

}  // namespace
