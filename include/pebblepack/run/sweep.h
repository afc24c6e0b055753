#pragma once

// The sweep runner (docs/sweep.md): the cross product of varied config keys, K samples each,
// run on local threads or, under mpirun, over the MPI ranks, collected into DIR/sweep.csv and
// DIR/sweep.json. Used by `pebblepack sweep` and the Python module; it never prints: a
// SweepReporter hears what happens.

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "pebblepack/io/records/sweep_table.h"

namespace pebblepack::run {

/// What to sweep.
struct SweepRequest {
  std::filesystem::path config;        ///< the TOML config every run starts from
  std::vector<std::string> vary;       ///< "KEY=V1,V2,...", one per varied key
  std::vector<std::string> overrides;  ///< "section.key=value", applied to every run
  std::size_t samples = 1;             ///< samples K per point
  std::filesystem::path output;        ///< DIR (empty: output.directory + "/sweep")
  std::size_t threads = 0;             ///< local runs at once (0: the hardware threads)
  bool keep_packings = false;          ///< keep DIR/runs/<point>-<sample>/ of every run
};

/// What a sweep is about to do.
struct SweepStart {
  std::size_t points = 0;           ///< points of the cross product
  std::size_t samples = 0;          ///< samples per point
  std::size_t runs = 0;             ///< points x samples
  std::size_t done = 0;             ///< runs already in the table
  std::size_t pending = 0;          ///< runs to do now
  std::filesystem::path table;      ///< DIR/sweep.csv
  std::string where;                ///< who runs them ("2 threads", "4 MPI ranks (...)")
};

/// Hears what a sweep does (the command line prints it). Called from one thread at a time.
class SweepReporter {
 public:
  virtual ~SweepReporter() = default;
  /// Before the first run.
  virtual void started(const SweepStart& start) = 0;
  /// After each run: its row, the runs finished so far of `total` pending ones, and the point
  /// as describe_point() gives it.
  virtual void run_finished(const io::SweepRow& row, std::size_t finished, std::size_t total,
                            const std::string& point) = 0;
  /// After the last run of a sweep that was not interrupted: the table as written, its keys.
  virtual void completed(const io::SweepTable& table, const std::filesystem::path& directory) = 0;
};

/// How a sweep ended.
struct SweepOutcome {
  enum class Status {
    completed,    ///< every run left a packing
    runs_failed,  ///< every run ran; some failed or stopped (their rows say why)
    interrupted,  ///< stopped by the interrupt flag (or an interrupted run of another rank)
  };
  Status status = Status::completed;
  int signal = 0;                     ///< interrupted: the flag's value (a signal number)
  std::filesystem::path directory;    ///< DIR
};

/// "key=value, key=value " for the point `values` of the keys `keys` ("" without keys).
std::string describe_point(const std::vector<std::string>& keys,
                           const std::vector<std::string>& values);

/// Runs the sweep: every (point, sample) not yet finished in DIR/sweep.csv, on local threads or,
/// when started by mpirun, over the MPI ranks (rank 0 returns the outcome; the others return
/// `completed` once rank 0 has no more runs for them). `interrupt` (may be null) raised stops
/// it: runs in flight checkpoint into DIR/checkpoints and the same request resumes them.
/// Throws std::invalid_argument for bad input (config, vary, overrides, an existing table of
/// another sweep) before any run starts. `reporter` may be null.
SweepOutcome run_sweep(const SweepRequest& request, SweepReporter* reporter,
                       const std::atomic<int>* interrupt);

}  // namespace pebblepack::run
