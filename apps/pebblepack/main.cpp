// pebblepack command line: parse, build the configuration, call the library, report.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "pebblepack/geometry/annulus.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/geometry/sphere.h"
#include "pebblepack/io/atomic_file.h"
#include "pebblepack/io/config.h"
#include "pebblepack/io/packing_csv.h"
#include "pebblepack/io/summary_json.h"
#include "pebblepack/packing/jodrey_tory.h"
#include "progress_bar.h"

namespace {

using namespace pebblepack;
namespace fs = std::filesystem;

/// Exit codes: success, internal error, bad input (config, files, command line), target packing
/// fraction not reached (the best packing found is written all the same).
constexpr int EXIT_OK = 0;
constexpr int EXIT_INTERNAL = 1;
constexpr int EXIT_BAD_INPUT = 2;
constexpr int EXIT_NOT_REACHED = 3;

struct PackOptions {
  std::string config;
  std::string output;
  std::vector<std::string> overrides;
  bool quiet = false;
};

CLI::App* add_pack_command(CLI::App& app, PackOptions& options) {
  CLI::App* pack = app.add_subcommand("pack", "Generate a Jodrey-Tory random close packing");
  pack->add_option("config", options.config, "TOML config file")->required();
  pack->add_option("-o,--output", options.output, "Output directory (overrides output.directory)");
  pack->add_option("--set", options.overrides, "Override a config key, e.g. jodrey_tory.seed=7")
      ->type_name("SECTION.KEY=VALUE")
      ->allow_extra_args(false);
  pack->add_flag("-q,--quiet", options.quiet, "Print nothing unless there is an error");
  pack->footer(
      "Writes DIR/packing.csv and DIR/summary.json. Config keys: see README.md.\n"
      "Exit codes: 0 success, 1 internal error, 2 bad input (config, files, command line),\n"
      "3 target packing fraction not reached (the best packing found is written).");
  return pack;
}

/// " (periodic in x, y)" for the periodic axes of a walled container, "" if none.
std::string periodic_note(const geometry::Container& container) {
  std::string axes;
  const std::array<bool, 3> periodic = container.periodic_axes();
  for (std::size_t i = 0; i < 3; ++i) {
    if (!periodic[i]) continue;
    if (!axes.empty()) axes += ", ";
    axes += static_cast<char>('x' + i);
  }
  return axes.empty() ? "" : fmt::format(" (periodic in {})", axes);
}

/// "a cylinder R = 0.02445, H = 0.0463" and the like.
std::string describe(const io::ContainerConfig& config) {
  const geometry::Container& c = *config.container;
  if (c.scales_with_packing()) return "a periodic box";
  if (const auto* box = dynamic_cast<const geometry::Box*>(&c)) {
    const core::Vec3& e = box->edges();
    return fmt::format("a box {:.6g} x {:.6g} x {:.6g}{}", e.x, e.y, e.z, periodic_note(c));
  }
  if (const auto* cylinder = dynamic_cast<const geometry::Cylinder*>(&c)) {
    return fmt::format("a cylinder R = {:.6g}, H = {:.6g}{}", cylinder->radius(),
                       cylinder->height(), periodic_note(c));
  }
  if (const auto* annulus = dynamic_cast<const geometry::Annulus*>(&c)) {
    return fmt::format("an annulus R_i = {:.6g}, R_o = {:.6g}, H = {:.6g}{}",
                       annulus->inner_radius(), annulus->outer_radius(), annulus->height(),
                       periodic_note(c));
  }
  if (const auto* sphere = dynamic_cast<const geometry::Sphere*>(&c)) {
    return fmt::format("a sphere R = {:.6g}", sphere->radius());
  }
  return fmt::format("the mesh '{}' (volume {:.6g})", config.file.string(), c.volume());
}

void print_summary(const io::PackConfig& config, const packing::Packing& result,
                   double wall_seconds, const std::vector<fs::path>& outputs) {
  fmt::print("packed {} spheres in {}\n", result.centres.size(), describe(config.container));
  fmt::print("  packing fraction  {:.5f}\n", result.packing_fraction);
  if (config.jodrey_tory.target_packing_fraction > 0.0) {
    fmt::print("  target            {:.6g} ({})\n", config.jodrey_tory.target_packing_fraction,
               packing::to_string(result.status));
  }
  fmt::print("  iterations        {}\n", result.iterations);
  fmt::print("  wall time         {:.3f} s\n", wall_seconds);
  if (config.container.container->scales_with_packing()) {
    const core::Vec3& e = result.box_edges;
    fmt::print("  box edge          {}\n",
               e.x == e.y && e.y == e.z ? fmt::format("{:.6g} (cube)", e.x)
                                        : fmt::format("{:.6g} x {:.6g} x {:.6g}", e.x, e.y, e.z));
  } else if (result.diameter_scale != 1.0 && !result.radii.empty()) {
    // In a fixed container the spheres come out at the size the packing reached.
    const double realised = 2.0 * *std::max_element(result.radii.begin(), result.radii.end());
    const double requested = *std::max_element(config.diameters.begin(), config.diameters.end());
    fmt::print("  largest diameter  {:.6g} (requested {:.6g}, scale {:.6g})\n", realised, requested,
               result.diameter_scale);
  }
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    fmt::print("  {}{}\n", i == 0 ? "wrote             " : "                  ",
               outputs[i].string());
  }
}

int run_pack(const PackOptions& options) {
  io::PackConfig config = io::read_pack_config(options.config, options.overrides);
  if (!options.output.empty()) config.output_directory = options.output;
  const io::OutputDirectory directory = io::prepare_output_directory(config.output_directory);
  packing::Packing result;
  try {
    // A periodic box comes at unit edges; its final edges follow from the packing (DESIGN.md 1).
    packing::JodreyTory engine(*config.container.container, config.diameters, config.jodrey_tory);
    cli::ProgressBar progress(cli::ProgressBar::wanted(options.quiet));
    const auto start = std::chrono::steady_clock::now();
    result = engine.run(&progress);
    const double wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.finish();

    // Written whatever the status: a target not reached still leaves a valid packing, the best.
    const fs::path csv = config.output_directory / "packing.csv";
    const fs::path summary = config.output_directory / "summary.json";
    io::AtomicFileSet files;
    files.add(csv, [&](std::ostream& out) { io::write_packing_csv(out, result); });
    files.add(summary, [&](std::ostream& out) {
      io::write_summary_json(out, config, result, wall_seconds);
    });
    files.commit();
    if (!options.quiet) print_summary(config, result, wall_seconds, {csv, summary});
  } catch (...) {
    io::remove_created_directories(directory);
    throw;
  }
  if (result.status == packing::PackingStatus::not_reached) {
    fmt::print(stderr,
               "pebblepack: target packing fraction {:.6g} not reached (best {:.4f} after {} "
               "iterations); lower jodrey_tory.contraction_rate or the target\n",
               config.jodrey_tory.target_packing_fraction, result.packing_fraction,
               result.iterations);
    return EXIT_NOT_REACHED;
  }
  return EXIT_OK;
}

/// Prints `message` as the one line `error: ...` on stderr and returns `code`.
int report_error(int code, std::string message) {
  std::replace(message.begin(), message.end(), '\n', ' ');
  fmt::print(stderr, "error: {}\n", message);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "pebblepack: random close packings of polydisperse spheres (Jodrey-Tory, as "
      "extended by Gan, Kamlah & Reimann 2010)",
      "pebblepack"};
  app.set_version_flag("--version", "pebblepack " PEBBLEPACK_VERSION);
  app.require_subcommand(1);
  PackOptions pack_options;
  add_pack_command(app, pack_options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    return report_error(EXIT_BAD_INPUT, e.what());
  }

  try {
    return run_pack(pack_options);
  } catch (const std::invalid_argument& e) {
    return report_error(EXIT_BAD_INPUT, e.what());
  } catch (const fs::filesystem_error& e) {
    return report_error(EXIT_BAD_INPUT, e.what());
  } catch (const std::bad_alloc&) {
    return report_error(EXIT_BAD_INPUT,
                        fmt::format("not enough memory for this run: it needs about {} bytes "
                                    "per sphere; give fewer spheres (particles.count or "
                                    "particles.packing_fraction)",
                                    packing::JodreyTory::BYTES_PER_SPHERE));
  } catch (const std::exception& e) {
    return report_error(EXIT_INTERNAL, fmt::format("internal error: {}", e.what()));
  }
}
