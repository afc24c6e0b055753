#include "pebblepack/packing/run_control.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace pebblepack::packing {

namespace {

/// Iterations between progress reports.
constexpr std::uint64_t REPORT_INTERVAL = std::uint64_t{1} << 14;

core::Progress progress_of(const JodreyTory& engine) {
  return {engine.iterations(), engine.nominal_packing_fraction(), engine.true_packing_fraction()};
}

}  // namespace

void RunLimits::validate() const {
  if (!(max_seconds >= 0.0) || !std::isfinite(max_seconds)) {
    throw std::invalid_argument(fmt::format(
        "jodrey_tory.max_seconds must be a finite number of seconds >= 0 (0: no limit), got {}",
        max_seconds));
  }
}

RunEnd advance(JodreyTory& engine, const RunControl& control) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const auto after = [&](double seconds) {
    return start + std::chrono::duration_cast<Clock::duration>(
                       std::chrono::duration<double>(seconds));
  };
  const bool timed = control.limits.max_seconds > 0.0;
  const Clock::time_point deadline = timed ? after(control.limits.max_seconds) : start;
  const bool checkpoints = control.checkpoint_seconds > 0.0 && control.checkpoint;
  Clock::time_point next_checkpoint = checkpoints ? after(control.checkpoint_seconds) : start;
  const std::uint64_t max_iterations = control.limits.max_iterations > 0
                                           ? control.limits.max_iterations
                                           : std::numeric_limits<std::uint64_t>::max();
  std::uint64_t next_report = engine.iterations() + REPORT_INTERVAL;

  for (;;) {
    if (engine.finished()) break;
    if (engine.iterations() >= max_iterations) return RunEnd::limit_reached;
    if (control.interrupt != nullptr && control.interrupt->load(std::memory_order_relaxed) != 0) {
      return RunEnd::interrupted;
    }
    if (timed || checkpoints) {
      const Clock::time_point now = Clock::now();
      if (timed && now >= deadline) return RunEnd::limit_reached;
      if (checkpoints && now >= next_checkpoint) {
        control.checkpoint(engine);
        // Timed from the end of the write, so that a slow disk cannot take all the time.
        next_checkpoint = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(
                                                 control.checkpoint_seconds));
      }
    }
    // A chunk of iterations, ending at the next poll or the iteration limit.
    engine.step(std::min(max_iterations - engine.iterations(), RUN_POLL_INTERVAL));
    if (control.observer != nullptr && engine.iterations() >= next_report) {
      control.observer->report(progress_of(engine));
      next_report = engine.iterations() + REPORT_INTERVAL;
    }
  }
  if (control.observer != nullptr) control.observer->report(progress_of(engine));
  return RunEnd::finished;
}

}  // namespace pebblepack::packing
