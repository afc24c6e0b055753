#include "pebblepack/io/atomic_file.h"

#include <algorithm>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include <fmt/format.h>

namespace pebblepack::io {

namespace fs = std::filesystem;

namespace {

std::error_code last_error() { return {errno, std::generic_category()}; }

/// Creates a new, empty file beside `target` with a name no other writer uses (O_EXCL), so that
/// two runs writing into the same folder never share a temporary. Hidden names keep temporaries
/// out of `ls` while they exist.
fs::path create_temporary(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  const fs::path folder = target.parent_path();
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string name = fmt::format(".{}.{}.{}.tmp", target.filename().string(),
                                         static_cast<long>(::getpid()), counter++);
    const fs::path temporary = folder / name;
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return temporary;
    }
    if (errno != EEXIST) {
      throw fs::filesystem_error("cannot create a temporary file for", target, last_error());
    }
  }
  throw fs::filesystem_error("cannot create a temporary file for", target,
                             std::make_error_code(std::errc::file_exists));
}

/// Forces the contents of the file `path` to the disk (fsync): a file renamed into place after
/// this survives a power loss with its bytes, not only its name.
void sync_file(const fs::path& path, const fs::path& target) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw fs::filesystem_error("cannot write", target, last_error());
  const bool synced = ::fsync(fd) == 0;
  const std::error_code error = last_error();
  ::close(fd);
  if (!synced) throw fs::filesystem_error("cannot write", target, error);
}

/// Forces the folder `directory`'s entries (the renames into it) to the disk. Best effort: the
/// files are in place whatever it says, and some file systems cannot sync a folder.
void sync_directory(const fs::path& directory) noexcept {
  const int fd = ::open(directory.empty() ? "." : directory.c_str(),
                        O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

void remove_quietly(const fs::path& path) noexcept {
  std::error_code ignored;
  fs::remove(path, ignored);
}

}  // namespace

std::size_t remove_stale_temporaries(const fs::path& directory) noexcept {
  std::size_t removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(directory, ec), end; !ec && it != end; it.increment(ec)) {
    // ".NAME.PID.N.tmp", as create_temporary names them.
    const std::string name = it->path().filename().string();
    if (name.size() < 8 || name[0] != '.' || !name.ends_with(".tmp")) continue;
    const std::string stem = name.substr(0, name.size() - 4);
    const std::size_t counter_dot = stem.rfind('.');
    if (counter_dot == std::string::npos || counter_dot == 0) continue;
    const std::size_t pid_dot = stem.rfind('.', counter_dot - 1);
    if (pid_dot == std::string::npos || pid_dot == 0) continue;
    const std::string pid_text = stem.substr(pid_dot + 1, counter_dot - pid_dot - 1);
    if (pid_text.empty() || pid_text.size() > 9 ||
        pid_text.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    const long pid = std::stol(pid_text);
    if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // still running
    std::error_code ignored;
    if (fs::remove(it->path(), ignored)) ++removed;
  }
  return removed;
}

AtomicFileSet::~AtomicFileSet() {
  for (const Entry& entry : entries_) remove_quietly(entry.temporary);
}

void AtomicFileSet::add(const fs::path& target, const Writer& write) {
  const fs::path temporary = create_temporary(target);
  entries_.push_back({target, temporary});
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out) throw fs::filesystem_error("cannot open for writing", temporary, last_error());
  write(out);
  out.flush();
  if (!out) throw fs::filesystem_error("cannot write", target, last_error());
  out.close();
  if (out.fail()) throw fs::filesystem_error("cannot write", target, last_error());
  sync_file(temporary, target);
}

void AtomicFileSet::commit() {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    std::error_code ec;
    fs::rename(entries_[i].temporary, entries_[i].target, ec);
    if (ec) {
      // Undo the renames already done so the set stays all-or-nothing.
      for (std::size_t j = 0; j < i; ++j) remove_quietly(entries_[j].target);
      const fs::path target = entries_[i].target;
      for (std::size_t j = i; j < entries_.size(); ++j) remove_quietly(entries_[j].temporary);
      entries_.clear();
      throw fs::filesystem_error("cannot move the finished file into place", target, ec);
    }
  }
  // The renames themselves reach the disk with their folders.
  std::vector<fs::path> folders;
  for (const Entry& entry : entries_) {
    const fs::path folder = entry.target.parent_path();
    if (std::find(folders.begin(), folders.end(), folder) == folders.end()) {
      folders.push_back(folder);
    }
  }
  for (const fs::path& folder : folders) sync_directory(folder);
  entries_.clear();
}

void write_file_atomically(const fs::path& target, const AtomicFileSet::Writer& write) {
  AtomicFileSet files;
  files.add(target, write);
  files.commit();
}

OutputDirectory prepare_output_directory(const fs::path& directory) {
  OutputDirectory result{directory, {}};
  const auto fail = [&](const std::string& reason) {
    remove_created_directories(result);
    throw std::invalid_argument(
        fmt::format("output.directory '{}': cannot write ({})", directory.string(), reason));
  };
  if (directory.empty()) fail("empty path");

  // Remember which folders do not exist yet, so that a failed run can remove exactly those.
  std::error_code ec;
  std::vector<fs::path> missing;
  fs::path normal = directory.lexically_normal();
  if (!normal.has_filename() && normal.has_relative_path()) normal = normal.parent_path();
  for (fs::path p = normal; !p.empty(); p = p.parent_path()) {
    const fs::file_status status = fs::symlink_status(p, ec);
    if (status.type() != fs::file_type::not_found) break;
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (!fs::create_directory(*it, ec) && ec) fail(ec.message());
    result.created.insert(result.created.begin(), *it);
  }
  if (!fs::is_directory(directory, ec)) {
    fail(ec ? ec.message() : std::string("not a directory"));
  }

  const fs::path probe =
      directory / fmt::format(".pebblepack-probe.{}", static_cast<long>(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(last_error().message());
  const char byte = '\n';
  const bool written = ::write(fd, &byte, 1) == 1;
  const std::error_code write_error = last_error();
  ::close(fd);
  remove_quietly(probe);
  if (!written) fail(write_error.message());
  return result;
}

void remove_created_directories(const OutputDirectory& directory) noexcept {
  for (const fs::path& folder : directory.created) {
    std::error_code ec;
    if (!fs::is_directory(folder, ec) || !fs::is_empty(folder, ec) || ec) return;
    fs::remove(folder, ec);
    if (ec) return;
  }
}

}  // namespace pebblepack::io
