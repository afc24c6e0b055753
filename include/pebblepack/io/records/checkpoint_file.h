#pragma once

#include <filesystem>
#include <istream>
#include <ostream>
#include <string>

#include "pebblepack/packing/checkpoint.h"

namespace pebblepack::io {

/// The checkpoint's name in a pack output directory (docs/reliability.md).
inline constexpr const char* CHECKPOINT_FILE_NAME = "checkpoint.bin";

/// Writes `checkpoint` in the binary checkpoint format: a magic line, the format version, the
/// payload's size, the payload (little-endian integers and IEEE doubles, counted arrays) and its
/// FNV-1a 64-bit checksum.
void write_checkpoint(std::ostream& out, const packing::JodreyToryCheckpoint& checkpoint);

/// Writes `path` atomically (a temporary beside it, then a rename): a process killed at any
/// moment leaves either the previous checkpoint or the new one, never a part of one.
void write_checkpoint_file(const std::filesystem::path& path,
                           const packing::JodreyToryCheckpoint& checkpoint);

/// Reads a checkpoint; `name` names the source in messages. Throws std::invalid_argument
/// ("checkpoint 'NAME': ...") for anything but a complete, intact checkpoint of this format
/// version: not a checkpoint, another version, truncated, a checksum mismatch, counts that the
/// file cannot hold. Reads at most what the stream holds; never allocates more than that.
packing::JodreyToryCheckpoint read_checkpoint(std::istream& in, const std::string& name);

/// read_checkpoint of the file `path`; a missing or unreadable file is std::invalid_argument
/// naming it too.
packing::JodreyToryCheckpoint read_checkpoint_file(const std::filesystem::path& path);

}  // namespace pebblepack::io
