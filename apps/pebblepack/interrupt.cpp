#include "interrupt.h"

#include <csignal>

#include <fmt/format.h>

namespace pebblepack::cli {

namespace {

std::atomic<int> flag{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void on_interrupt(int signal) {
  int expected = 0;
  flag.compare_exchange_strong(expected, signal);
}

}  // namespace

const std::atomic<int>& interrupt_flag() { return flag; }

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  // SA_RESETHAND: the handler runs once; the next signal of the kind has its default effect.
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int interrupt_exit_code(int signal) { return 128 + signal; }

std::string signal_name(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return fmt::format("signal {}", signal);
  }
}

}  // namespace pebblepack::cli
