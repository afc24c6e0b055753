// The end of a Jodrey-Tory run: the final radius scale measured on the centres as written, the
// packing in physical units, and its verification (no overlaps, every sphere inside).

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine_state.h"
#include "pebblepack/grid/close_pairs.h"
#include "pebblepack/packing/overlap_check.h"

namespace pebblepack::packing {

Packing JodreyToryState::finish() {
  if (released_) throw std::logic_error("JodreyTory::finish: the run has been finished already");
  const double target = schedule_.target;
  const bool stopped = !finished();
  const bool target_reached = target > 0.0 && target <= inner() * (1.0 + STOP_TOLERANCE);
  const bool not_reached = target > 0.0 && !target_reached && !stopped;
  double search_scale = std::isfinite(inner()) ? inner() : schedule_.outer;
  // Target not reached: the densest state seen is the result.
  const std::vector<std::array<std::uint64_t, 3>>& best = target_phase_.best_centres;
  if (not_reached && !best.empty() && target_phase_.best_inner > inner()) {
    for (std::size_t i = 0; i < spheres_.size(); ++i) {
      spheres_[i].x = best[i][0];
      spheres_[i].y = best[i][1];
      spheres_[i].z = best[i][2];
    }
    search_scale = schedule_.outer;  // r~* exceeds r~_in of every state of the run
  }
  target_phase_.best_centres = {};
  index_.release();
  released_ = true;
  const std::size_t n = spheres_.size();
  const core::Aabb bounds = container_->bounding_box();
  const core::Vec3 edges = bounds.extent();
  std::vector<core::Vec3> centres(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    core::Vec3 c = frame_.position(spheres_[i]);
    for (int a = 0; a < 3; ++a) {
      // Rounding can land a periodic coordinate exactly on the upper end of its period.
      if (frame_.periodic[a] && c[a] >= bounds.upper[a]) c[a] = bounds.lower[a];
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
    grid::for_each_contact_pair(centres, reach, bounds, frame_.periodic,
                                [&](std::uint32_t i, std::uint32_t j, double d) {
                                  final_inner =
                                      std::min(final_inner, d / (spheres_[i].f + spheres_[j].f));
                                });
  }
  // Target reached: the radius scale is r~* exactly, so that phi = phi* (no pair is closer than
  // r~* (f_I + f_J) by more than the stopping tolerance).
  const double radius_scale = target_reached ? target : final_inner;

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
  packing.initial_nominal_packing_fraction = schedule_.initial_nominal;
  packing.inner_radius_scale = final_inner;
  packing.outer_radius_scale = schedule_.outer;
  packing.max_relative_overlap = verify_no_overlap(packing.centres, packing.radii, *physical);
  packing.max_relative_wall_overlap = verify_inside(packing.centres, packing.radii, *physical);
  return packing;
}

}  // namespace pebblepack::packing
