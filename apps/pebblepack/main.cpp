// pebblepack command line: parse, build the configuration, call the library, report.

#include <algorithm>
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

#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/io/atomic_file.h"
#include "pebblepack/io/config.h"
#include "pebblepack/io/packing_csv.h"
#include "pebblepack/io/summary_json.h"
#include "pebblepack/packing/jodrey_tory.h"
#include "progress_bar.h"

namespace {

using namespace pebblepack;
namespace fs = std::filesystem;

/// Exit codes: success, internal error, bad input (config, files, command line).
constexpr int EXIT_OK = 0;
constexpr int EXIT_INTERNAL = 1;
constexpr int EXIT_BAD_INPUT = 2;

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
      "Exit codes: 0 success, 1 internal error, 2 bad input (config, files, command line).");
  return pack;
}

void print_summary(const packing::Packing& result, double wall_seconds,
                   const std::vector<fs::path>& outputs) {
  const core::Vec3& e = result.box_edges;
  const std::string edges = e.x == e.y && e.y == e.z
                                ? fmt::format("{:.6g} (cube)", e.x)
                                : fmt::format("{:.6g} x {:.6g} x {:.6g}", e.x, e.y, e.z);
  fmt::print("packed {} spheres in a periodic box\n", result.centres.size());
  fmt::print("  packing fraction  {:.5f}\n", result.packing_fraction);
  fmt::print("  iterations        {}\n", result.iterations);
  fmt::print("  wall time         {:.3f} s\n", wall_seconds);
  fmt::print("  box edge          {}\n", edges);
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    fmt::print("  {}{}\n", i == 0 ? "wrote             " : "                  ",
               outputs[i].string());
  }
}

int run_pack(const PackOptions& options) {
  io::PackConfig config = io::read_pack_config(options.config, options.overrides);
  if (!options.output.empty()) config.output_directory = options.output;
  const io::OutputDirectory directory = io::prepare_output_directory(config.output_directory);
  try {
    // The engine works at unit edges; the final edges follow from the packing (DESIGN.md 1).
    const geometry::PeriodicBox box;
    packing::JodreyTory engine(box, config.diameters, config.jodrey_tory);
    cli::ProgressBar progress(cli::ProgressBar::wanted(options.quiet));
    const auto start = std::chrono::steady_clock::now();
    const packing::Packing result = engine.run(&progress);
    const double wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.finish();

    const fs::path csv = config.output_directory / "packing.csv";
    const fs::path summary = config.output_directory / "summary.json";
    io::AtomicFileSet files;
    files.add(csv, [&](std::ostream& out) { io::write_packing_csv(out, result); });
    files.add(summary, [&](std::ostream& out) {
      io::write_summary_json(out, config, result, wall_seconds);
    });
    files.commit();
    if (!options.quiet) print_summary(result, wall_seconds, {csv, summary});
  } catch (...) {
    io::remove_created_directories(directory);
    throw;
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
                        fmt::format("not enough memory for this run: particles.count needs about "
                                    "{} bytes per sphere; give fewer spheres",
                                    packing::JodreyTory::BYTES_PER_SPHERE));
  } catch (const std::exception& e) {
    return report_error(EXIT_INTERNAL, fmt::format("internal error: {}", e.what()));
  }
}
