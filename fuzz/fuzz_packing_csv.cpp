// libFuzzer harness of the packing CSV reader, io::read_packing_csv (stream overload): the
// header's columns found by name (x, y, z, r or diameter, optional id), then every row.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_support.h"
#include "pebblepack/io/formats/packing_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(pebblepack::fuzz::as_text(data, size)));
  pebblepack::fuzz::expect_return_or_exception(
      [&] { (void)pebblepack::io::read_packing_csv(in, "fuzz.csv"); });
  return 0;
}
