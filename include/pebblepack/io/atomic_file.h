#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <vector>

namespace pebblepack::io {

/// Writes a set of files so that none of them ever exists half-written: each is written to a
/// temporary file in its target's folder and forced to the disk (fsync), and commit() renames all
/// of them into place and then syncs their folders, so that neither a killed process nor a power
/// loss leaves a part of a file under a target's name (docs/reliability.md). Temporaries not
/// committed are removed by the destructor.
class AtomicFileSet {
 public:
  /// A content writer: fills the stream with the file's content.
  using Writer = std::function<void(std::ostream&)>;

  AtomicFileSet() = default;
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;
  /// Removes every temporary that was not committed.
  ~AtomicFileSet();

  /// Writes `target`'s content with `write` into a new temporary beside `target` and syncs it to
  /// the disk. Throws std::filesystem::filesystem_error if the temporary cannot be written.
  void add(const std::filesystem::path& target, const Writer& write);
  /// Renames every temporary onto its target, then syncs the targets' folders (best effort: a
  /// file system that cannot sync a folder is not an error); if one rename fails, the targets
  /// already renamed are removed again and the error is rethrown.
  void commit();

 private:
  struct Entry {
    std::filesystem::path target;
    std::filesystem::path temporary;
  };
  std::vector<Entry> entries_;
};

/// Writes one file atomically: temporary file in the same folder, then rename.
void write_file_atomically(const std::filesystem::path& target, const AtomicFileSet::Writer& write);

/// Removes from `directory` the temporaries (".NAME.PID.N.tmp") that processes no longer running
/// left behind, e.g. when killed while writing; returns how many. Never throws.
std::size_t remove_stale_temporaries(const std::filesystem::path& directory) noexcept;

/// An output directory checked by prepare_output_directory.
struct OutputDirectory {
  std::filesystem::path path;                  ///< the directory
  std::vector<std::filesystem::path> created;  ///< folders created for it, deepest first
};

/// Makes sure `directory` exists (creating it and its parents if missing) and can be written to
/// (writes and removes a probe file). Throws std::invalid_argument
/// "output.directory '...': cannot write (reason)"; folders it created are removed again then.
OutputDirectory prepare_output_directory(const std::filesystem::path& directory);

/// Removes the folders that prepare_output_directory created, deepest first, as long as they are
/// empty; never throws.
void remove_created_directories(const OutputDirectory& directory) noexcept;

}  // namespace pebblepack::io
