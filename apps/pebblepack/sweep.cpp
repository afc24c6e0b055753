// `pebblepack sweep`: the cross product of varied config keys, K samples each, run on local
// threads or over MPI ranks, collected into DIR/sweep.csv and DIR/sweep.json (docs/sweep.md).

#include "sweep.h"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <mutex>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#ifdef PEBBLEPACK_WITH_MPI
#include <mpi.h>
#endif

#include "pebblepack/io/atomic_file.h"
#include "pebblepack/io/checkpoint_file.h"
#include "pebblepack/io/config.h"
#include "pebblepack/io/packing_csv.h"
#include "pebblepack/io/summary_json.h"
#include "pebblepack/io/sweep_table.h"
#include "pebblepack/packing/jodrey_tory.h"
#include "pebblepack/packing/run_control.h"
#include "checkpointed_run.h"
#include "interrupt.h"

namespace pebblepack::cli {

namespace {

namespace fs = std::filesystem;

constexpr int EXIT_OK = 0;
constexpr int EXIT_RUNS_FAILED = 5;

/// `text` without leading and trailing blanks.
std::string trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return std::string(text.substr(first, last - first + 1));
}

/// One `--vary KEY=V1,V2,...`: the key and its values as given.
struct Variation {
  std::string key;
  std::vector<std::string> values;
};

/// Splits `text` on the commas that are outside brackets, braces and quotes, so that
/// `[0.7,0.3],[0.5,0.5]` gives two values. Throws naming `option` when a bracket or quote is
/// not closed.
std::vector<std::string> split_values(std::string_view text, const std::string& option) {
  std::vector<std::string> values;
  std::string current;
  int depth = 0;
  char quote = 0;
  for (char c : text) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      if (--depth < 0) break;
    } else if (c == ',' && depth == 0) {
      values.push_back(trimmed(current));
      current.clear();
      continue;
    }
    current += c;
  }
  if (quote || depth != 0) {
    throw std::invalid_argument(fmt::format(
        "sweep --vary '{}': a bracket or quote is not closed (values are V1,V2,...)", option));
  }
  values.push_back(trimmed(current));
  return values;
}

Variation parse_variation(const std::string& text) {
  const auto equals = text.find('=');
  const std::string key = trimmed(std::string_view(text).substr(0, equals));
  const auto dot = key.find('.');
  if (equals == std::string::npos || dot == std::string::npos || dot == 0 ||
      dot + 1 == key.size()) {
    throw std::invalid_argument(
        fmt::format("sweep --vary '{}' must have the form section.key=V1,V2,...", text));
  }
  Variation v{key, split_values(std::string_view(text).substr(equals + 1), text)};
  for (std::size_t i = 0; i < v.values.size(); ++i) {
    if (v.values[i].empty()) {
      throw std::invalid_argument(fmt::format(
          "sweep --vary '{}': value {} is empty (values are separated by commas)", text, i + 1));
    }
    if (std::find(v.values.begin(), v.values.begin() + static_cast<std::ptrdiff_t>(i),
                  v.values[i]) != v.values.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw std::invalid_argument(
          fmt::format("sweep --vary '{}': value '{}' is given twice", text, v.values[i]));
    }
  }
  if (key == "jodrey_tory.seed") {
    throw std::invalid_argument(fmt::format(
        "sweep --vary '{}': jodrey_tory.seed cannot be varied: each sample's seed is derived "
        "from it (docs/sweep.md); give --samples instead",
        text));
  }
  return v;
}

/// The name of an override's key ("section.key" of "section.key=value").
std::string override_key(const std::string& text) {
  return trimmed(std::string_view(text).substr(0, text.find('=')));
}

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

/// The point's overrides as "key=value" texts.
std::vector<std::string> point_overrides(const Plan& plan, const std::vector<std::string>& values) {
  std::vector<std::string> overrides = plan.set;
  for (std::size_t i = 0; i < plan.keys.size(); ++i) {
    overrides.push_back(plan.keys[i] + "=" + values[i]);
  }
  return overrides;
}

/// Reads the config for one point, blaming a bad value on its --vary.
io::PackConfig read_point_config(const Plan& plan, const std::vector<std::string>& values) {
  try {
    return io::read_pack_config(plan.config, point_overrides(plan, values));
  } catch (const std::invalid_argument& e) {
    std::string message = e.what();
    for (std::size_t i = 0; i < plan.keys.size(); ++i) {
      const std::string from = fmt::format("config --set '{}={}'", plan.keys[i], values[i]);
      const std::string to = fmt::format("sweep --vary '{}={}'", plan.keys[i], values[i]);
      for (auto at = message.find(from); at != std::string::npos; at = message.find(from)) {
        message.replace(at, from.size(), to);
      }
    }
    throw std::invalid_argument(message);
  }
}

/// Builds the plan and checks everything that can be checked before a run: the --vary texts,
/// the config at every point, an existing table in DIR. Writes nothing.
Plan make_plan(const SweepOptions& options) {
  Plan plan;
  plan.config = options.config;
  plan.set = options.overrides;
  plan.samples = options.samples;
  plan.keep_packings = options.keep_packings;
  std::vector<Variation> variations;
  for (const std::string& text : options.vary) {
    Variation v = parse_variation(text);
    for (const Variation& earlier : variations) {
      if (earlier.key == v.key) {
        throw std::invalid_argument(
            fmt::format("sweep --vary '{}': {} is already varied", text, v.key));
      }
    }
    for (const std::string& set : options.overrides) {
      if (override_key(set) == v.key) {
        throw std::invalid_argument(
            fmt::format("sweep --vary '{}': {} is also given by --set '{}'", text, v.key, set));
      }
    }
    plan.keys.push_back(v.key);
    variations.push_back(std::move(v));
  }
  // The cross product, the last --vary varying fastest.
  plan.points.emplace_back();
  for (const Variation& v : variations) {
    std::vector<std::vector<std::string>> next;
    for (const auto& point : plan.points) {
      for (const std::string& value : v.values) {
        next.push_back(point);
        next.back().push_back(value);
      }
    }
    plan.points = std::move(next);
  }

  // Every point's config, read once before any run: a bad key or value stops the sweep here.
  for (std::size_t p = 0; p < plan.points.size(); ++p) {
    const io::PackConfig config = read_point_config(plan, plan.points[p]);
    if (p == 0) {
      plan.base_seed = config.jodrey_tory.seed;
      plan.directory =
          options.output.empty() ? config.output_directory / "sweep" : fs::path(options.output);
    }
  }

  for (std::size_t p = 0; p < plan.points.size(); ++p) {
    for (std::uint64_t k = 0; k < plan.samples; ++k) {
      Job job;
      job.index = plan.jobs.size();
      job.point = p;
      job.row.values = plan.points[p];
      job.row.sample = k;
      job.row.seed = io::sample_seed(plan.base_seed, k);
      job.overrides = point_overrides(plan, plan.points[p]);
      job.overrides.push_back(fmt::format("jodrey_tory.seed={}", job.row.seed));
      plan.jobs.push_back(std::move(job));
    }
  }
  plan.rows.resize(plan.jobs.size());

  // Resume: the finished rows of an earlier run of the same sweep are kept and not run again.
  const fs::path table_path = plan.directory / "sweep.csv";
  std::error_code ec;
  if (fs::exists(table_path, ec)) {
    io::SweepTable table = io::read_sweep_csv(table_path);
    if (table.keys != plan.keys) {
      throw std::invalid_argument(fmt::format(
          "sweep table '{}' varies ({}), this sweep varies ({}): give another -o DIR or remove "
          "the table",
          table_path.string(), fmt::join(table.keys, ", "), fmt::join(plan.keys, ", ")));
    }
    for (io::SweepRow& row : table.rows) {
      const auto job = std::find_if(plan.jobs.begin(), plan.jobs.end(), [&](const Job& j) {
        return j.row.values == row.values && j.row.sample == row.sample;
      });
      if (job == plan.jobs.end()) {
        plan.extra.push_back(std::move(row));
        continue;
      }
      if (job->row.seed != row.seed) {
        throw std::invalid_argument(fmt::format(
            "sweep table '{}': sample {} of ({}) has seed {}, this sweep gives it {} (was "
            "jodrey_tory.seed changed?): give another -o DIR or remove the table",
            table_path.string(), row.sample, fmt::join(row.values, ", "), row.seed, job->row.seed));
      }
      if (io::is_finished(row.status) && !plan.rows[job->index]) {
        plan.rows[job->index] = std::move(row);
      }
    }
  }
  for (std::size_t i = 0; i < plan.jobs.size(); ++i) {
    if (!plan.rows[i]) plan.pending.push_back(i);
  }
  return plan;
}

/// What one packing run gave.
struct RunRecord {
  /// "converged", "target reached", "not reached", "stopped", "interrupted" or "failed"
  std::string status;
  std::string message;
  packing::Packing packing;
  double seconds = 0.0;
};

/// The engine of a run: restored from `checkpoint` if that holds this run's checkpoint (one of
/// another configuration, left by an earlier sweep, is ignored and replaced), else new.
packing::JodreyTory start_engine(const io::PackConfig& config, const fs::path& checkpoint) {
  if (fs::exists(checkpoint)) {
    try {
      return {*config.container.container, config.diameters, config.jodrey_tory,
              io::read_checkpoint_file(checkpoint)};
    } catch (const std::invalid_argument&) {
      // Not this run's (or damaged): the run starts afresh and overwrites it.
    }
  }
  return {*config.container.container, config.diameters, config.jodrey_tory};
}

/// Runs ONE packing of `config` (no analysis), going on from `checkpoint` if it holds one of
/// this run. Never throws: a failure is a record with status "failed" and the reason. Long runs
/// write `checkpoint` every output.checkpoint_seconds; a run limit ends with status "stopped"
/// and a SIGINT/SIGTERM with "interrupted", both leaving the checkpoint for the next sweep; a
/// finished run removes it.
RunRecord run_one(const io::PackConfig& config, const fs::path& checkpoint) {
  RunRecord record;
  const auto start = std::chrono::steady_clock::now();
  try {
    packing::JodreyTory engine = start_engine(config, checkpoint);
    const packing::RunEnd end = run_with_checkpoints(engine, config, checkpoint, nullptr);
    if (end == packing::RunEnd::interrupted) {
      record.status = "interrupted";
      record.message = fmt::format("after {} iterations; checkpoint {}", engine.iterations(),
                                   checkpoint.string());
    } else {
      record.packing = engine.finish();
      record.status = packing::to_string(record.packing.status);
      if (end == packing::RunEnd::finished) {
        std::error_code ignored;
        fs::remove(checkpoint, ignored);
      } else {
        record.message = fmt::format("run limit reached; checkpoint {}", checkpoint.string());
      }
    }
  } catch (const std::bad_alloc&) {
    record.status = "failed";
    record.message = "not enough memory for this run";
  } catch (const std::exception& e) {
    record.status = "failed";
    record.message = e.what();
  }
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return record;
}

/// Runs `job`: reads its config, packs, keeps the packing if asked. Returns its finished row.
io::SweepRow execute(const Job& job, const fs::path& config_path, const fs::path& directory,
                     bool keep_packings) {
  io::SweepRow row = job.row;
  row.packing_fraction = std::numeric_limits<double>::quiet_NaN();
  io::PackConfig config;
  try {
    config = io::read_pack_config(config_path, job.overrides);
  } catch (const std::exception& e) {
    row.status = "failed";
    row.message = e.what();
    return row;
  }
  row.count = config.diameters.size();
  const fs::path checkpoint =
      directory / "checkpoints" / fmt::format("{}-{}.bin", job.point, job.row.sample);
  RunRecord record = run_one(config, checkpoint);
  row.status = record.status;
  row.message = record.message;
  row.seconds = record.seconds;
  if (!io::has_packing(record.status)) return row;
  row.packing_fraction = record.packing.packing_fraction;
  row.iterations = record.packing.iterations;
  if (keep_packings) {
    try {
      const fs::path run_dir = directory / "runs" / fmt::format("{}-{}", job.point, job.row.sample);
      fs::create_directories(run_dir);
      io::AtomicFileSet files;
      files.add(run_dir / "packing.csv",
                [&](std::ostream& out) { io::write_packing_csv(out, record.packing); });
      files.add(run_dir / "summary.json", [&](std::ostream& out) {
        io::write_summary_json(out, config, record.packing, record.seconds);
      });
      files.commit();
    } catch (const std::exception& e) {
      row.message = fmt::format("packing not kept: {}", e.what());
    }
  }
  return row;
}

/// Hands out the pending jobs and collects their rows; rewrites the table after each one.
/// Thread-safe.
class Scheduler {
 public:
  Scheduler(Plan& plan, bool quiet) : plan_(plan), quiet_(quiet) {}

  /// The next job to run, or nothing when all are handed out, the table cannot be written or
  /// the sweep is being interrupted (a signal here, or an interrupted run of another rank).
  std::optional<std::size_t> next() {
    std::lock_guard lock(mutex_);
    if (interrupt_flag().load() != 0) interrupted_ = true;
    if (error_ || interrupted_ || next_ == plan_.pending.size()) return std::nullopt;
    return plan_.pending[next_++];
  }

  /// Whether a run was interrupted or a signal came: the sweep stops handing out runs.
  bool interrupted() const {
    std::lock_guard lock(mutex_);
    return interrupted_ || interrupt_flag().load() != 0;
  }

  /// Records the row of job `index` and rewrites the table.
  void finish(std::size_t index, io::SweepRow row) {
    std::lock_guard lock(mutex_);
    if (row.status == "interrupted") interrupted_ = true;
    ++finished_;
    if (!io::has_packing(row.status)) ++failed_;
    if (!quiet_ || !io::has_packing(row.status)) {
      const std::string what = fmt::format("[{}/{}] {}sample {}", finished_, plan_.pending.size(),
                                           describe(row.values), row.sample);
      if (io::has_packing(row.status)) {
        fmt::print("{}: phi {:.5f} ({}, {} iterations, {:.2f} s)\n", what, row.packing_fraction,
                   row.status, row.iterations, row.seconds);
        std::fflush(stdout);
      } else {
        fmt::print(stderr, "{}: {}: {}\n", what, row.status, row.message);
      }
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

  /// "key=value, key=value " for a run's line.
  std::string describe(const std::vector<std::string>& values) const {
    std::string text;
    for (std::size_t i = 0; i < plan_.keys.size(); ++i) {
      text += fmt::format("{}{}={}", i ? ", " : "", plan_.keys[i], values[i]);
    }
    return text.empty() ? text : text + " ";
  }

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

  Plan& plan_;
  bool quiet_;
  mutable std::mutex mutex_;
  bool interrupted_ = false;
  std::size_t next_ = 0;
  std::size_t finished_ = 0;
  std::size_t failed_ = 0;
  std::exception_ptr error_;
};

/// Runs jobs from `scheduler` on this thread until none are left.
void work_locally(Scheduler& scheduler, const Plan& plan) {
  while (const auto index = scheduler.next()) {
    scheduler.finish(*index,
                     execute(plan.jobs[*index], plan.config, plan.directory, plan.keep_packings));
  }
}

/// Prints what the sweep is about to do.
void print_start(const Plan& plan, const std::string& where) {
  const std::size_t done = plan.jobs.size() - plan.pending.size();
  fmt::print("sweep: {} point{} x {} sample{} = {} runs; {} already in {}, {} to run{}\n",
             plan.points.size(), plan.points.size() == 1 ? "" : "s", plan.samples,
             plan.samples == 1 ? "" : "s", plan.jobs.size(), done,
             (plan.directory / "sweep.csv").string(), plan.pending.size(),
             plan.pending.empty() ? "" : " on " + where);
  std::fflush(stdout);
}

/// Prints the statistics of every point and the files written.
void print_end(const Plan& plan, const Scheduler& scheduler) {
  const io::SweepTable table = scheduler.table();
  for (const io::PointStatistics& p : io::sweep_statistics(table)) {
    std::string line = fmt::format("  {}", scheduler.describe(p.values));
    if (p.samples == 0) {
      line += fmt::format("no packing ({} runs)", p.runs);
    } else if (p.samples == 1) {
      line += fmt::format("phi {:.5f} (1 sample)", p.mean);
    } else {
      line += fmt::format("phi {:.5f} +- {:.5f} (standard error; std {:.5f}, {} samples)", p.mean,
                          p.standard_error, p.standard_deviation, p.samples);
    }
    fmt::print("{}\n", line);
  }
  fmt::print("  wrote             {}\n", (plan.directory / "sweep.csv").string());
  fmt::print("                    {}\n", (plan.directory / "sweep.json").string());
}

/// Prepares DIR and runs the pending jobs of `plan` on `threads` local threads while `serve`
/// hands jobs to other ranks on this thread (`where` says who runs them). Returns the exit code.
template <typename Serve>
int run_plan(Plan& plan, const SweepOptions& options, std::size_t threads, const std::string& where,
             Serve serve) {
  io::prepare_output_directory(plan.directory);
  if (!options.quiet) print_start(plan, where);
  Scheduler scheduler(plan, options.quiet);
  std::vector<std::thread> pool;
  const std::size_t local = std::min(threads, plan.pending.size());
  for (std::size_t t = 0; t < local; ++t) {
    pool.emplace_back([&] { work_locally(scheduler, plan); });
  }
  serve(scheduler);
  for (std::thread& t : pool) t.join();
  scheduler.write();
  if (scheduler.interrupted()) {
    // Finished runs are in the table; runs in flight left checkpoints; the rest never started.
    const int signal = interrupt_flag().load() != 0 ? interrupt_flag().load() : SIGTERM;
    fmt::print(stderr,
               "pebblepack: sweep interrupted by {}; finished runs are in {}, runs in flight "
               "left checkpoints in {}\n  continue with the same command: it runs what is "
               "missing and resumes those runs\n",
               signal_name(signal), (plan.directory / "sweep.csv").string(),
               (plan.directory / "checkpoints").string());
    return interrupt_exit_code(signal);
  }
  // Every run is done: no checkpoint is left, and their folder goes too if empty.
  std::error_code ignored;
  fs::remove(plan.directory / "checkpoints", ignored);
  if (!options.quiet) print_end(plan, scheduler);
  return scheduler.failed() > 0 ? EXIT_RUNS_FAILED : EXIT_OK;
}

std::size_t default_threads() {
  const unsigned hardware = std::thread::hardware_concurrency();
  return hardware > 0 ? hardware : 1;
}

/// The number of processes mpirun (or srun through PMI) started, 0 when not started so.
int launched_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* value = std::getenv(name)) return std::max(1, std::atoi(value));
  }
  return std::getenv("PMIX_RANK") ? 1 : 0;  // PMIx gives the rank only: MPI_Init tells the size
}

#ifdef PEBBLEPACK_WITH_MPI

// Rank 0 hands out the jobs on request and collects the rows (dynamic load balancing: a rank
// asks for the next job when it has finished one). Messages are byte strings.
constexpr int TAG_READY = 1;  // rank -> 0: empty (first request) or the row of its last job
constexpr int TAG_JOB = 2;    // 0 -> rank: a job, or empty for "no more jobs"

/// A byte string of numbers and length-prefixed strings, read back in the same order.
class Message {
 public:
  Message() = default;
  explicit Message(std::string bytes) : bytes_(std::move(bytes)) {}
  const std::string& bytes() const { return bytes_; }

  void put(std::uint64_t n) { bytes_.append(reinterpret_cast<const char*>(&n), sizeof n); }
  void put(double x) { bytes_.append(reinterpret_cast<const char*>(&x), sizeof x); }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    bytes_ += s;
  }
  void put(const std::vector<std::string>& list) {
    put(static_cast<std::uint64_t>(list.size()));
    for (const std::string& s : list) put(s);
  }

  std::uint64_t u64() { return raw<std::uint64_t>(); }
  double f64() { return raw<double>(); }
  std::string str() {
    const std::size_t n = u64();
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::vector<std::string> list() {
    std::vector<std::string> l(u64());
    for (std::string& s : l) s = str();
    return l;
  }

 private:
  template <typename T>
  T raw() {
    T value{};
    std::memcpy(&value, bytes_.data() + at_, sizeof value);
    at_ += sizeof value;
    return value;
  }

  std::string bytes_;
  std::size_t at_ = 0;
};

void put_row(Message& m, const io::SweepRow& row) {
  m.put(row.values);
  m.put(row.sample);
  m.put(row.seed);
  m.put(row.count);
  m.put(row.packing_fraction);
  m.put(row.iterations);
  m.put(row.seconds);
  m.put(row.status);
  m.put(row.message);
}

io::SweepRow get_row(Message& m) {
  io::SweepRow row;
  row.values = m.list();
  row.sample = m.u64();
  row.seed = m.u64();
  row.count = m.u64();
  row.packing_fraction = m.f64();
  row.iterations = m.u64();
  row.seconds = m.f64();
  row.status = m.str();
  row.message = m.str();
  return row;
}

void send(const std::string& bytes, int rank, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, rank, tag, MPI_COMM_WORLD);
}

/// Receives the message that `status` announced.
std::string receive(const MPI_Status& status) {
  int size = 0;
  MPI_Get_count(&status, MPI_BYTE, &size);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  MPI_Recv(bytes.data(), size, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return bytes;
}

/// MPI for the lifetime of the object: initialised with only the calling thread making MPI
/// calls, finalised by the destructor (also when an error unwinds).
class MpiSession {
 public:
  MpiSession() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0;
  int size_ = 1;
};

/// Rank 0: answers every rank's requests with jobs until none are left, then with "stop";
/// rows that come back go to `scheduler`. Polls, so that this thread leaves its core to the
/// local runs.
void serve_ranks(Scheduler& scheduler, const Plan& plan, int ranks) {
  int active = ranks - 1;
  while (active > 0) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, TAG_READY, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    Message request(receive(status));
    if (!request.bytes().empty()) {
      const std::size_t index = request.u64();
      scheduler.finish(index, get_row(request));
    }
    Message reply;
    if (const auto index = scheduler.next()) {
      const Job& job = plan.jobs[*index];
      reply.put(job.index);
      reply.put(job.point);
      put_row(reply, job.row);
      reply.put(job.overrides);
      reply.put(plan.config.string());
      reply.put(plan.directory.string());
      reply.put(std::uint64_t{plan.keep_packings});
    } else {
      --active;
    }
    send(reply.bytes(), status.MPI_SOURCE, TAG_JOB);
  }
}

/// Rank 0 when planning failed: tells every other rank to stop.
void stop_ranks(int ranks) {
  for (int r = 1; r < ranks; ++r) {
    MPI_Status status;
    MPI_Probe(MPI_ANY_SOURCE, TAG_READY, MPI_COMM_WORLD, &status);
    receive(status);
    send("", status.MPI_SOURCE, TAG_JOB);
  }
}

/// Ranks other than 0: ask for a job, run it, send its row with the next request.
void work_for_rank0() {
  Message result;
  while (true) {
    send(result.bytes(), 0, TAG_READY);
    MPI_Status status;
    MPI_Probe(0, TAG_JOB, MPI_COMM_WORLD, &status);
    Message m(receive(status));
    if (m.bytes().empty()) return;
    Job job;
    job.index = m.u64();
    job.point = m.u64();
    job.row = get_row(m);
    job.overrides = m.list();
    const fs::path config = m.str();
    const fs::path directory = m.str();
    const bool keep = m.u64() != 0;
    result = Message();
    result.put(job.index);
    put_row(result, execute(job, config, directory, keep));
  }
}

int run_under_mpi(const SweepOptions& options) {
  MpiSession mpi;
  if (mpi.rank() != 0) {
    work_for_rank0();
    return EXIT_OK;
  }
  Plan plan;
  try {
    plan = make_plan(options);
  } catch (...) {
    stop_ranks(mpi.size());
    throw;
  }
  // Rank 0 runs packings too (--threads of them, default 1) while its main thread serves.
  const std::size_t local = options.threads > 0 ? options.threads
                            : mpi.size() == 1   ? default_threads()
                                                : 1;
  const std::string where =
      fmt::format("{} MPI ranks ({} run{} at once on rank 0, 1 on each other)", mpi.size(), local,
                  local == 1 ? "" : "s");
  bool served = false;
  try {
    return run_plan(plan, options, local, where, [&](Scheduler& scheduler) {
      served = true;
      serve_ranks(scheduler, plan, mpi.size());
    });
  } catch (...) {
    if (!served) stop_ranks(mpi.size());
    throw;
  }
}

#endif

}  // namespace

CLI::App* add_sweep_command(CLI::App& app, SweepOptions& options) {
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run an ensemble: the cross product of varied config keys, K samples each");
  sweep->add_option("config", options.config, "TOML config file every run starts from")->required();
  sweep
      ->add_option("--vary", options.vary,
                   "A config key and its values, e.g. jodrey_tory.contraction_rate=1e-4,1e-3 "
                   "(may be repeated: the cross product is run)")
      ->type_name("SECTION.KEY=V1,V2,...")
      ->allow_extra_args(false);
  sweep
      ->add_option("--samples", options.samples,
                   "Samples per point (seeds derived from "
                   "jodrey_tory.seed)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}))
      ->required();
  sweep->add_option("-o,--output", options.output,
                    "Output directory (default: output.directory + /sweep)");
  sweep->add_option("--set", options.overrides, "Override a config key for every run")
      ->type_name("SECTION.KEY=VALUE")
      ->allow_extra_args(false);
  sweep
      ->add_option("--threads", options.threads,
                   "Local runs at once (default: the hardware threads; under mpirun: rank 0's "
                   "runs, default 1)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{4096}));
  sweep->add_flag("--keep-packings", options.keep_packings,
                  "Keep DIR/runs/<point>-<sample>/packing.csv and summary.json");
  sweep->add_flag("-q,--quiet", options.quiet, "Print nothing unless there is an error");
  sweep->footer(
      "Writes DIR/sweep.csv (one row per run) and DIR/sweep.json (mean, standard deviation and\n"
      "standard error of phi per point), rewritten after every run. Running the same command\n"
      "again runs only what is missing. Under mpirun the ranks share the runs (docs/sweep.md).\n"
      "SIGINT/SIGTERM checkpoint the runs in flight (DIR/checkpoints) and stop; the same\n"
      "command resumes them.\n"
      "Exit codes: 0 success, 1 internal error, 2 bad input, 5 some runs failed or stopped\n"
      "(their status in sweep.csv says why), 130 SIGINT, 143 SIGTERM.");
  return sweep;
}

int run_sweep(const SweepOptions& options) {
  const int ranks = launched_ranks();
#ifdef PEBBLEPACK_WITH_MPI
  if (ranks > 0) return run_under_mpi(options);
#else
  if (ranks > 1) {
    throw std::invalid_argument(
        fmt::format("sweep: started as {} MPI processes, but this pebblepack was built without MPI "
                    "(PEBBLEPACK_WITH_MPI): run it without mpirun, on local threads (--threads)",
                    ranks));
  }
#endif
  Plan plan = make_plan(options);
  const std::size_t threads = std::max<std::size_t>(
      1, std::min(options.threads > 0 ? options.threads : default_threads(), plan.pending.size()));
  return run_plan(plan, options, threads,
                  fmt::format("{} thread{}", threads, threads == 1 ? "" : "s"), [](Scheduler&) {});
}

}  // namespace pebblepack::cli
