#pragma once

// `pebblepack sweep`: ensembles and parameter sweeps on local threads or under MPI
// (docs/sweep.md).

#include <cstddef>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace pebblepack::cli {

/// The options of `pebblepack sweep`.
struct SweepOptions {
  std::string config;                  ///< the TOML config every run starts from
  std::vector<std::string> vary;       ///< "KEY=V1,V2,...", one per varied key
  std::vector<std::string> overrides;  ///< "--set section.key=value", applied to every run
  std::size_t samples = 1;             ///< samples K per point
  std::string output;                  ///< DIR (default: output.directory + "/sweep")
  std::size_t threads = 0;             ///< local runs at once (0: the hardware threads)
  bool keep_packings = false;          ///< keep DIR/runs/<point>-<sample>/ of every run
  bool quiet = false;                  ///< print nothing unless there is an error
};

/// Adds the `sweep` subcommand to `app`, filling `options` when parsed.
CLI::App* add_sweep_command(CLI::App& app, SweepOptions& options);

/// Runs the sweep: every (point, sample) not yet finished in DIR/sweep.csv, on local threads or,
/// under mpirun, over the MPI ranks. Returns the exit code: 0 when every run left a packing, 5
/// when some failed (their rows say why). Throws std::invalid_argument for bad input (config,
/// --vary, --set, an existing table of another sweep) before any run starts.
int run_sweep(const SweepOptions& options);

}  // namespace pebblepack::cli
