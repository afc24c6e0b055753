#pragma once

#include <chrono>
#include <cstdio>

#include "pebblepack/core/progress.h"

namespace pebblepack::cli {

/// A one-line progress display of a packing run on stderr: iterations, phi_n, phi_t, elapsed
/// time; redrawn at most ten times a second.
class ProgressBar final : public core::ProgressObserver {
 public:
  /// A display that draws only if `enabled` (see `wanted`).
  explicit ProgressBar(bool enabled);
  /// Ends the line if anything was drawn.
  ~ProgressBar() override;
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Redraws the line if the last redraw is at least 0.1 s old.
  void report(const core::Progress& progress) override;
  /// Draws the last state reported and ends the line with a newline (once; later calls do
  /// nothing).
  void finish();

  /// Whether a progress display belongs on stderr: it is a terminal, the environment variable CI
  /// is unset and the user did not ask for quiet.
  static bool wanted(bool quiet);

 private:
  using Clock = std::chrono::steady_clock;
  void draw();

  bool enabled_;
  bool drawn_ = false;
  bool undrawn_ = false;  // the last state reported is not on the screen yet
  Clock::time_point start_;
  Clock::time_point last_draw_;
  core::Progress last_;
};

}  // namespace pebblepack::cli
