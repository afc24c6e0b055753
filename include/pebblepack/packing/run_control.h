#pragma once

#include <atomic>
#include <cstdint>
#include <functional>

#include "pebblepack/core/progress.h"
#include "pebblepack/packing/jodrey_tory.h"

namespace pebblepack::packing {

/// Optional limits on a run (`[jodrey_tory] max_iterations`, `max_seconds`); 0 means none.
struct RunLimits {
  /// Total iterations: a resumed run counts those done before the checkpoint too.
  std::uint64_t max_iterations = 0;
  /// Wall time of this process's share of the run, seconds (finite, >= 0).
  double max_seconds = 0.0;

  /// Throws std::invalid_argument naming the key, rule and value if max_seconds is negative or
  /// not finite.
  void validate() const;
};

/// How advance() returned.
enum class RunEnd {
  finished,       ///< the stopping rule holds (JodreyTory::finished())
  limit_reached,  ///< max_iterations or max_seconds: the run can go on from a checkpoint
  interrupted,    ///< the interrupt flag was raised (a signal): the run can go on likewise
};

/// What advance() does besides iterating.
struct RunControl {
  RunLimits limits;
  /// Seconds between calls of `checkpoint` (0: never). The first comes that long after the start.
  double checkpoint_seconds = 0.0;
  /// Writes a checkpoint of the engine (called between two iterations).
  std::function<void(const JodreyTory&)> checkpoint;
  /// Raised (non-zero) by a signal handler to stop at the next poll, within a few milliseconds.
  const std::atomic<int>* interrupt = nullptr;
  /// Receives progress reports, as from JodreyTory::run.
  core::ProgressObserver* observer = nullptr;
};

/// Iterations between two looks at the clock, the interrupt flag and the limits.
constexpr std::uint64_t RUN_POLL_INTERVAL = std::uint64_t{1} << 12;

/// Steps `engine` until it is finished, a limit is reached or the interrupt flag is raised,
/// writing checkpoints on the way. max_iterations stops at exactly that iteration count; the
/// time limits are looked at every RUN_POLL_INTERVAL iterations. Does not finish the engine and
/// writes no final checkpoint: the caller decides (JodreyTory::finish, JodreyTory::checkpoint).
RunEnd advance(JodreyTory& engine, const RunControl& control);

}  // namespace pebblepack::packing
