#pragma once

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "pebblepack/core/progress.h"
#include "pebblepack/core/vec3.h"
#include "pebblepack/geometry/container.h"
#include "pebblepack/packing/checkpoint.h"
#include "pebblepack/packing/jodrey_tory_parameters.h"
#include "pebblepack/packing/packing.h"

namespace pebblepack::packing {

class JodreyToryState;

/// The Jodrey-Tory random close packing algorithm for polydisperse spheres (Jodrey & Tory 1985,
/// extended by Gan, Kamlah & Reimann 2010; docs/design.md §1).
///
/// A periodic box (Container::scales_with_packing) is dimensionless: it is used at the aspect
/// ratio given and the final packing is scaled so that the spheres have the requested diameters.
/// Any other container keeps its size, walls and periodic axes; the spheres keep their size
/// ratios, and their final size follows from the run (Packing::diameter_scale) — or, in target
/// mode, comes out as requested when phi* is what the requested sizes give.
class JodreyTory {
 public:
  /// Typical memory the engine holds per sphere (bytes), for estimates before a run.
  static constexpr std::size_t BYTES_PER_SPHERE = 400;

  /// Sets up a run: `diameters` are the requested physical diameters (their ratios are the size
  /// factors f_I = d_I / d_max), start positions are drawn uniformly from `container` with the
  /// seed of `parameters`.
  JodreyTory(const geometry::Container& container, std::vector<double> diameters,
             const JodreyToryParameters& parameters);
  /// Sets up a run from given start centres (the container's frame, inside it), for tests and
  /// restarts; `outer_radius_scale` <= 0 means "the r~_out that gives phi_n = 1".
  JodreyTory(const geometry::Container& container, std::vector<double> diameters,
             const JodreyToryParameters& parameters, std::vector<core::Vec3> start_centres,
             double outer_radius_scale = 0.0);
  /// Restores a run from `checkpoint` (see checkpoint()): the same container, diameters and
  /// parameters must be given as for the run that wrote it (parameters.seed included), else
  /// std::invalid_argument names what differs. The restored run goes on exactly as the
  /// uninterrupted one would (barring exact ties of Eq. 2 between distinct pairs).
  JodreyTory(const geometry::Container& container, std::vector<double> diameters,
             const JodreyToryParameters& parameters, const JodreyToryCheckpoint& checkpoint);
  ~JodreyTory();
  JodreyTory(JodreyTory&&) noexcept;
  JodreyTory& operator=(JodreyTory&&) noexcept;

  /// Runs iterations until r~_out <= r~_in (to a relative 1e-12) — in target mode until
  /// r~_in >= r~* or the iteration budget is spent — then verifies (no overlaps, every sphere
  /// inside) and returns the packing.
  /// `observer`, if given, receives progress reports.
  Packing run(core::ProgressObserver* observer = nullptr);

  /// One iteration (steps 1-6 of docs/design.md §1); returns false once finished.
  bool step();
  /// Up to `count` iterations, fewer if the run finishes first; returns false once finished.
  /// The same iterations as `count` calls of step(), without a call per iteration.
  bool step(std::uint64_t count);
  /// Ends the run here: verifies (no overlaps, every sphere inside) and returns the packing of
  /// the current state at the radii r~_in f_I. Its status is that of the stopping rule if
  /// finished(), else PackingStatus::stopped. The engine cannot step afterwards.
  Packing finish();
  /// The state between two iterations, from which the restoring constructor continues.
  JodreyToryCheckpoint checkpoint() const;
  /// Whether the run is over: r~_out <= r~_in (1 + 1e-12) (step 6); in target mode r~_in >= r~*
  /// (1 - 1e-12) or the iteration budget spent.
  bool finished() const;

  /// Number of spheres N.
  std::size_t size() const;
  /// Iterations done.
  std::uint64_t iterations() const;
  /// Outer scaling radius r~_out (engine units).
  double outer_radius_scale() const;
  /// Inner scaling radius r~_in of Eq. 2 (engine units).
  double inner_radius_scale() const;
  /// The worst overlap: the pair attaining the minimum of Eq. 2.
  std::pair<std::size_t, std::size_t> worst_pair() const;
  /// Nominal packing factor phi_n (outer radii).
  double nominal_packing_fraction() const;
  /// True packing factor phi_t (inner radii).
  double true_packing_fraction() const;
  /// Size factor f_I of sphere `i` (engine order).
  double size_factor(std::size_t i) const;
  /// Current centre of sphere `i` (engine units; not wrapped).
  core::Vec3 centre(std::size_t i) const;
  /// r~_in recomputed by brute force over all pairs (minimum image): a test and debug oracle.
  double brute_force_inner_radius_scale() const;

 private:
  std::unique_ptr<JodreyToryState> state_;
};

}  // namespace pebblepack::packing
