#include "pebblepack/packing/packing.h"

namespace pebblepack::packing {

std::string to_string(PackingStatus status) {
  switch (status) {
    case PackingStatus::converged:
      return "converged";
    case PackingStatus::target_reached:
      return "target reached";
    case PackingStatus::not_reached:
      return "not reached";
    case PackingStatus::stopped:
      return "stopped";
  }
  return "unknown";
}

}  // namespace pebblepack::packing
