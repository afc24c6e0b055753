#pragma once

// Shared by the config tests: a minimal pack config and the message of an expected error.

#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>

namespace pebblepack::test {

/// The smallest valid pack config: 10 spheres in a periodic box (six lines).
inline const std::string MINIMAL_PACK = R"([container]
shape = "periodic_box"

[particles]
count = 10
diameter = 1e-3
)";

/// The message of the std::invalid_argument that `f` throws ("" and a failure if none).
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument thrown";
  return "";
}

}  // namespace pebblepack::test
