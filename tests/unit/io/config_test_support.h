#pragma once

// Helpers shared by the config tests (test_config.cpp, test_config_distributions.cpp).

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pebblepack/io/config/config.h"
#include "config_errors.h"

namespace pebblepack::io::testing_support {

/// `x` with 17 significant digits, as TOML text.
inline std::string fmt_double(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

/// The smallest valid pack config (config_errors.h).
inline const std::string BASE = test::MINIMAL_PACK;

inline PackConfig parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return parse_pack_config(text, "cfg/test.toml", overrides);
}

using test::error_of;

inline std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return error_of([&] { parse(text, overrides); });
}

/// A cylinder whose count follows from particles.packing_fraction.
inline const std::string CYLINDER_BY_FRACTION =
    "[container]\nshape = \"cylinder\"\nradius = 0.02\nheight = 0.04\n"
    "[particles]\ndiameter = 1e-3\npacking_fraction = 0.6\n";

/// A binary mixture given by its diameters (small first) and volume fractions.
inline const std::string BINARY = R"([container]
shape = "periodic_box"
[particles]
count = 1000
distribution = "binary"
diameters = [1.0e-3, 3.0e-3]
volume_fractions = [0.3, 0.7]
)";

}  // namespace pebblepack::io::testing_support
