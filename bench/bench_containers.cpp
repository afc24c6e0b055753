// Whole-run benchmark of the Jodrey-Tory engine in rigid containers (never a test).
//
//   bench_containers [--repeat K]
//
// Cases: the paper's X-ray cylinder (N = 8421, delta = 3.5e-4, target phi 0.617); an analytic
// cylinder against the faceted STL cylinder of examples/meshes at the same settings; the
// annulus and the slab of examples/. For each: iterations, ns per iteration, wall time (median
// of K runs; this machine's timings vary by some 20 % from run to run), final phi and status.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "pebblepack/geometry/annulus.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/io/formats/stl_reader.h"
#include "pebblepack/packing/jodrey_tory.h"

namespace {

using namespace pebblepack;

struct Case {
  std::string label;
  std::shared_ptr<const geometry::Container> container;
  double diameter;
  double packing_fraction;  ///< gives N; also the target if `target`
  double delta;
  bool target;
};

void run_case(const Case& c, int repeat) {
  const double v = std::numbers::pi / 6.0 * std::pow(c.diameter, 3);
  // N as the config's particles.packing_fraction gives it: rounded down (8421 for the paper).
  const auto n = static_cast<std::size_t>(
      std::floor(c.packing_fraction * c.container->volume() / v * (1.0 + 1e-12)));
  packing::JodreyToryParameters parameters;
  parameters.contraction_rate = c.delta;
  parameters.seed = 1;
  if (c.target) parameters.target_packing_fraction = c.packing_fraction;
  std::vector<double> times;
  packing::Packing result;
  for (int r = 0; r < repeat; ++r) {
    const auto start = std::chrono::steady_clock::now();
    packing::JodreyTory engine(*c.container, std::vector<double>(n, c.diameter), parameters);
    result = engine.run();
    times.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  const double seconds = times[times.size() / 2];
  std::printf("%-34s N=%-6zu delta=%-7.1e iterations=%-9llu ns/iter=%-6.0f wall=%-6.2fs phi=%.5f %s\n",
              c.label.c_str(), n, c.delta, static_cast<unsigned long long>(result.iterations),
              seconds * 1e9 / static_cast<double>(result.iterations), seconds,
              result.packing_fraction, packing::to_string(result.status).c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 1;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--repeat" && a + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++a]));
    } else {
      std::fprintf(stderr, "usage: bench_containers [--repeat K]\n");
      return 2;
    }
  }
  const std::string meshes = std::string(PEBBLEPACK_SOURCE_DIR) + "/examples/meshes/";
  const auto stl_cylinder = std::make_shared<geometry::TriangleMesh>(
      io::read_stl(meshes + "faceted_cylinder.stl", 1e-3));
  const std::vector<Case> cases = {
      {"paper X-ray cylinder (target)", std::make_shared<geometry::Cylinder>(24.45e-3, 46.3e-3),
       2.3e-3, 0.617, 3.5e-4, true},
      {"cylinder R10 H20 mm, analytic", std::make_shared<geometry::Cylinder>(10e-3, 20e-3), 1.5e-3,
       0.58, 3.5e-4, false},
      {"cylinder R10 H20 mm, STL 128 facets", stl_cylinder, 1.5e-3, 0.58, 3.5e-4, false},
      {"annulus 10-24 mm, H30 mm (target)",
       std::make_shared<geometry::Annulus>(10e-3, 24e-3, 30e-3), 2e-3, 0.59, 1e-3, true},
      {"slab 40x40x12 mm, periodic x y",
       std::make_shared<geometry::Box>(core::Vec3{40e-3, 40e-3, 12e-3},
                                       std::array<bool, 3>{true, true, false}),
       2e-3, 0.6, 1e-3, false},
  };
  for (const Case& c : cases) run_case(c, repeat);
}
