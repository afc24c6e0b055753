#pragma once

// Internal to the sweep runner (src/run): the plan of a sweep, the scheduler that hands out its
// runs and collects their rows, and one run's execution; shared by sweep.cpp (local threads)
// and sweep_mpi.cpp (MPI ranks).

#include <atomic>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "pebblepack/io/atomic_file.h"
#include "pebblepack/io/records/sweep_table.h"
#include "pebblepack/run/sweep.h"

namespace pebblepack::run::detail {

namespace fs = std::filesystem;

/// One packing run of the sweep, as handed to whoever runs it.
struct Job {
  std::uint64_t index = 0;  ///< run index: point * samples + sample
  std::uint64_t point = 0;
  io::SweepRow row;                    ///< values, sample and seed filled in
  std::vector<std::string> overrides;  ///< --set, the point's values, jodrey_tory.seed
};

/// Everything rank 0 knows before the first run.
struct Plan {
  fs::path config;
  std::vector<std::string> set;
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> points;
  std::uint64_t samples = 1;
  std::uint64_t base_seed = 0;
  fs::path directory;
  bool keep_packings = false;
  std::vector<Job> jobs;                          ///< every (point, sample), in order
  std::vector<std::optional<io::SweepRow>> rows;  ///< per job: its finished row, if any
  std::vector<io::SweepRow> extra;   ///< rows of an earlier table that are not jobs of this one
  std::vector<std::size_t> pending;  ///< jobs to run, in order
};

/// Builds the plan and checks everything that can be checked before a run: the vary texts,
/// the config at every point, an existing table in DIR. Writes nothing.
Plan make_plan(const SweepRequest& request);

/// Runs `job`: reads its config, packs, keeps the packing if asked. Returns its finished row.
io::SweepRow execute(const Job& job, const fs::path& config_path, const fs::path& directory,
                     bool keep_packings, const std::atomic<int>* interrupt);

/// Hands out the pending jobs and collects their rows; rewrites the table after each one.
/// Thread-safe.
class Scheduler {
 public:
  Scheduler(Plan& plan, SweepReporter* reporter, const std::atomic<int>* interrupt)
      : plan_(plan), reporter_(reporter), interrupt_(interrupt) {}

  /// The next job to run, or nothing when all are handed out, the table cannot be written or
  /// the sweep is being interrupted (a signal here, or an interrupted run of another rank).
  std::optional<std::size_t> next() {
    std::lock_guard lock(mutex_);
    if (raised()) interrupted_ = true;
    if (error_ || interrupted_ || next_ == plan_.pending.size()) return std::nullopt;
    return plan_.pending[next_++];
  }

  /// Whether a run was interrupted or a signal came: the sweep stops handing out runs.
  bool interrupted() const {
    std::lock_guard lock(mutex_);
    return interrupted_ || raised();
  }

  /// Records the row of job `index` and rewrites the table.
  void finish(std::size_t index, io::SweepRow row) {
    std::lock_guard lock(mutex_);
    if (row.status == "interrupted") interrupted_ = true;
    ++finished_;
    if (!io::has_packing(row.status)) ++failed_;
    if (reporter_) {
      reporter_->run_finished(row, finished_, plan_.pending.size(),
                              describe_point(plan_.keys, row.values));
    }
    plan_.rows[index] = std::move(row);
    if (error_) return;
    try {
      write_locked();
    } catch (...) {
      error_ = std::current_exception();
    }
  }

  /// Writes sweep.csv and sweep.json as they stand; rethrows a write error met earlier.
  void write() {
    std::lock_guard lock(mutex_);
    if (error_) std::rethrow_exception(error_);
    write_locked();
  }

  std::size_t failed() const { return failed_; }

  /// The interrupt flag's value (0: not raised).
  int signal() const { return interrupt_ != nullptr ? interrupt_->load() : 0; }

  /// The table: rows in order of point and sample (rows of an earlier table for other samples
  /// of a point after that point's), then rows of points not in this sweep.
  io::SweepTable table() const {
    io::SweepTable table;
    table.keys = plan_.keys;
    std::vector<bool> placed(plan_.extra.size(), false);
    for (std::size_t p = 0; p < plan_.points.size(); ++p) {
      for (std::uint64_t k = 0; k < plan_.samples; ++k) {
        const auto& row = plan_.rows[p * plan_.samples + k];
        if (row) table.rows.push_back(*row);
      }
      std::vector<const io::SweepRow*> others;
      for (std::size_t e = 0; e < plan_.extra.size(); ++e) {
        if (!placed[e] && plan_.extra[e].values == plan_.points[p]) {
          others.push_back(&plan_.extra[e]);
          placed[e] = true;
        }
      }
      std::stable_sort(others.begin(), others.end(),
                       [](const auto* a, const auto* b) { return a->sample < b->sample; });
      for (const io::SweepRow* row : others) table.rows.push_back(*row);
    }
    for (std::size_t e = 0; e < plan_.extra.size(); ++e) {
      if (!placed[e]) table.rows.push_back(plan_.extra[e]);
    }
    return table;
  }

 private:
  void write_locked() {
    const io::SweepTable t = table();
    io::SweepInfo info{plan_.config.string(), plan_.set, plan_.base_seed, plan_.samples};
    io::AtomicFileSet files;
    files.add(plan_.directory / "sweep.csv",
              [&](std::ostream& out) { io::write_sweep_csv(out, t); });
    files.add(plan_.directory / "sweep.json",
              [&](std::ostream& out) { io::write_sweep_json(out, t, info); });
    files.commit();
  }

  bool raised() const { return signal() != 0; }

  Plan& plan_;
  SweepReporter* reporter_;
  const std::atomic<int>* interrupt_;
  mutable std::mutex mutex_;
  bool interrupted_ = false;
  std::size_t next_ = 0;
  std::size_t finished_ = 0;
  std::size_t failed_ = 0;
  std::exception_ptr error_;
};

/// Prepares DIR and runs the pending jobs of `plan` on `threads` local threads while `serve`
/// hands jobs to other ranks on this thread (`where` says who runs them).
SweepOutcome run_plan(Plan& plan, SweepReporter* reporter, const std::atomic<int>* interrupt,
                      std::size_t threads, const std::string& where,
                      const std::function<void(Scheduler&)>& serve);

/// The hardware threads (at least 1).
std::size_t default_threads();

#ifdef PEBBLEPACK_WITH_MPI
/// The sweep under mpirun (sweep_mpi.cpp): rank 0 plans and hands out the runs.
SweepOutcome run_under_mpi(const SweepRequest& request, SweepReporter* reporter,
                           const std::atomic<int>* interrupt);
#endif

}  // namespace pebblepack::run::detail
