// Checkpoint and restore of a Jodrey-Tory run (docs/reliability.md): the state between two
// iterations out, the checks that a checkpoint belongs to the run it is given to, and that
// state back in.

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "engine_state.h"

namespace pebblepack::packing {

namespace {
__extension__ using Wide = unsigned __int128;
}  // namespace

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
  c.outer_radius_scale = schedule_.outer;
  c.tau = schedule_.tau;
  c.contraction_exponent = schedule_.exponent;
  c.contraction_step = schedule_.step;
  c.decade_upper = schedule_.decade_upper;
  c.decade_lower = schedule_.decade_lower;
  c.budget_end = target_phase_.budget_end;
  c.best_inner = target_phase_.best_inner;
  c.best_iteration = target_phase_.best_iteration;
  c.best_positions = target_phase_.best_centres;
  const Wide draws = engine_ - core::make_random_engine(parameters_.seed);
  c.random_draws = {static_cast<std::uint64_t>(draws), static_cast<std::uint64_t>(draws >> 64)};
  return c;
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
  const auto same_vec = [](const core::Vec3& a, const core::Vec3& b) {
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
      restore.contraction_exponent > MAX_CONTRACTION_EXPONENT) {
    throw std::invalid_argument(fmt::format(
        "checkpoint: the contraction state is invalid (r_out {}, tau {}, j {})",
        restore.outer_radius_scale, restore.tau, restore.contraction_exponent));
  }
}

void JodreyToryState::resume(const JodreyToryCheckpoint& restore) {
  engine_ = core::make_random_engine(parameters_.seed);
  engine_.advance(static_cast<Wide>(restore.random_draws[1]) << 64 | restore.random_draws[0]);
  iterations_ = restore.iterations;
  schedule_.outer = restore.outer_radius_scale;
  schedule_.tau = restore.tau;
  schedule_.exponent = restore.contraction_exponent;
  schedule_.step = restore.contraction_step;
  schedule_.decade_upper = restore.decade_upper;
  schedule_.decade_lower = restore.decade_lower;
  if (schedule_.target > 0.0) {
    target_phase_.budget_end = restore.budget_end;
    target_phase_.best_inner = restore.best_inner;
    target_phase_.best_iteration = restore.best_iteration;
    target_phase_.best_centres = restore.best_positions;
  }
}

}  // namespace pebblepack::packing
