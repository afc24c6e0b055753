#include "figures.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <fmt/format.h>

extern char** environ;

namespace pebblepack::cli {

namespace {

/// Debian's interpreter, which has python3-matplotlib (a python3 first on PATH may not).
constexpr const char* PYTHON = "/usr/bin/python3";

}  // namespace

std::string draw_figures(const std::filesystem::path& directory) {
  if (access(PYTHON, X_OK) != 0) {
    return fmt::format("{} not found (scripts/setup.sh installs it)", PYTHON);
  }
  // The package is found in the source tree the executable was built from.
  std::string python_path = "PYTHONPATH=" PEBBLEPACK_PYTHON_DIR;
  std::vector<std::string> environment;
  for (char** e = environ; *e; ++e) {
    if (std::strncmp(*e, "PYTHONPATH=", 11) == 0) {
      python_path += fmt::format(":{}", *e + 11);
    } else {
      environment.emplace_back(*e);
    }
  }
  environment.push_back(python_path);
  std::vector<char*> envp;
  for (std::string& e : environment) envp.push_back(e.data());
  envp.push_back(nullptr);

  std::string dir = directory.string();
  std::vector<std::string> args = {PYTHON, "-m", "pebblepack.figures", dir};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  pid_t pid = 0;
  if (const int rc = posix_spawn(&pid, PYTHON, nullptr, nullptr, argv.data(), envp.data());
      rc != 0) {
    return fmt::format("cannot run {} ({})", PYTHON, std::strerror(rc));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return fmt::format("waiting for {}: {}", PYTHON, std::strerror(errno));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {};
  return fmt::format("{} -m pebblepack.figures exited with status {} (its message is above)",
                     PYTHON, WIFEXITED(status) ? WEXITSTATUS(status) : -1);
}

}  // namespace pebblepack::cli
