#pragma once

// Helpers shared by the libFuzzer harnesses (fuzz/): a private scratch folder and the rule
// that a reader either returns or throws a std::exception. Anything else (a crash, a sanitizer
// report, a leak, a hang, an escaping non-standard exception) is a bug libFuzzer reports.

#include <stdlib.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace pebblepack::fuzz {

/// A folder of this process's own under the system temporary folder, made on first use and
/// removed at exit, so that a harness never reads or writes the project's files by accident.
inline const std::filesystem::path& scratch_dir() {
  struct Dir {
    std::filesystem::path path;
    Dir() {
      std::string pattern =
          (std::filesystem::temp_directory_path() / "pebblepack-fuzz-XXXXXX").string();
      if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
      path = pattern;
    }
    ~Dir() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Dir dir;
  return dir.path;
}

/// Writes `bytes` to `name` inside scratch_dir() (creating folders) and returns the path.
inline std::filesystem::path write_scratch_file(const std::filesystem::path& name,
                                                std::string_view bytes) {
  const std::filesystem::path file = scratch_dir() / name;
  std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + file.string());
  return file;
}

/// The fuzzer's bytes as text.
inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Runs `read`; a std::exception is an accepted answer to bad input, so it is swallowed. Any
/// other exception escapes and aborts the process, which libFuzzer reports as a crash.
template <class Read>
void expect_return_or_exception(Read&& read) {
  try {
    read();
  } catch (const std::exception&) {
  }
}

}  // namespace pebblepack::fuzz
