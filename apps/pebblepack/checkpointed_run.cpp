#include "checkpointed_run.h"

#include "pebblepack/io/checkpoint_file.h"
#include "interrupt.h"

namespace pebblepack::cli {

void write_checkpoint(const packing::JodreyTory& engine, const std::filesystem::path& path) {
  std::filesystem::create_directories(path.parent_path());
  io::write_checkpoint_file(path, engine.checkpoint());
}

packing::RunEnd run_with_checkpoints(packing::JodreyTory& engine, const io::PackConfig& config,
                                     const std::filesystem::path& checkpoint,
                                     core::ProgressObserver* observer) {
  packing::RunControl control;
  control.limits = config.limits;
  control.checkpoint_seconds = config.checkpoint_seconds;
  control.checkpoint = [&](const packing::JodreyTory& e) { write_checkpoint(e, checkpoint); };
  control.interrupt = &interrupt_flag();
  control.observer = observer;
  const packing::RunEnd end = packing::advance(engine, control);
  if (end != packing::RunEnd::finished) write_checkpoint(engine, checkpoint);
  return end;
}

}  // namespace pebblepack::cli
