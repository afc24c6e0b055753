#pragma once

#include <atomic>
#include <string>

namespace pebblepack::cli {

/// The number of the first SIGINT or SIGTERM received, 0 before one comes. Long loops poll it
/// (packing::RunControl::interrupt) and stop cleanly.
const std::atomic<int>& interrupt_flag();

/// Makes SIGINT and SIGTERM raise interrupt_flag() instead of ending the process. A second
/// signal of the same kind ends it as usual, for when a clean stop takes too long.
void install_interrupt_handlers();

/// The exit status of a run stopped by signal `signal`: 128 + its number, as a shell reports a
/// process the signal ended (130 for SIGINT, 143 for SIGTERM).
int interrupt_exit_code(int signal);

/// "SIGINT", "SIGTERM" or "signal N".
std::string signal_name(int signal);

}  // namespace pebblepack::cli
