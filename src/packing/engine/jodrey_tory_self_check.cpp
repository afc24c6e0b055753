// The Jodrey-Tory engine's own checks: r~_in by brute force over all pairs (a test and debug
// oracle), and the debug-build self-check of the incremental keys against it.

#include <algorithm>
#include <cassert>
#include <cmath>

#include "engine_state.h"

namespace pebblepack::packing {

namespace {

/// Self-check: relative difference allowed between the tracked r~_in (the square root of the
/// smallest key) and the brute-force oracle. Both divide the same squared distances, from the
/// same integer position differences, by the same (f_I + f_J)^2, so they agree to rounding.
constexpr double SELF_CHECK_INNER_TOLERANCE = 1e-12;
/// Self-check: relative difference allowed between a sphere's key and the minimum over its list
/// recomputed (both ways: a stale key may lie below that minimum, never above it by more).
constexpr double SELF_CHECK_KEY_TOLERANCE = 1e-12;

}  // namespace

double JodreyToryState::brute_force_inner() const {
  // Every pair's key d^2 / (f_I + f_J)^2 from the integer differences of the positions, each
  // converted to engine units once — the minimum image along periodic axes is the wrap-around
  // of the differences. Subtracting absolute coordinates in double precision instead loses
  // ~1e-16 of the frame's extent (walled axes span [1.5 L, 2.5 L) of it), far more than that
  // relative to the deep overlaps of small spheres early in a run.
  const Sphere* spheres = spheres_.data();
  const std::size_t n = spheres_.size();
  double best = INFINITE;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double fs2 = (spheres[i].f + spheres[j].f) * (spheres[i].f + spheres[j].f);
      best = std::min(best, PositionFrame::distance2(spheres[i], spheres[j], frame_.unit) / fs2);
    }
  }
  return std::sqrt(best);
}

void JodreyToryState::debug_self_check() const {
  // O(N^2) per check, so checked every max(1, N^2 / 2^20) iterations.
  const std::uint64_t n = spheres_.size();
  const std::uint64_t interval = std::max<std::uint64_t>(1, n * n >> 20);
  if (iterations_ % interval != 0 || schedule_.outer <= inner()) return;
  [[maybe_unused]] const double tracked = inner();
  [[maybe_unused]] const double brute = brute_force_inner();
  assert(std::abs(tracked - brute) <= SELF_CHECK_INNER_TOLERANCE * brute &&
         "JodreyTory: the tracked minimum of Eq. 2 differs from the brute-force minimum");
  // Every key against its list: exact unless stale, and a stale key a lower bound.
  for (std::uint32_t i = 0; i < n; ++i) {
    const Sphere& a = spheres_[i];
    double exact = INFINITE;
    for (const std::uint32_t* k = index_.lists.begin(i); k != index_.lists.end(i); ++k) {
      const double fs = a.f + spheres_[*k].f;
      exact = std::min(exact, PositionFrame::distance2(a, spheres_[*k], frame_.unit) / (fs * fs));
    }
    [[maybe_unused]] const bool stale = (a.nearest & STALE) != 0;
    assert((a.key == exact ||
            (stale ? a.key <= exact * (1.0 + SELF_CHECK_KEY_TOLERANCE)
                   : std::abs(a.key - exact) <= SELF_CHECK_KEY_TOLERANCE * exact)) &&
           "JodreyTory: a key is neither exact nor a stale lower bound");
    assert(keys_.minimum.key(i) == a.key && "JodreyTory: the block minima hold another key");
  }
}

}  // namespace pebblepack::packing
