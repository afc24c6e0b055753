// Benchmark of checkpoints (never a test).
//
//   bench_checkpoint [N] [ITERATIONS] [DIR]
//
// Starts a periodic run of N equal spheres (default 10^6), does ITERATIONS iterations (default
// 10^5), then times what a checkpoint costs: JodreyTory::checkpoint(), the atomic write of
// DIR/checkpoint.bin (default /tmp), reading it back and restoring an engine from it; prints the
// file's size per sphere. The time between checkpoints is output.checkpoint_seconds, so the cost
// per second of run is (checkpoint + write) / checkpoint_seconds.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/io/records/checkpoint_file.h"
#include "pebblepack/packing/jodrey_tory.h"

namespace {

double seconds_of(const std::function<void()>& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pebblepack;
  const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1000000;
  const std::uint64_t iterations = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 100000;
  const std::filesystem::path dir = argc > 3 ? argv[3] : "/tmp";
  const std::filesystem::path file = dir / "bench_checkpoint.bin";

  const geometry::PeriodicBox box;
  const std::vector<double> diameters(n, 1.0);
  packing::JodreyToryParameters parameters;
  parameters.contraction_rate = 1e-3;
  double start_seconds = 0.0;
  std::unique_ptr<packing::JodreyTory> engine;
  start_seconds = seconds_of([&] {
    engine = std::make_unique<packing::JodreyTory>(box, diameters, parameters);
  });
  const double run_seconds = seconds_of([&] {
    for (std::uint64_t i = 0; i < iterations && engine->step(); ++i) {
    }
  });
  packing::JodreyToryCheckpoint checkpoint;
  const double take = seconds_of([&] { checkpoint = engine->checkpoint(); });
  const double write = seconds_of([&] { io::write_checkpoint_file(file, checkpoint); });
  const auto bytes = std::filesystem::file_size(file);
  packing::JodreyToryCheckpoint read;
  const double read_seconds = seconds_of([&] { read = io::read_checkpoint_file(file); });
  const double restore = seconds_of([&] {
    engine = std::make_unique<packing::JodreyTory>(box, diameters, parameters, read);
  });
  std::filesystem::remove(file);
  std::printf("N = %zu, %llu iterations (%.2f s; engine start %.2f s)\n", n,
              static_cast<unsigned long long>(iterations), run_seconds, start_seconds);
  std::printf("checkpoint()  %8.3f s\n", take);
  std::printf("write         %8.3f s  (%.1f MB, %.1f bytes per sphere)\n", write,
              static_cast<double>(bytes) / 1e6, static_cast<double>(bytes) / static_cast<double>(n));
  std::printf("read          %8.3f s\n", read_seconds);
  std::printf("restore       %8.3f s  (engine from the checkpoint: grids, lists, keys)\n", restore);
  return 0;
}
