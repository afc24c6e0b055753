// Whole-run benchmark of the Jodrey-Tory engine in a periodic box (never a test).
//
//   bench_pack [--mono N DELTA]... [--binary N DELTA RATIO PHI_L]... [--seed S] [--skin F]
//
// For each case: iterations, ns per iteration, wall time, peak memory per sphere, final phi.
// Peak memory is the growth of the process's peak resident set over its value before the case,
// so run one large case per process for a clean figure (bench/run_benchmarks.sh does).
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/packing/jodrey_tory.h"
#include "pebblepack/psd/size_distribution.h"

namespace {

long peak_rss_kib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

struct Case {
  std::string label;
  std::vector<double> diameters;
  double delta;
};

void run_case(const Case& c, std::uint64_t seed, double skin) {
  using namespace pebblepack;
  const long rss_before = peak_rss_kib();
  const auto start = std::chrono::steady_clock::now();
  packing::JodreyToryParameters parameters;
  parameters.contraction_rate = c.delta;
  parameters.seed = seed;
  if (skin > 0.0) parameters.verlet_skin = skin;
  packing::JodreyTory engine(geometry::PeriodicBox(), c.diameters, parameters);
  const packing::Packing result = engine.run();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const long rss_after = peak_rss_kib();
  const double n = static_cast<double>(c.diameters.size());
  std::printf("%-28s N=%-8zu delta=%-7.0e iterations=%-11llu ns/iter=%-7.1f wall=%-8.2fs "
              "peak_bytes/sphere=%-6.0f phi=%.4f\n",
              c.label.c_str(), c.diameters.size(), c.delta,
              static_cast<unsigned long long>(result.iterations),
              seconds * 1e9 / static_cast<double>(result.iterations), seconds,
              static_cast<double>(rss_after - rss_before) * 1024.0 / n, result.packing_fraction);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<Case> cases;
  std::uint64_t seed = 1;
  double skin = 0.0;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--mono" && a + 2 < argc) {
      const auto n = std::strtoull(argv[a + 1], nullptr, 10);
      const double delta = std::strtod(argv[a + 2], nullptr);
      cases.push_back({"equal", pebblepack::psd::equal_diameters(n, 1.0), delta});
      a += 2;
    } else if (arg == "--binary" && a + 4 < argc) {
      const auto n = std::strtoull(argv[a + 1], nullptr, 10);
      const double delta = std::strtod(argv[a + 2], nullptr);
      const double ratio = std::strtod(argv[a + 3], nullptr);
      const double phi_l = std::strtod(argv[a + 4], nullptr);
      cases.push_back({"binary ratio " + std::string(argv[a + 3]) + " phiL " + argv[a + 4],
                       pebblepack::psd::binary_diameters(n, ratio, 1.0, phi_l), delta});
      a += 4;
    } else if (arg == "--skin" && a + 1 < argc) {
      skin = std::strtod(argv[++a], nullptr);
    } else if (arg == "--seed" && a + 1 < argc) {
      seed = std::strtoull(argv[++a], nullptr, 10);
    } else {
      std::fprintf(stderr,
                   "usage: bench_pack [--mono N DELTA]... [--binary N DELTA RATIO PHI_L]... "
                   "[--seed S] [--skin FRACTION]\n");
      return 2;
    }
  }
  for (const Case& c : cases) run_case(c, seed, skin);
  return 0;
}
