#pragma once

// Internal to the Jodrey-Tory engine: the per-sphere record the inner loop reads, and the
// markers its neighbour field uses.

#include <cstdint>
#include <limits>

namespace pebblepack::packing {

inline constexpr double INFINITE = std::numeric_limits<double>::infinity();
/// Sphere::nearest of a sphere with an empty list; sphere indices stay below it.
inline constexpr std::uint32_t NONE = 0x7fffffffu;
/// Set in Sphere::nearest while the key is only a lower bound (see Sphere::nearest).
inline constexpr std::uint32_t STALE = 0x80000000u;

/// Everything the inner loop needs of one sphere, in one cache line.
///
/// Centres are in position units: a periodic edge of length L is 2^64 units, so a coordinate is
/// a uint64_t that wraps around the box by itself, the signed difference of two coordinates is
/// the minimum image, and no position ever needs wrapping or an image shift. A walled axis maps
/// 4 L onto 2^64 units (WALLED_RANGE, position_frame.h), so that the same signed difference is
/// the plain one. Every move changes a coordinate by a whole number of units (resolution
/// L / 2^64 ~ 5e-20 L), so the trajectory is exactly the same whatever the neighbour lists do.
/// The reference centre of the Verlet list is the centre's top 32 bits at the last rebuild (a
/// resolution of L / 2^32 is plenty for it).
struct alignas(64) Sphere {
  std::uint64_t x, y, z;              ///< centre, position units
  double f;                           ///< size factor f_I
  /// Squared scaled distance of Eq. 2 to the nearest neighbour, or a lower bound of it while
  /// the STALE bit of `nearest` is set.
  double key;
  /// That neighbour (NONE for an empty list). When the nearest neighbour moves away, the sphere
  /// does not look again at once: its old key is still a lower bound of the new minimum (the
  /// other distances have not changed, the one to the nearest has grown), so the STALE bit is
  /// set instead and the key left. A stale key only looks too small to the block minima; the
  /// sphere looks again at its whole list if it reaches the top (settle_top), so the smallest
  /// key, the worst pair and Eq. 1 are exactly those of eager updates. Most stale spheres never
  /// get there: they move, or a neighbour comes closer than the old key, first (either gives
  /// the exact key).
  std::uint32_t nearest;
  std::uint32_t stamp;                ///< marks of the current iteration (see KeyIndex::stamp)
  std::uint32_t ref_x, ref_y, ref_z;  ///< reference centre, top 32 bits of the coordinates
  std::uint32_t mark;                 ///< marks old neighbours while a list is rebuilt
};
static_assert(sizeof(Sphere) == 64);

}  // namespace pebblepack::packing
