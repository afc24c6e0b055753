// libFuzzer harness of the checkpoint reader, io::read_checkpoint (stream overload): the magic
// line, the format version, the payload size, the checksum, then every counted field. Inputs
// whose checksum fails are refused early; the harness therefore also decodes, with a matching
// checksum, the payload formed by the input's bytes after a valid header, so that the field
// decoding itself is fuzzed.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_support.h"
#include "pebblepack/io/records/checkpoint_file.h"

namespace {

std::string le(std::uint64_t v, int size) {
  std::string s;
  for (int i = 0; i < size; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
  return s;
}

/// `payload` framed as a checkpoint of format version 1 with its FNV-1a 64 checksum.
std::string framed(std::string_view payload) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (const char c : payload) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ull;
  }
  return "pebblepack checkpoint\n" + le(1, 4) + le(payload.size(), 8) + std::string(payload) +
         le(hash, 8);
}

void read(const std::string& bytes) {
  std::istringstream in(bytes);
  pebblepack::fuzz::expect_return_or_exception(
      [&] { (void)pebblepack::io::read_checkpoint(in, "fuzz.bin"); });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = pebblepack::fuzz::as_text(data, size);
  read(std::string(bytes));
  // A real checkpoint in the corpus starts with the 34-byte header: reframe what follows.
  constexpr std::size_t HEADER = 22 + 4 + 8;
  if (bytes.size() > HEADER + 8) read(framed(bytes.substr(HEADER, bytes.size() - HEADER - 8)));
  return 0;
}
