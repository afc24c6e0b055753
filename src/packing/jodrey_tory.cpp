#include "pebblepack/packing/jodrey_tory.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <fmt/format.h>

#include "pebblepack/core/random.h"
#include "pebblepack/grid/close_pairs.h"
#include "pebblepack/grid/size_class.h"
#include "pebblepack/grid/verlet_lists.h"
#include "pebblepack/packing/block_minimum.h"
#include "pebblepack/packing/overlap_check.h"
#include "pebblepack/packing/run_control.h"
#include "pebblepack/psd/size_distribution.h"
#include "reference_grid.h"

namespace pebblepack::packing {

namespace {

using core::Vec3;
using grid::VerletLists;

constexpr double INFINITE = std::numeric_limits<double>::infinity();
constexpr std::uint32_t NONE = 0x7fffffffu;
/// Set in Sphere::nearest while the key is only a lower bound (see Sphere::nearest).
constexpr std::uint32_t STALE = 0x80000000u;
/// Relative tolerance of the stopping rule r~_out <= r~_in (far above rounding, far below any
/// physical scale).
constexpr double STOP_TOLERANCE = 1e-12;
/// 2^64 and 2^-64: a periodic edge is 2^64 position units.
constexpr double TWO_64 = 18446744073709551616.0;
constexpr double INVERSE_TWO_64 = 1.0 / TWO_64;
/// A walled axis of extent L is mapped onto WALLED_RANGE * L = 2^64 units with the container in
/// the middle, [1.5 L, 2.5 L): differences of two coordinates then never wrap around, and a move
/// that leaves the container for an instant (step 2, before the wall step) stays representable.
constexpr double WALLED_RANGE = 4.0;
constexpr double WALLED_FIRST = 1.5;
/// Start radii are kept this fraction below the container's inradius where that limits them, so
/// that the region the largest spheres may start in has a volume (DESIGN.md section 1, Start).
constexpr double START_CLEARANCE_MARGIN = 1e-2;
/// Target mode: iterations allowed once r~_out has reached r~*, as a multiple of the iterations
/// it took to get there, and at least this many per sphere.
constexpr std::uint64_t TARGET_BUDGET_FACTOR = 2;
constexpr std::uint64_t TARGET_BUDGET_PER_SPHERE = 100;

/// Everything the inner loop needs of one sphere, in one cache line.
///
/// Centres are in position units: a periodic edge of length L is 2^64 units, so a coordinate is
/// a uint64_t that wraps around the box by itself, the signed difference of two coordinates is
/// the minimum image, and no position ever needs wrapping or an image shift. A walled axis maps
/// 4 L onto 2^64 units (WALLED_RANGE), so that the same signed difference is the plain one.
/// Every move changes a coordinate by a whole number of units (resolution L / 2^64 ~ 5e-20 L),
/// so the trajectory is exactly the same whatever the neighbour lists do. The reference centre
/// of the Verlet list is the centre's top 32 bits at the last rebuild (a resolution of L / 2^32
/// is plenty for it).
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
  std::uint32_t stamp;                ///< marks of the current iteration (see next_stamp)
  std::uint32_t ref_x, ref_y, ref_z;  ///< reference centre, top 32 bits of the coordinates
  std::uint32_t mark;                 ///< marks old neighbours while a list is rebuilt
};
static_assert(sizeof(Sphere) == 64);

/// f^n for the move law of Eq. 3.
double power(double f, int n) {
  switch (n) {
    case 0:
      return 1.0;
    case 1:
      return f;
    case 2:
      return f * f;
    default:
      return f * f * f;
  }
}

/// A length in units rounded to the nearest whole unit (|units| < 2^63).
std::int64_t round_units(double units) {
  return static_cast<std::int64_t>(units + (units >= 0.0 ? 0.5 : -0.5));
}

/// Interleaves the low 10 bits of x, y, z (Morton order along a Z curve).
std::uint32_t morton_code(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  auto spread = [](std::uint32_t v) {
    v &= 0x3ffu;
    v = (v | (v << 16)) & 0x030000ffu;
    v = (v | (v << 8)) & 0x0300f00fu;
    v = (v | (v << 4)) & 0x030c30c3u;
    v = (v | (v << 2)) & 0x09249249u;
    return v;
  };
  return spread(x) | (spread(y) << 1) | (spread(z) << 2);
}

}  // namespace

/// Everything a Jodrey-Tory run keeps between iterations.
class JodreyToryState {
 public:
  /// A new run (from `start_centres`, or drawn ones if empty), or with `restore` the run it
  /// was taken from.
  JodreyToryState(const geometry::Container& container, std::vector<double> diameters,
                  const JodreyToryParameters& parameters, std::vector<Vec3> start_centres,
                  double outer_radius_scale, const JodreyToryCheckpoint* restore = nullptr);

  /// Step 6: r~_out <= r~_in, within STOP_TOLERANCE relative. Exactly, rounding can leave r~_out
  /// a few ulp above r~_in with phi_n - phi_t rounded to 0, and Eq. 1 would then never contract.
  /// Target mode: r~_in >= r~* (r~_out >= r~* always, so this includes step 6), or the iteration
  /// budget is spent.
  bool finished() const {
    const double stop = target_ > 0.0 ? target_ : outer_;
    return stop <= inner() * (1.0 + STOP_TOLERANCE) || iterations_ >= budget_end_;
  }
  bool step();
  /// Verifies and returns the packing; releases the neighbour lists and grid first, so the run
  /// cannot go on afterwards.
  Packing finish();
  JodreyToryCheckpoint checkpoint() const;
  double inner() const { return std::sqrt(minimum_.top_key()); }
  double nominal() const { return volume_factor_ * outer_ * outer_ * outer_; }
  double true_fraction() const {
    const double r = inner();
    return std::isfinite(r) ? volume_factor_ * r * r * r : INFINITE;
  }
  std::pair<std::size_t, std::size_t> worst_pair() const {
    const std::uint32_t i = minimum_.top();
    const std::uint32_t j = spheres_[i].nearest;
    return {std::min(i, j), std::max(i, j)};
  }
  double brute_force_inner() const;
  /// Debug builds: asserts, every so many iterations, that the tracked minimum of Eq. 2 (the heap
  /// top) equals the brute-force minimum over all pairs while the run is not finished.
  void debug_self_check() const;

  std::size_t size() const { return spheres_.size(); }
  std::uint64_t iterations() const { return iterations_; }
  double outer() const { return outer_; }
  double size_factor(std::size_t i) const { return spheres_[i].f; }
  Vec3 centre(std::size_t i) const { return position(static_cast<std::uint32_t>(i)); }

 private:
  /// Centre of sphere i in the container's frame (engine units); along periodic axes within one
  /// period of the bounding box.
  Vec3 position(std::uint32_t i) const { return position(spheres_[i]); }
  Vec3 position(const Sphere& s) const {
    return {origin_.x + static_cast<double>(s.x) * unit_.x,
            origin_.y + static_cast<double>(s.y) * unit_.y,
            origin_.z + static_cast<double>(s.z) * unit_.z};
  }
  /// Step 3: shifts sphere s, if its outer sphere crosses a wall, into the interior along the
  /// wall's inward normal (paper section 4.1).
  void apply_walls(Sphere& s) const {
    const Vec3 p = position(s);
    const Vec3 q = container_->push_inside(p, s.f * outer_);
    if (q.x == p.x && q.y == p.y && q.z == p.z) return;
    const Vec3 shift = q - p;
    s.x += static_cast<std::uint64_t>(round_units(shift.x * inverse_unit_.x));
    s.y += static_cast<std::uint64_t>(round_units(shift.y * inverse_unit_.y));
    s.z += static_cast<std::uint64_t>(round_units(shift.z * inverse_unit_.z));
  }
  /// Step 3 for sphere i, which has just been displaced by `moved` (engine units): apply_walls,
  /// skipped while the sphere is provably clear of every wall. wall_slack_[i] is a lower bound
  /// on signed_distance - f_I r~_out - wall_margin_ at the last check, less the distances moved
  /// since: the signed distance changes by at most the distance moved and r~_out never grows, so
  /// a positive slack means push_inside would return the centre unchanged (the trajectory is
  /// the same either way).
  void apply_walls_after_move(std::uint32_t i, double moved) {
    double& slack = wall_slack_[i];
    slack -= std::abs(moved) + wall_rounding_;
    Sphere& s = spheres_[i];
    const double radius = s.f * outer_;
    if (slack > 0.0) {
#ifndef NDEBUG
      const Vec3 p = position(s);
      const Vec3 q = container_->push_inside(p, radius);
      assert(q.x == p.x && q.y == p.y && q.z == p.z && "JodreyTory: wall slack is wrong");
#endif
      return;
    }
    // One query: a sphere that clears the walls (push_inside would return it unchanged) gets its
    // new slack; one that crosses is pushed and then touches a wall, so slack 0 checks it again
    // at its next move.
    const double distance = container_->signed_distance(position(s), nullptr);
    if (distance >= radius) {
      slack = distance - radius - wall_margin_;
    } else {
      apply_walls(s);
      slack = 0.0;
    }
  }
  /// Minimum-image vector from sphere a to sphere b in engine units.
  Vec3 separation(const Sphere& a, const Sphere& b) const {
    return {static_cast<double>(static_cast<std::int64_t>(b.x - a.x)) * unit_.x,
            static_cast<double>(static_cast<std::int64_t>(b.y - a.y)) * unit_.y,
            static_cast<double>(static_cast<std::int64_t>(b.z - a.z)) * unit_.z};
  }
  /// Squared minimum-image distance between spheres a and b in engine units.
  static double distance2(const Sphere& a, const Sphere& b, const Vec3& unit) {
    const double dx = static_cast<double>(static_cast<std::int64_t>(b.x - a.x)) * unit.x;
    const double dy = static_cast<double>(static_cast<std::int64_t>(b.y - a.y)) * unit.y;
    const double dz = static_cast<double>(static_cast<std::int64_t>(b.z - a.z)) * unit.z;
    return dx * dx + dy * dy + dz * dz;
  }
  /// Moves sphere s by `length` along the unit vector u.
  void displace(Sphere& s, const Vec3& u, double length) const {
    s.x += static_cast<std::uint64_t>(round_units(length * u.x * inverse_unit_.x));
    s.y += static_cast<std::uint64_t>(round_units(length * u.y * inverse_unit_.y));
    s.z += static_cast<std::uint64_t>(round_units(length * u.z * inverse_unit_.z));
  }
  /// The grid entry of sphere i's reference centre.
  ReferenceEntry reference_entry(std::uint32_t i) const {
    const Sphere& s = spheres_[i];
    return {s.ref_x, s.ref_y, s.ref_z, i};
  }
  /// Fills candidates_[0, count) with every sphere j != i whose reference centre lies within the
  /// list cutoff (f_I + f_J) r~_out + skin of sphere i's, in grid order, and returns count.
  std::uint32_t gather_neighbours_of_reference(std::uint32_t i) {
    // Everything the loop reads is held in locals, so that its stores cannot force reloads.
    const Sphere& a = spheres_[i];
    const std::uint32_t ref_x = a.ref_x, ref_y = a.ref_y, ref_z = a.ref_z;
    const double f_i = a.f;
    const double budget_i = class_drift_budget_[size_class_[i]];
    std::uint32_t kept = 0;
    for (std::size_t b = 0; b < grids_.size(); ++b) {
      // The skin of a pair is the sum of its two classes' drift budgets. The class's largest
      // cutoff rejects most candidates before their spheres are read.
      const double skin = budget_i + class_drift_budget_[b];
      const double widest = (f_i + class_size_factor_[b]) * outer_ + skin;
      std::array<std::uint32_t, 3> reach;
      for (int axis = 0; axis < 3; ++axis) {
        reach[axis] = static_cast<std::uint32_t>(
            std::max(1.0, std::ceil(widest / class_cell_width_[b][axis])));
      }
      const std::uint32_t count = gather_from_grid(grids_[b], reach, class_cell_width_[b],
                                                   ref_x, ref_y, ref_z, widest * widest, kept);
      // The exact cutoff, and i itself (in its own cell) dropped. In a class of one size the
      // widest cutoff is every candidate's, so its spheres need not be read.
      if (class_uniform_[b]) {
        if (b != size_class_[i]) {
          kept = count;
          continue;
        }
        for (std::uint32_t c = kept; c < count; ++c) {
          const std::uint32_t j = candidates_[c];
          if (j != i) candidates_[kept++] = j;
        }
        continue;
      }
      for (std::uint32_t c = kept; c < count; ++c) {
        const std::uint32_t j = candidates_[c];
        const double cut = (f_i + spheres_[j].f) * outer_ + skin;
        if (candidate_d2_[c] < cut * cut && j != i) candidates_[kept++] = j;
      }
    }
    return kept;
  }
  /// Appends to candidates_ (from `count` on) every entry of `grid` within `reach` cells of
  /// (ref_x, ref_y, ref_z) whose squared distance is below `widest2`, with that distance;
  /// returns the new count.
  std::uint32_t gather_from_grid(const ReferenceGrid& grid, std::array<std::uint32_t, 3> reach,
                                 const Vec3& cell_width, std::uint32_t ref_x, std::uint32_t ref_y,
                                 std::uint32_t ref_z, double widest2, std::uint32_t count) {
    const Vec3 unit = unit32_;
#if defined(__SSE2__)
    const __m128i ref_xxyy = _mm_setr_epi32(static_cast<int>(ref_x), static_cast<int>(ref_x),
                                            static_cast<int>(ref_y), static_cast<int>(ref_y));
    const __m128i ref_zz = _mm_set1_epi32(static_cast<int>(ref_z));
    const __m128d unit_x = _mm_set1_pd(unit.x);
    const __m128d unit_y = _mm_set1_pd(unit.y);
    const __m128d unit_z = _mm_set1_pd(unit.z);
    const __m128d widest2_v = _mm_set1_pd(widest2);
#endif
    // Blocks wider than 3^3 cells (a large sphere among small ones) are scanned as a ball.
    const bool wide = reach[0] > 1 || reach[1] > 1 || reach[2] > 1;
    const std::array<double, 3> width = {cell_width.x, cell_width.y, cell_width.z};
    grid.for_each_cell_within(ref_x, ref_y, ref_z, reach, width, wide ? widest2 : 0.0,
                              [&](const ReferenceEntry* e, const ReferenceEntry* last) {
      std::uint32_t n = count;
      const std::size_t room = n + static_cast<std::size_t>(last - e);
      if (room > candidates_.size()) {
        candidates_.resize(2 * room);
        candidate_d2_.resize(2 * room);
      }
      std::uint32_t* const items = candidates_.data();
      double* const d2s = candidate_d2_.data();
#if defined(__SSE2__)
      // Two entries at a time in SSE2 (every x86-64 has it): the same int32 differences,
      // conversions, products and sums as the scalar loop below, in the same order, so the same
      // squared distances bit for bit.
      for (; last - e >= 2; e += 2) {
        const __m128i e0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(e));
        const __m128i e1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(e + 1));
        const __m128i xy = _mm_sub_epi32(_mm_unpacklo_epi32(e0, e1), ref_xxyy);  // x0 x1 y0 y1
        const __m128i zi = _mm_unpackhi_epi32(e0, e1);                           // z0 z1 i0 i1
        const __m128d dx = _mm_mul_pd(_mm_cvtepi32_pd(xy), unit_x);
        const __m128d dy = _mm_mul_pd(_mm_cvtepi32_pd(_mm_unpackhi_epi64(xy, xy)), unit_y);
        const __m128d dz = _mm_mul_pd(_mm_cvtepi32_pd(_mm_sub_epi32(zi, ref_zz)), unit_z);
        const __m128d d2 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)),
                                      _mm_mul_pd(dz, dz));
        const auto inside =
            static_cast<std::uint32_t>(_mm_movemask_pd(_mm_cmplt_pd(d2, widest2_v)));
        items[n] = e[0].item;
        _mm_storel_pd(d2s + n, d2);
        n += inside & 1u;
        items[n] = e[1].item;
        _mm_storeh_pd(d2s + n, d2);
        n += inside >> 1;
      }
#endif
      for (; e != last; ++e) {
        const double dx = static_cast<double>(static_cast<std::int32_t>(e->x - ref_x)) * unit.x;
        const double dy = static_cast<double>(static_cast<std::int32_t>(e->y - ref_y)) * unit.y;
        const double dz = static_cast<double>(static_cast<std::int32_t>(e->z - ref_z)) * unit.z;
        const double d2 = dx * dx + dy * dy + dz * dz;
        // Branch-free: every entry is written and kept only if within the widest cutoff (a
        // branch here would be mispredicted about once in three).
        items[n] = e->item;
        d2s[n] = d2;
        n += d2 < widest2 ? 1u : 0u;
      }
      count = n;
    });
    return count;
  }
  /// Calls f(i, j) once for every pair i > j of spheres within the list cutoff of each other's
  /// reference centres (the initial build).
  template <class F>
  void for_each_candidate_pair(F&& f) {
    for (std::uint32_t i = 0; i < spheres_.size(); ++i) {
      const std::uint32_t count = gather_neighbours_of_reference(i);
      for (std::uint32_t c = 0; c < count; ++c) {
        if (candidates_[c] < i) f(i, candidates_[c]);
      }
    }
  }
  /// Squared distance of sphere a from its reference centre.
  double drift2(const Sphere& a) const {
    auto axis = [](std::uint64_t x, std::uint32_t ref, double unit) {
      return static_cast<double>(static_cast<std::int64_t>(x - (std::uint64_t{ref} << 32))) * unit;
    };
    const double dx = axis(a.x, a.ref_x, unit_.x);
    const double dy = axis(a.y, a.ref_y, unit_.y);
    const double dz = axis(a.z, a.ref_z, unit_.z);
    return dx * dx + dy * dy + dz * dz;
  }
  /// Makes the current centre of sphere a its reference centre.
  static void set_reference(Sphere& a) {
    a.ref_x = static_cast<std::uint32_t>(a.x >> 32);
    a.ref_y = static_cast<std::uint32_t>(a.y >> 32);
    a.ref_z = static_cast<std::uint32_t>(a.z >> 32);
  }
  /// The drift budget of a size class whose largest size factor is f: verlet_skin start radii
  /// times sqrt(f * mean f). Equal spheres get verlet_skin r~_out(0) (a pair skin of twice
  /// that); in a mixture, large spheres, whose rebuilds scan many small spheres, get more room
  /// and rebuild less often, small spheres less room and shorter lists (the geometric mean of
  /// the two measured best, by instruction count, for size ratios 3 and 7).
  double drift_budget(double f) const {
    return std::min(parameters_.verlet_skin * initial_outer_ * std::sqrt(f * mean_size_factor_),
                    largest_budget_);
  }
  /// Sorts the spheres into size classes and files each class in its own reference grid.
  void build_grids(const Vec3& edges);
  /// Rebuilds i's list around its current centre and mends the lists of its old and new
  /// neighbours.
  void rebuild_list(std::uint32_t i);
  /// Recomputes the nearest neighbour and key of sphere i from its whole list.
  void rescan(std::uint32_t i);
  /// Rescans a sphere that moved and, in the same pass, brings the nearest neighbours and keys
  /// of the spheres in its list up to date; `other`, the partner of the move, is left to its own
  /// pass.
  void refresh_moved(std::uint32_t moved, std::uint32_t other);
  /// Target mode, r~_out = r~*: sets the iteration budget and keeps the best state.
  void track_target_phase();
  /// Files sphere k, whose record is s, in changed_ (once per iteration).
  void mark_changed(Sphere& s, std::uint32_t k) {
    if (s.stamp != stamp_) {
      s.stamp = stamp_;
      changed_.push_back(k);
    }
  }
  /// Makes the smallest key exact: while the top sphere's key is stale (a lower bound), the
  /// sphere looks again at its whole list.
  void settle_top() {
    for (std::uint32_t t = minimum_.top(); spheres_[t].nearest & STALE; t = minimum_.top()) {
      rescan(t);
      minimum_.set(t, spheres_[t].key);
      minimum_.refresh();
    }
  }
  void next_stamp();

  std::unique_ptr<geometry::Container> container_;
  std::array<bool, 3> periodic_{};
  bool has_walls_ = false;  ///< whether any wall bounds the container (step 3 is needed)
  /// Walls only: per sphere, the clearance left before step 3 must look (see
  /// apply_walls_after_move); 0 at the start, so that the first move of each sphere checks.
  std::vector<double> wall_slack_;
  double wall_margin_ = 0.0;    ///< kept clear of rounding in the containers' distances
  double wall_rounding_ = 0.0;  ///< bound on the rounding of one displacement to whole units
  /// Checks that `restore` came from a run of this container, these diameters and parameters;
  /// throws std::invalid_argument naming the first difference.
  void check_restore(const JodreyToryCheckpoint& restore,
                     const std::vector<double>& given_diameters) const;

  std::vector<double> diameters_;
  /// Engine index -> index of the diameter as given (the Morton renumbering), for checkpoints.
  std::vector<std::uint32_t> order_;
  JodreyToryParameters parameters_;
  core::RandomEngine engine_;

  Vec3 origin_;        ///< container-frame coordinates of position 0 along each axis
  Vec3 unit_;          ///< engine length of one position unit along each axis (L or 4 L) / 2^64
  Vec3 inverse_unit_;  ///< 1 / unit_
  Vec3 unit32_;        ///< engine length of one reference unit, (L or 4 L) / 2^32
  std::vector<Sphere> spheres_;
  /// Spheres filed by reference centre, one grid per size class (DESIGN.md section 4: a small
  /// sphere never scans the many small spheres of a cell sized for the large ones).
  std::vector<ReferenceGrid> grids_;
  std::vector<double> class_size_factor_;  ///< largest f of each size class
  /// Whether all spheres of a size class have the same f (then its largest cutoff is exact).
  std::vector<std::uint8_t> class_uniform_;
  std::vector<Vec3> class_cell_width_;     ///< cell edges of each class's grid (engine units)
  std::vector<std::uint8_t> size_class_;   ///< size class of each sphere
  VerletLists lists_;     ///< symmetric: j in list(i) <=> i in list(j)
  BlockMinimum minimum_;  ///< the smallest key: its sphere is one of the worst pair

  // Bookkeeping kept between iterations so that the loop never allocates.
  std::uint32_t stamp_ = 0;  ///< Sphere::stamp of the spheres in changed_ this iteration
  std::vector<std::uint32_t> changed_;
  std::uint32_t list_tag_ = 0;  ///< Sphere::mark of the old neighbours in the current rebuild
  /// Output of gather_neighbours_of_reference: candidate spheres and their squared distances.
  std::vector<std::uint32_t> candidates_;
  std::vector<double> candidate_d2_;

  double volume_factor_ = 0.0;     ///< phi_n = volume_factor_ * r_out^3
  double initial_outer_ = 0.0;     ///< r~_out(0)
  double tau_ = 1.0;               ///< r~_out / r~_out(0) of Eq. 1
  double base_step_ = 0.0;         ///< delta / N of Eq. 1
  int contraction_exponent_ = 0;   ///< j of Eq. 1 for the current decade of the gap
  double contraction_step_ = 0.0;  ///< (1/2)^j delta / N
  double decade_upper_ = -1.0;     ///< j holds while decade_lower_ < gap <= decade_upper_
  double decade_lower_ = 0.0;
  double outer_ = 0.0;  ///< r~_out
  double target_ = 0.0;  ///< target mode: r~* that gives phi*; 0 otherwise
  double minimum_tau_ = 0.0;  ///< r~* / r~_out(0): Eq. 1 never contracts below it
  std::uint64_t budget_end_ = std::numeric_limits<std::uint64_t>::max();  ///< target mode
  /// Target mode once r~_out = r~*: the densest overlap-free state seen, r~_in and centres.
  double best_inner_ = 0.0;
  std::uint64_t best_iteration_ = 0;
  std::vector<std::array<std::uint64_t, 3>> best_centres_;
  /// Per size class: how far a sphere may drift from its reference centre before its list is
  /// rebuilt (and its square); a pair's list cutoff is its contact distance plus the two
  /// budgets, so no pair can come within contact unseen.
  std::vector<double> class_drift_budget_;
  double mean_size_factor_ = 1.0;  ///< mean f over the spheres
  double largest_budget_ = INFINITE;  ///< periodic axes: the cap that keeps images unique
  std::vector<double> class_drift_budget2_;
  double initial_nominal_ = 1.0;
  std::uint64_t iterations_ = 0;
  bool released_ = false;  ///< finish() has run: the lists and grids are gone
};

JodreyToryState::JodreyToryState(const geometry::Container& container,
                                 std::vector<double> diameters,
                                 const JodreyToryParameters& parameters,
                                 std::vector<Vec3> start_centres, double outer_radius_scale,
                                 const JodreyToryCheckpoint* restore)
    : diameters_(std::move(diameters)),
      parameters_(parameters),
      engine_(core::make_random_engine(parameters.seed)),
      lists_(0, 1) {
  parameters_.validate();
  container_ = container.clone();
  periodic_ = container_->periodic_axes();
  has_walls_ = !(periodic_[0] && periodic_[1] && periodic_[2]);
  psd::validate_diameters(diameters_, "JodreyTory");
  const std::size_t n = diameters_.size();
  if (n < 2) throw std::invalid_argument("JodreyTory: at least 2 spheres are needed (got 1)");
  // Sphere indices leave the top bit of Sphere::nearest free for STALE, and NONE unused.
  if (n >= NONE) {
    throw std::invalid_argument(fmt::format("JodreyTory: at most {} spheres (got {})", NONE - 1, n));
  }
  if (!start_centres.empty() && start_centres.size() != n) {
    throw std::invalid_argument(
        fmt::format("JodreyTory: {} start centres for {} spheres", start_centres.size(), n));
  }

  const double d_max = *std::max_element(diameters_.begin(), diameters_.end());
  const core::Aabb bounds = container_->bounding_box();
  const Vec3 edges = bounds.extent();
  const double volume = container_->volume();
  const double inradius = container_->inradius();
  // A fixed container must hold the largest spheres at their requested size.
  if (!container_->scales_with_packing() && 0.5 * d_max > inradius) {
    throw std::invalid_argument(fmt::format(
        "JodreyTory: spheres of diameter {:g} cannot fit in the {} (the largest sphere that fits "
        "has diameter {:g})",
        d_max, container_->shape(), 2.0 * inradius));
  }
  for (int a = 0; a < 3; ++a) {
    const double range = periodic_[a] ? edges[a] : WALLED_RANGE * edges[a];
    origin_[a] = bounds.lower[a] - (periodic_[a] ? 0.0 : WALLED_FIRST * edges[a]);
    unit_[a] = range * INVERSE_TWO_64;
    inverse_unit_[a] = TWO_64 / range;
    unit32_[a] = range * (1.0 / 4294967296.0);
  }

  double sum_f3 = 0.0;
  double sum_f = 0.0;
  for (const double d : diameters_) {
    const double f = d / d_max;
    sum_f3 += f * f * f;
    sum_f += f;
  }
  volume_factor_ = 4.0 / 3.0 * std::numbers::pi * sum_f3 / volume;
  // r~_out(0) gives phi_n = 1 unless the caller fixes it or the container is too thin for it.
  initial_outer_ = outer_radius_scale > 0.0 ? outer_radius_scale : std::cbrt(1.0 / volume_factor_);
  initial_nominal_ = 1.0;  // by definition, not rounding
  if (outer_radius_scale > 0.0 || initial_outer_ > inradius * (1.0 - START_CLEARANCE_MARGIN)) {
    initial_outer_ = std::min(initial_outer_, inradius * (1.0 - START_CLEARANCE_MARGIN));
    initial_nominal_ = volume_factor_ * initial_outer_ * initial_outer_ * initial_outer_;
  }
  outer_ = initial_outer_;
  base_step_ = parameters_.contraction_rate / static_cast<double>(n);
  if (parameters_.target_packing_fraction > 0.0) {
    target_ = std::cbrt(parameters_.target_packing_fraction / volume_factor_);
    if (target_ > initial_outer_) {
      throw std::invalid_argument(fmt::format(
          "jodrey_tory.target_packing_fraction {} is above the start packing fraction {:.6g}, "
          "the largest this container allows",
          parameters_.target_packing_fraction, initial_nominal_));
    }
    minimum_tau_ = target_ / initial_outer_;
  }

  // The minimum image must be unique for every pair in reach.
  // Largest pair cutoff: two spheres of f = 1 and their drift budgets (see build_grids).
  // The largest pair cutoff (two spheres of f = 1 with the smallest drift budget that works,
  // that of the mean size) must stay below half of every period; larger budgets are capped to
  // fit.
  mean_size_factor_ = sum_f / static_cast<double>(n);
  const double least_budget = parameters_.verlet_skin * initial_outer_ * mean_size_factor_;
  const double reach = 2.0 * (initial_outer_ + least_budget);
  for (int a = 0; a < 3; ++a) {
    if (periodic_[a]) {
      largest_budget_ = std::min(largest_budget_, 0.5 * (0.5 * edges[a] - 2.0 * initial_outer_));
    }
    if (periodic_[a] && reach >= 0.5 * edges[a]) {
      throw std::invalid_argument(fmt::format(
          "JodreyTory: too few spheres for a periodic {} axis: the largest spheres' contact range "
          "is {:.3f} of its edge at the start and must stay below 0.5 (got N = {}; use more "
          "spheres)",
          "xyz"[a], reach / edges[a], n));
    }
  }

  if (restore != nullptr) check_restore(*restore, diameters_);

  // Start positions: uniform in the container, clear of the walls by the outer radius, then
  // renumbered along a Morton curve so that spheres near in space are near in memory. A restore
  // takes the checkpoint's numbering and positions instead.
  std::vector<Vec3> centres = std::move(start_centres);
  const bool renumber = centres.empty() && restore == nullptr;
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0u);
  if (restore != nullptr) {
    order_ = restore->order;
    std::vector<double> restored_diameters(n);
    for (std::size_t k = 0; k < n; ++k) restored_diameters[k] = diameters_[order_[k]];
    diameters_.swap(restored_diameters);
  }
  if (renumber) {
    centres.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      centres.push_back(container_->sample_interior(engine_, diameters_[i] / d_max * initial_outer_));
    }
    std::vector<std::uint32_t> order(n);
    std::vector<std::uint32_t> code(n);
    for (std::size_t i = 0; i < n; ++i) {
      auto cell = [&](int a) {
        const double t = (centres[i][a] - bounds.lower[a]) / edges[a];
        return static_cast<std::uint32_t>(std::clamp(std::floor(t * 1024.0), 0.0, 1023.0));
      };
      code[i] = morton_code(cell(0), cell(1), cell(2));
    }
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return code[a] != code[b] ? code[a] < code[b] : a < b;
    });
    std::vector<Vec3> sorted_centres(n);
    std::vector<double> sorted_diameters(n);
    for (std::size_t k = 0; k < n; ++k) {
      sorted_centres[k] = centres[order[k]];
      sorted_diameters[k] = diameters_[order[k]];
    }
    centres.swap(sorted_centres);
    diameters_.swap(sorted_diameters);
    order_ = std::move(order);
  }

  spheres_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto units = [&](int a) {
      double t = (centres[i][a] - origin_[a]) * inverse_unit_[a];
      if (periodic_[a]) t -= TWO_64 * std::floor(t * INVERSE_TWO_64);
      return static_cast<std::uint64_t>(std::clamp(t, 0.0, 0x1.fffffffffffffp63));
    };
    Sphere& sphere = spheres_[i];
    if (restore != nullptr) {
      sphere.x = restore->positions[i][0];
      sphere.y = restore->positions[i][1];
      sphere.z = restore->positions[i][2];
    } else {
      sphere.x = units(0);
      sphere.y = units(1);
      sphere.z = units(2);
    }
    sphere.f = diameters_[i] / d_max;
    sphere.key = INFINITE;
    sphere.nearest = NONE;
    sphere.stamp = 0;
    sphere.mark = 0;
    // Given start centres may lie too near a wall (a restored state is inside already).
    if (has_walls_ && restore == nullptr) apply_walls(sphere);
    set_reference(sphere);
  }
  centres = {};  // the spheres hold the centres now; keep the peak memory down
  if (has_walls_) {
    wall_slack_.assign(n, 0.0);
    // Far above the rounding of any container's distances, far below any physical scale.
    wall_margin_ = 1e-6 * core::norm(edges);
    // Rounding a displacement to whole units moves it by at most half a unit per axis.
    wall_rounding_ = unit_.x + unit_.y + unit_.z;
  }
  build_grids(edges);
  // The lists are built in two passes, counting first, so that each gets room for its
  // neighbours at the start and an eighth more (most lists shrink as r~_out does; the few that
  // grow move to new room).
  std::vector<std::uint32_t> capacities(n, 0);
  for_each_candidate_pair([&](std::uint32_t i, std::uint32_t j) {
    ++capacities[i];
    ++capacities[j];
  });
  for (std::uint32_t& c : capacities) c += c / 8 + 2;
  lists_ = VerletLists(capacities);
  capacities = {};
  for_each_candidate_pair([&](std::uint32_t i, std::uint32_t j) {
    lists_.append(i, j);
    lists_.append(j, i);
  });

  std::vector<double> keys(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    rescan(i);
    keys[i] = spheres_[i].key;
  }
  minimum_ = BlockMinimum(std::move(keys));
  if (restore != nullptr) {
    // The state between iterations; the lists, grids and keys above follow from the positions
    // (the trajectory never depends on them), the wall slack starts at 0 (it checks sooner).
    __extension__ using Wide = unsigned __int128;
    engine_ = core::make_random_engine(parameters_.seed);
    engine_.advance(static_cast<Wide>(restore->random_draws[1]) << 64 | restore->random_draws[0]);
    iterations_ = restore->iterations;
    outer_ = restore->outer_radius_scale;
    tau_ = restore->tau;
    contraction_exponent_ = restore->contraction_exponent;
    contraction_step_ = restore->contraction_step;
    decade_upper_ = restore->decade_upper;
    decade_lower_ = restore->decade_lower;
    if (target_ > 0.0) {
      budget_end_ = restore->budget_end;
      best_inner_ = restore->best_inner;
      best_iteration_ = restore->best_iteration;
      best_centres_ = restore->best_positions;
    }
  }
  changed_.reserve(256);
  candidates_.resize(512);
  candidate_d2_.resize(512);
}

void JodreyToryState::build_grids(const Vec3& edges) {
  // Size classes (grid::size_class: a class spans at most a factor 2 in f), numbered from the
  // largest spheres on; classes without spheres are left out.
  constexpr int CLASSES = grid::MAX_SIZE_CLASS + 1;
  const std::size_t n = spheres_.size();
  std::array<double, CLASSES> largest{};
  std::array<double, CLASSES> smallest;
  smallest.fill(INFINITE);
  std::array<std::size_t, CLASSES> members{};
  size_class_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double f = spheres_[i].f;
    const int c = grid::size_class(f, 1.0);
    size_class_[i] = static_cast<std::uint8_t>(c);
    largest[c] = std::max(largest[c], f);
    smallest[c] = std::min(smallest[c], f);
    ++members[c];
  }
  std::array<std::uint8_t, CLASSES> compact{};
  class_size_factor_.clear();
  class_uniform_.clear();
  std::vector<std::size_t> class_members;
  for (int c = 0; c < CLASSES; ++c) {
    if (members[c] == 0) continue;
    compact[c] = static_cast<std::uint8_t>(class_size_factor_.size());
    class_size_factor_.push_back(largest[c]);
    class_uniform_.push_back(smallest[c] == largest[c]);
    class_members.push_back(members[c]);
  }
  for (std::uint8_t& c : size_class_) c = compact[c];

  // Each class's cells are at least its own pairs' reach wide, so that the 27 cells around a
  // sphere of the class hold all its candidates of the class; other classes' candidates are
  // found within as many cells as their cutoff needs. The number of cells is kept below twice
  // the class's spheres (and 2^24), so that sparse classes do not cost memory.
  // Drift budgets (see drift_budget).
  class_drift_budget_.clear();
  class_drift_budget2_.clear();
  for (const double f : class_size_factor_) {
    const double budget = drift_budget(f);
    class_drift_budget_.push_back(budget);
    class_drift_budget2_.push_back(budget * budget);
  }
  grids_.clear();
  class_cell_width_.clear();
  for (std::size_t b = 0; b < class_size_factor_.size(); ++b) {
    const double reach = 2.0 * (class_size_factor_[b] * initial_outer_ + class_drift_budget_[b]);
    std::array<std::uint32_t, 3> cells;
    for (int a = 0; a < 3; ++a) {
      cells[a] = static_cast<std::uint32_t>(std::clamp(std::floor(edges[a] / reach), 1.0, 1024.0));
    }
    const std::uint64_t limit =
        std::min<std::uint64_t>(std::uint64_t{1} << 24, std::max<std::uint64_t>(27, 2 * class_members[b]));
    while (std::uint64_t{cells[0]} * cells[1] * cells[2] > limit) {
      // Coarsen the axis with the most cells.
      std::uint32_t& c = *std::max_element(cells.begin(), cells.end());
      c = std::max(1u, c - std::max(1u, c / 8));
    }
    std::vector<ReferenceEntry> entries;
    entries.reserve(class_members[b]);
    for (std::uint32_t i = 0; i < n; ++i) {
      if (size_class_[i] == b) entries.push_back(reference_entry(i));
    }
    grids_.emplace_back(cells, entries, periodic_);
    class_cell_width_.push_back({edges.x / cells[0], edges.y / cells[1], edges.z / cells[2]});
  }
}

void JodreyToryState::rebuild_list(std::uint32_t i) {
  Sphere* spheres = spheres_.data();
  if (++list_tag_ == 0xffffffffu) {
    for (Sphere& sphere : spheres_) sphere.mark = 0;
    list_tag_ = 1;
  }
  const std::uint32_t old_tag = list_tag_;
  for (const std::uint32_t* k = lists_.begin(i); k != lists_.end(i); ++k) {
    spheres[*k].mark = old_tag;
  }
  ReferenceGrid& grid = grids_[size_class_[i]];
  const std::uint32_t old_cell = grid.cell_of(reference_entry(i));
  set_reference(spheres[i]);
  grid.move(old_cell, reference_entry(i));

  // New neighbours join both lists; old ones found again are only unmarked.
  const std::uint32_t count = gather_neighbours_of_reference(i);
  for (std::uint32_t c = 0; c < count; ++c) {
    const std::uint32_t j = candidates_[c];
    Sphere& b = spheres[j];
    if (b.mark == old_tag) {
      b.mark = 0;
    } else {
      lists_.append(j, i);
    }
  }
  // Old neighbours not found again leave; those whose nearest was i must look again.
  for (const std::uint32_t* w = lists_.begin(i); w != lists_.end(i); ++w) {
    const std::uint32_t k = *w;
    if (spheres[k].mark == old_tag) {
      lists_.remove(k, i);
      // Its key, the distance to i, stays a lower bound of the rest (see Sphere::nearest).
      if (spheres[k].nearest == i) spheres[k].nearest = i | STALE;
    }
  }
  lists_.assign(i, candidates_.data(), count);
}

void JodreyToryState::rescan(std::uint32_t i) {
  // Hot loop: everything it reads is held in locals, so stores elsewhere cannot force reloads.
  // It compares d^2 < best (f_I + f_J)^2 rather than dividing for every entry.
  Sphere* spheres = spheres_.data();
  const Sphere a = spheres[i];
  const Vec3 unit = unit_;
  double best = INFINITE;
  std::uint32_t best_j = NONE;
  for (const std::uint32_t *k = lists_.begin(i), *end = lists_.end(i); k != end; ++k) {
    const Sphere& b = spheres[*k];
    const double d2 = distance2(a, b, unit);
    const double fs2 = (a.f + b.f) * (a.f + b.f);
    if (d2 < best * fs2) {
      best = d2 / fs2;
      best_j = *k;
    }
  }
  spheres[i].nearest = best_j;
  spheres[i].key = best;
}

void JodreyToryState::refresh_moved(std::uint32_t moved, std::uint32_t other) {
  Sphere* spheres = spheres_.data();
  const Sphere a = spheres[moved];
  const Vec3 unit = unit_;
  double best = INFINITE;
  std::uint32_t best_j = NONE;
  for (const std::uint32_t *e = lists_.begin(moved), *end = lists_.end(moved); e != end; ++e) {
    const std::uint32_t k = *e;
    Sphere& b = spheres[k];
    const double d2 = distance2(a, b, unit);
    const double fs2 = (a.f + b.f) * (a.f + b.f);
    if (d2 < best * fs2) {
      best = d2 / fs2;
      best_j = k;
    }
    if (k == other) continue;
    const double limit = b.key * fs2;
    if (b.nearest == moved) {
      if (d2 > limit) {
        // It moved away from k: another neighbour may now be nearest. k's key stays, a lower
        // bound now; k looks again only if it reaches the top (see Sphere::nearest).
        b.nearest = moved | STALE;
        continue;
      }
    } else if (d2 < limit) {
      b.nearest = moved;
    } else {
      continue;
    }
    b.key = d2 / fs2;
    mark_changed(b, k);
  }
  spheres[moved].nearest = best_j;
  spheres[moved].key = best;
  mark_changed(spheres[moved], moved);
}

void JodreyToryState::next_stamp() {
  if (stamp_ == 0xffffffffu) {
    for (Sphere& sphere : spheres_) sphere.stamp = 0;
    stamp_ = 0;
  }
  ++stamp_;
  changed_.clear();
}

bool JodreyToryState::step() {
  if (released_ || finished()) return false;
  next_stamp();

  // 1. The worst overlap (Eq. 2): the sphere on top of the heap and its nearest neighbour,
  //    oriented from the lower index so that the move does not depend on which of the pair's
  //    two equal keys the heap holds on top.
  std::uint32_t i = minimum_.top();
  std::uint32_t j = spheres_[i].nearest;
  if (j < i) std::swap(i, j);
  Sphere& a = spheres_[i];
  Sphere& b = spheres_[j];
  Vec3 u = separation(a, b);
  const double distance = core::norm(u);
  if (distance > 0.0) {
    u *= 1.0 / distance;
  } else {
    // Coincident centres: any direction separates them; draw one from the run's engine.
    const double cos_theta = 2.0 * core::uniform01(engine_) - 1.0;
    const double phi = 2.0 * std::numbers::pi * core::uniform01(engine_);
    const double sin_theta = std::sqrt(1.0 - cos_theta * cos_theta);
    u = {sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta};
  }

  // 2. Remove the overlap omega = (f_I + f_J) r~_out - delta(I,J), split by Eq. 3.
  const double omega = (a.f + b.f) * outer_ - distance;
  const int n = parameters_.move_exponent;
  const double weight_i = power(a.f, n);
  const double weight_j = power(b.f, n);
  const double move_i = omega * weight_j / (weight_i + weight_j);
  const double move_j = omega - move_i;
  displace(a, u, -move_i);
  displace(b, u, move_j);
  // 3. Walls: a moved sphere crossing one is shifted back inside along the inward normal.
  if (has_walls_) {
    apply_walls_after_move(i, move_i);
    apply_walls_after_move(j, move_j);
  }

  // 4. r~_in incrementally: only the moved spheres and their neighbours change.
  if (drift2(a) > class_drift_budget2_[size_class_[i]]) rebuild_list(i);
  if (drift2(b) > class_drift_budget2_[size_class_[j]]) rebuild_list(j);
  refresh_moved(i, j);
  refresh_moved(j, i);
  for (const std::uint32_t k : changed_) minimum_.set(k, spheres_[k].key);
  minimum_.refresh();
  settle_top();
  ++iterations_;
#ifndef NDEBUG
  debug_self_check();
#endif

  // 5. Contract the outer radius (Eq. 1): tau <- tau - (1/2)^j delta / N,
  //    j = floor(-log10(phi_n - phi_t)), clamped at 0.
  const double gap = nominal() - true_fraction();
  if (gap > 0.0) {
    // j changes only when the gap crosses a power of ten, so it is kept and log10 is evaluated
    // only near a crossing (the margin keeps j exactly floor(-log10(gap)) despite rounding).
    if (!(gap < decade_upper_ * (1.0 - 1e-12) && gap > decade_lower_ * (1.0 + 1e-12))) {
      const double j_exponent = std::min(std::max(0.0, std::floor(-std::log10(gap))), 1000.0);
      contraction_exponent_ = static_cast<int>(j_exponent);
      contraction_step_ = std::ldexp(base_step_, -contraction_exponent_);
      decade_upper_ = contraction_exponent_ == 0 ? INFINITE : std::pow(10.0, -j_exponent);
      decade_lower_ = std::pow(10.0, -j_exponent - 1.0);
    }
    // Target mode: never below r~* (tau = minimum_tau_ gives r~_out = r~* exactly).
    tau_ = std::max(tau_ - contraction_step_, minimum_tau_);
    outer_ = tau_ == minimum_tau_ ? target_ : tau_ * initial_outer_;
  }
  if (target_ > 0.0 && outer_ == target_) track_target_phase();
  // 6. Finished once r~_out <= r~_in.
  return !finished();
}

void JodreyToryState::track_target_phase() {
  // Once r~_out has reached r~*, the run may go on only so long: phi* beyond what the rate can
  // reach leaves overlaps that never clear, and that must end, with the best state kept.
  if (budget_end_ == std::numeric_limits<std::uint64_t>::max()) {
    const std::uint64_t n = spheres_.size();
    budget_end_ = iterations_ + std::max(TARGET_BUDGET_FACTOR * iterations_,
                                         TARGET_BUDGET_PER_SPHERE * n);
  }
  // The centres are copied when r~_in has grown, at most once every N/8 iterations, so that
  // keeping the best costs O(1) per iteration.
  const double r = inner();
  const bool better = best_centres_.empty() || r > best_inner_ * (1.0 + 1e-9);
  if (better && (best_centres_.empty() || iterations_ >= best_iteration_ + spheres_.size() / 8)) {
    best_centres_.resize(spheres_.size());
    for (std::size_t i = 0; i < spheres_.size(); ++i) {
      best_centres_[i] = {spheres_[i].x, spheres_[i].y, spheres_[i].z};
    }
    best_inner_ = r;
    best_iteration_ = iterations_;
  }
}

void JodreyToryState::check_restore(const JodreyToryCheckpoint& restore,
                                    const std::vector<double>& given_diameters) const {
  auto differs = [](const std::string& what, const auto& then, const auto& now) {
    return std::invalid_argument(fmt::format(
        "checkpoint: {} was {} in the run that wrote it and is {} now; resume with the same "
        "configuration",
        what, then, now));
  };
  const JodreyToryParameters& p = restore.parameters;
  // verlet_skin changes the speed, never the trajectory: it may differ.
  if (p.seed != parameters_.seed) throw differs("jodrey_tory.seed", p.seed, parameters_.seed);
  if (p.contraction_rate != parameters_.contraction_rate) {
    throw differs("jodrey_tory.contraction_rate", p.contraction_rate, parameters_.contraction_rate);
  }
  if (p.move_exponent != parameters_.move_exponent) {
    throw differs("jodrey_tory.move_exponent", p.move_exponent, parameters_.move_exponent);
  }
  if (p.target_packing_fraction != parameters_.target_packing_fraction) {
    throw differs("jodrey_tory.target_packing_fraction", p.target_packing_fraction,
                  parameters_.target_packing_fraction);
  }
  if (restore.container_shape != container_->shape()) {
    throw differs("container.shape", restore.container_shape, container_->shape());
  }
  const core::Aabb bounds = container_->bounding_box();
  const auto same_vec = [](const Vec3& a, const Vec3& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  };
  if (!same_vec(restore.container_bounds.lower, bounds.lower) ||
      !same_vec(restore.container_bounds.upper, bounds.upper) ||
      restore.container_volume != container_->volume()) {
    throw differs("the container's size", fmt::format("volume {:.17g}", restore.container_volume),
                  fmt::format("volume {:.17g}", container_->volume()));
  }
  const std::size_t n = given_diameters.size();
  if (restore.diameters.size() != n) throw differs("the number of spheres", restore.diameters.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    if (restore.diameters[i] != given_diameters[i]) {
      throw differs(fmt::format("the diameter of sphere {}", i + 1), restore.diameters[i],
                    given_diameters[i]);
    }
  }
  if (restore.order.size() != n || restore.positions.size() != n ||
      (!restore.best_positions.empty() && restore.best_positions.size() != n)) {
    throw std::invalid_argument(fmt::format(
        "checkpoint: {} spheres, but {} numbers, {} positions and {} best positions",
        n, restore.order.size(), restore.positions.size(), restore.best_positions.size()));
  }
  std::vector<bool> seen(n, false);
  for (const std::uint32_t k : restore.order) {
    if (k >= n || seen[k]) {
      throw std::invalid_argument(
          fmt::format("checkpoint: the sphere numbering is not a permutation (index {})", k));
    }
    seen[k] = true;
  }
  if (!(restore.outer_radius_scale > 0.0) || !std::isfinite(restore.outer_radius_scale) ||
      !(restore.tau > 0.0) || !(restore.tau <= 1.0) || restore.contraction_exponent < 0 ||
      restore.contraction_exponent > 1000) {
    throw std::invalid_argument(fmt::format(
        "checkpoint: the contraction state is invalid (r_out {}, tau {}, j {})",
        restore.outer_radius_scale, restore.tau, restore.contraction_exponent));
  }
}

JodreyToryCheckpoint JodreyToryState::checkpoint() const {
  if (released_) throw std::logic_error("JodreyTory::checkpoint: the run has been finished");
  JodreyToryCheckpoint c;
  c.parameters = parameters_;
  c.container_shape = container_->shape();
  c.container_bounds = container_->bounding_box();
  c.container_volume = container_->volume();
  const std::size_t n = spheres_.size();
  c.diameters.resize(n);
  for (std::size_t k = 0; k < n; ++k) c.diameters[order_[k]] = diameters_[k];
  c.order = order_;
  c.positions.resize(n);
  for (std::size_t k = 0; k < n; ++k) c.positions[k] = {spheres_[k].x, spheres_[k].y, spheres_[k].z};
  c.iterations = iterations_;
  c.outer_radius_scale = outer_;
  c.tau = tau_;
  c.contraction_exponent = contraction_exponent_;
  c.contraction_step = contraction_step_;
  c.decade_upper = decade_upper_;
  c.decade_lower = decade_lower_;
  c.budget_end = budget_end_;
  c.best_inner = best_inner_;
  c.best_iteration = best_iteration_;
  c.best_positions = best_centres_;
  __extension__ using Wide = unsigned __int128;
  const Wide draws = engine_ - core::make_random_engine(parameters_.seed);
  c.random_draws = {static_cast<std::uint64_t>(draws), static_cast<std::uint64_t>(draws >> 64)};
  return c;
}

void JodreyToryState::debug_self_check() const {
  // O(N^2) per check, so checked every max(1, N^2 / 2^20) iterations.
  const std::uint64_t n = spheres_.size();
  const std::uint64_t interval = std::max<std::uint64_t>(1, n * n >> 20);
  if (iterations_ % interval != 0 || outer_ <= inner()) return;
  [[maybe_unused]] const double tracked = inner();
  [[maybe_unused]] const double brute = brute_force_inner();
  assert(std::abs(tracked - brute) <= 1e-12 * brute &&
         "JodreyTory: the tracked minimum of Eq. 2 differs from the brute-force minimum");
  // Every key against its list: exact unless stale, and a stale key a lower bound.
  for (std::uint32_t i = 0; i < n; ++i) {
    const Sphere& a = spheres_[i];
    double exact = INFINITE;
    for (const std::uint32_t* k = lists_.begin(i); k != lists_.end(i); ++k) {
      const double fs = a.f + spheres_[*k].f;
      exact = std::min(exact, distance2(a, spheres_[*k], unit_) / (fs * fs));
    }
    [[maybe_unused]] const bool stale = (a.nearest & STALE) != 0;
    assert((a.key == exact || (stale ? a.key <= exact * (1.0 + 1e-12)
                                     : std::abs(a.key - exact) <= 1e-12 * exact)) &&
           "JodreyTory: a key is neither exact nor a stale lower bound");
    assert(minimum_.key(i) == a.key && "JodreyTory: the block minima hold another key");
  }
}

double JodreyToryState::brute_force_inner() const {
  // Independent of the position units: centres in the container frame, minimum image along the
  // periodic axes by rounding.
  const Vec3 edges = container_->bounding_box().extent();
  double best = INFINITE;
  const std::size_t n = spheres_.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      Vec3 d = position(static_cast<std::uint32_t>(j)) - position(static_cast<std::uint32_t>(i));
      for (int a = 0; a < 3; ++a) {
        if (periodic_[a]) d[a] -= edges[a] * std::nearbyint(d[a] / edges[a]);
      }
      best = std::min(best, core::norm(d) / (spheres_[i].f + spheres_[j].f));
    }
  }
  return best;
}

Packing JodreyToryState::finish() {
  if (released_) throw std::logic_error("JodreyTory::finish: the run has been finished already");
  const bool stopped = !finished();
  const bool target_reached = target_ > 0.0 && target_ <= inner() * (1.0 + STOP_TOLERANCE);
  const bool not_reached = target_ > 0.0 && !target_reached && !stopped;
  double search_scale = std::isfinite(inner()) ? inner() : outer_;
  if (not_reached && !best_centres_.empty() && best_inner_ > inner()) {
    for (std::size_t i = 0; i < spheres_.size(); ++i) {
      spheres_[i].x = best_centres_[i][0];
      spheres_[i].y = best_centres_[i][1];
      spheres_[i].z = best_centres_[i][2];
    }
    search_scale = outer_;  // r~* exceeds r~_in of every state of the run
  }
  best_centres_ = {};
  lists_ = VerletLists(0, 1);
  grids_ = {};
  released_ = true;
  const std::size_t n = spheres_.size();
  const core::Aabb bounds = container_->bounding_box();
  const Vec3 edges = bounds.extent();
  std::vector<Vec3> centres(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    Vec3 c = position(i);
    for (int a = 0; a < 3; ++a) {
      // Rounding can land a periodic coordinate exactly on the upper end of its period.
      if (periodic_[a] && c[a] >= bounds.upper[a]) c[a] = bounds.lower[a];
    }
    centres[i] = c;
  }

  // The tracked minimum is exact for pairs closer than r~_out; other pairs are not tracked, and
  // at the end the last contraction step can leave r~_in above r~_out. So take the final r~_in
  // as the minimum of Eq. 2 over all pairs closer than (f_I + f_J) times the search scale,
  // measured on the centres as they will be written.
  double final_inner = search_scale;
  {
    std::vector<double> reach(n);
    for (std::size_t i = 0; i < n; ++i) reach[i] = spheres_[i].f * search_scale;
    grid::for_each_contact_pair(centres, reach, bounds, periodic_,
                                [&](std::uint32_t i, std::uint32_t j, double d) {
                                  final_inner =
                                      std::min(final_inner, d / (spheres_[i].f + spheres_[j].f));
                                });
  }
  // Target reached: the radius scale is r~* exactly, so that phi = phi* (no pair is closer than
  // r~* (f_I + f_J) by more than the stopping tolerance).
  const double radius_scale = target_reached ? target_ : final_inner;

  Packing packing;
  const double d_max = *std::max_element(diameters_.begin(), diameters_.end());
  // A periodic box takes the size that gives the spheres their requested diameters; a fixed
  // container keeps its size, and the diameters scale instead.
  const bool scale_free = container_->scales_with_packing();
  packing.length_scale = scale_free ? d_max / (2.0 * radius_scale) : 1.0;
  packing.diameter_scale = scale_free ? 1.0 : 2.0 * radius_scale / d_max;
  packing.centres.resize(n);
  packing.radii.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    packing.centres[i] = centres[i] * packing.length_scale;
    packing.radii[i] = 0.5 * diameters_[i] * packing.diameter_scale;
  }
  const auto physical = container_->scaled(packing.length_scale);
  packing.box_edges = edges * packing.length_scale;
  packing.container_volume = physical->volume();
  double sphere_volume = 0.0;
  for (double r : packing.radii) sphere_volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  packing.packing_fraction = sphere_volume / packing.container_volume;
  packing.status = stopped          ? PackingStatus::stopped
                   : target_reached ? PackingStatus::target_reached
                   : not_reached    ? PackingStatus::not_reached
                                    : PackingStatus::converged;
  packing.target_packing_fraction = parameters_.target_packing_fraction;
  packing.iterations = iterations_;
  packing.initial_nominal_packing_fraction = initial_nominal_;
  packing.inner_radius_scale = final_inner;
  packing.outer_radius_scale = outer_;
  packing.max_relative_overlap = verify_no_overlap(packing.centres, packing.radii, *physical);
  packing.max_relative_wall_overlap = verify_inside(packing.centres, packing.radii, *physical);
  return packing;
}

JodreyTory::JodreyTory(const geometry::Container& container, std::vector<double> diameters,
                       const JodreyToryParameters& parameters)
    : state_(std::make_unique<JodreyToryState>(container, std::move(diameters), parameters,
                                               std::vector<Vec3>{}, 0.0)) {}

JodreyTory::JodreyTory(const geometry::Container& container, std::vector<double> diameters,
                       const JodreyToryParameters& parameters,
                       std::vector<core::Vec3> start_centres, double outer_radius_scale) {
  if (start_centres.empty()) {
    throw std::invalid_argument("JodreyTory: no start centres given");
  }
  state_ = std::make_unique<JodreyToryState>(container, std::move(diameters), parameters,
                                             std::move(start_centres), outer_radius_scale);
}

JodreyTory::JodreyTory(const geometry::Container& container, std::vector<double> diameters,
                       const JodreyToryParameters& parameters,
                       const JodreyToryCheckpoint& checkpoint)
    : state_(std::make_unique<JodreyToryState>(container, std::move(diameters), parameters,
                                               std::vector<Vec3>{}, 0.0, &checkpoint)) {}

JodreyTory::~JodreyTory() = default;
JodreyTory::JodreyTory(JodreyTory&&) noexcept = default;
JodreyTory& JodreyTory::operator=(JodreyTory&&) noexcept = default;

Packing JodreyTory::run(core::ProgressObserver* observer) {
  RunControl control;  // no limits, no checkpoints: until finished
  control.observer = observer;
  advance(*this, control);
  return state_->finish();
}

bool JodreyTory::step() { return state_->step(); }
bool JodreyTory::step(std::uint64_t count) {
  for (std::uint64_t k = 0; k < count; ++k) {
    if (!state_->step()) return false;
  }
  return !state_->finished();
}
Packing JodreyTory::finish() { return state_->finish(); }
JodreyToryCheckpoint JodreyTory::checkpoint() const { return state_->checkpoint(); }
bool JodreyTory::finished() const { return state_->finished(); }
std::size_t JodreyTory::size() const { return state_->size(); }
std::uint64_t JodreyTory::iterations() const { return state_->iterations(); }
double JodreyTory::outer_radius_scale() const { return state_->outer(); }
double JodreyTory::inner_radius_scale() const { return state_->inner(); }
std::pair<std::size_t, std::size_t> JodreyTory::worst_pair() const { return state_->worst_pair(); }
double JodreyTory::nominal_packing_fraction() const { return state_->nominal(); }
double JodreyTory::true_packing_fraction() const { return state_->true_fraction(); }
double JodreyTory::size_factor(std::size_t i) const { return state_->size_factor(i); }
core::Vec3 JodreyTory::centre(std::size_t i) const { return state_->centre(i); }
double JodreyTory::brute_force_inner_radius_scale() const { return state_->brute_force_inner(); }

}  // namespace pebblepack::packing
