#include "pebblepack/packing/packing.h"

namespace pebblepack::packing {

std::string to_string(PackingStatus status) {
  switch (status) {
    case PackingStatus::converged:
      return "converged";
  }
  return "unknown";
}

}  // namespace pebblepack::packing
