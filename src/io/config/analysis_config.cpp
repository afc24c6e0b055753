// The [analysis] section of a config, and the config `pebblepack analyze` reads.

#include <toml++/toml.h>
#include <cmath>

#include <fmt/format.h>

#include "pebblepack/io/config/config.h"

#include "config_reader.h"

namespace pebblepack::io::detail {

AnalysisConfig ConfigReader::read_analysis() const {
  AnalysisConfig a;
  ConfigTargets targets;
  targets.analysis = &a;
  // The switches first, then the numbers, in the order of their declarations.
  read_keys("analysis", targets, [](const KeyDecl& k) { return k.type == KeyType::boolean; });
  read_keys("analysis", targets, [](const KeyDecl& k) { return k.type != KeyType::boolean; });
  try {
    a.parameters.validate();
  } catch (const std::invalid_argument& e) {
    fail("analysis", nullptr, e.what());
  }
  return a;
}

AnalyzeConfig ConfigReader::read_for_analysis() {
  AnalyzeConfig config;
  config.source = source_;
  config.container = read_checked_container();
  config.analysis = read_analysis();
  return config;
}

}  // namespace pebblepack::io::detail
