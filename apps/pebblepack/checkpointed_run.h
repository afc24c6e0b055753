#pragma once

#include <filesystem>

#include "pebblepack/core/progress.h"
#include "pebblepack/io/config.h"
#include "pebblepack/packing/jodrey_tory.h"
#include "pebblepack/packing/run_control.h"

namespace pebblepack::cli {

/// Writes `engine`'s checkpoint to `path` atomically (creating its folder if missing).
void write_checkpoint(const packing::JodreyTory& engine, const std::filesystem::path& path);

/// Steps `engine` as `config` asks — its run limits, a checkpoint into `checkpoint` every
/// output.checkpoint_seconds — until it finishes, a limit is reached or SIGINT/SIGTERM comes
/// (interrupt_flag). A run that ends early writes a last checkpoint, so that it can go on.
/// `observer` (may be null) receives progress reports. The one run loop of `pack` and `sweep`.
packing::RunEnd run_with_checkpoints(packing::JodreyTory& engine, const io::PackConfig& config,
                                     const std::filesystem::path& checkpoint,
                                     core::ProgressObserver* observer);

}  // namespace pebblepack::cli
