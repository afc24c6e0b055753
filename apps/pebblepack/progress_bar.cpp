#include "progress_bar.h"

#include <unistd.h>

#include <cstdlib>

#include <fmt/format.h>

namespace pebblepack::cli {

namespace {
constexpr auto REDRAW_INTERVAL = std::chrono::milliseconds(100);
}

ProgressBar::ProgressBar(bool enabled)
    : enabled_(enabled), start_(Clock::now()), last_draw_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

bool ProgressBar::wanted(bool quiet) {
  return !quiet && ::isatty(STDERR_FILENO) == 1 && std::getenv("CI") == nullptr;
}

void ProgressBar::report(const core::Progress& progress) {
  if (!enabled_) return;
  last_ = progress;
  undrawn_ = true;
  const auto now = Clock::now();
  if (drawn_ && now - last_draw_ < REDRAW_INTERVAL) return;
  last_draw_ = now;
  draw();
}

void ProgressBar::finish() {
  if (!enabled_) return;
  if (undrawn_) draw();
  if (drawn_) {
    std::fputc('\n', stderr);
    std::fflush(stderr);
  }
  enabled_ = false;
}

void ProgressBar::draw() {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  // \r returns to the line start, \x1b[K clears what a longer previous line left behind.
  fmt::print(stderr, "\r  iterations {:>12}   φ_n {:.5f}   φ_t {:.5f}   elapsed {:.1f} s\x1b[K",
             last_.iterations, last_.nominal_packing_fraction, last_.true_packing_fraction,
             elapsed);
  std::fflush(stderr);
  drawn_ = true;
  undrawn_ = false;
}

}  // namespace pebblepack::cli
