// Whole-run benchmark of the Jodrey-Tory engine in a periodic box (never a test).
//
//   bench_pack [--mono N DELTA]... [--binary N DELTA RATIO PHI_L]... [--seed S] [--skin F]
//              [--repeat K] [--walled]
//
// --walled packs in a walled unit cube instead of the periodic box: wide size ratios need
// about 10^6 spheres before the largest fit a periodic box (its edge must exceed twice their
// contact range), while walls allow any N.
//
// For each case: iterations, ns per iteration, wall time, peak memory per sphere, final phi and
// a hash of the final centres (FNV-1a of their bytes: equal hashes, same trajectory).
// With --repeat K each case runs K times and the line gives the median wall time (this machine's
// timings vary by some 20 % from run to run).
// Peak memory is the growth of the process's peak resident set over its value before the case,
// so run one large case per process for a clean figure (bench/run_benchmarks.sh does).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "pebblepack/geometry/box.h"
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

/// FNV-1a over the bytes of the centres.
std::uint64_t centre_hash(const std::vector<pebblepack::core::Vec3>& centres) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& c : centres) {
    for (int a = 0; a < 3; ++a) {
      unsigned char bytes[sizeof(double)];
      const double v = c[a];
      std::memcpy(bytes, &v, sizeof v);
      for (const unsigned char byte : bytes) h = (h ^ byte) * 1099511628211ull;
    }
  }
  return h;
}

void run_case(const Case& c, std::uint64_t seed, double skin, int repeat, bool walled) {
  using namespace pebblepack;
  const long rss_before = peak_rss_kib();
  packing::JodreyToryParameters parameters;
  parameters.contraction_rate = c.delta;
  parameters.seed = seed;
  if (skin > 0.0) parameters.verlet_skin = skin;
  std::vector<double> times;
  packing::Packing result;
  for (int r = 0; r < repeat; ++r) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<double> diameters = c.diameters;
    if (walled) {
      // The largest sphere of diameter 1 fits the unit cube; only the ratios matter.
      const double largest = *std::max_element(diameters.begin(), diameters.end());
      for (double& d : diameters) d /= largest;
    }
    const geometry::PeriodicBox periodic;
    const geometry::Box cube({1.0, 1.0, 1.0});
    packing::JodreyTory engine(walled ? static_cast<const geometry::Container&>(cube) : periodic,
                               diameters, parameters);
    result = engine.run();
    times.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  const double seconds = times[times.size() / 2];
  const long rss_after = peak_rss_kib();
  const double n = static_cast<double>(c.diameters.size());
  std::printf(
      "%-28s N=%-8zu delta=%-7.0e iterations=%-11llu ns/iter=%-7.1f wall=%-8.2fs "
      "peak_bytes/sphere=%-6.0f phi=%.4f hash=%016llx\n",
      c.label.c_str(), c.diameters.size(), c.delta,
      static_cast<unsigned long long>(result.iterations),
      seconds * 1e9 / static_cast<double>(result.iterations), seconds,
      static_cast<double>(rss_after - rss_before) * 1024.0 / n, result.packing_fraction,
      static_cast<unsigned long long>(centre_hash(result.centres)));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<Case> cases;
  std::uint64_t seed = 1;
  double skin = 0.0;
  int repeat = 1;
  bool walled = false;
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
    } else if (arg == "--walled") {
      walled = true;
    } else if (arg == "--repeat" && a + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++a]));
    } else if (arg == "--skin" && a + 1 < argc) {
      skin = std::strtod(argv[++a], nullptr);
    } else if (arg == "--seed" && a + 1 < argc) {
      seed = std::strtoull(argv[++a], nullptr, 10);
    } else {
      std::fprintf(stderr,
                   "usage: bench_pack [--mono N DELTA]... [--binary N DELTA RATIO PHI_L]... "
                   "[--seed S] [--skin FRACTION] [--repeat K] [--walled]\n");
      return 2;
    }
  }
  for (const Case& c : cases) run_case(c, seed, skin, repeat, walled);
  return 0;
}
