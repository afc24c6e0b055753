// libFuzzer harness of the small text readers, the first byte choosing one (its value modulo
// 4) and the rest the reader's input:
//   0  io::read_xyzr_text      plain `x y z r` text (Yade's format)
//   1  io::read_diameters      a diameters file (one a line, or CSV with a diameter/r column)
//   2  io::read_sieve_table    a sieve table (diameter, fraction_passing/percent_passing)
//   3  io::read_summary_box_edges  summary.json's box_edges (path-based: written to a file in
//                              a private scratch folder first)

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "pebblepack/io/config/diameters_file.h"
#include "pebblepack/io/config/sieve_table.h"
#include "pebblepack/io/records/summary_json.h"
#include "pebblepack/io/formats/xyzr_text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace io = pebblepack::io;
  if (size == 0) return 0;
  const std::string_view text = pebblepack::fuzz::as_text(data + 1, size - 1);
  pebblepack::fuzz::expect_return_or_exception([&] {
    std::istringstream in{std::string(text)};
    switch (data[0] % 4) {
      case 0:
        (void)io::read_xyzr_text(in, "fuzz.txt");
        break;
      case 1:
        (void)io::read_diameters(in, "fuzz.txt");
        break;
      case 2:
        (void)io::read_sieve_table(in, "fuzz.csv");
        break;
      default:
        (void)io::read_summary_box_edges(
            pebblepack::fuzz::write_scratch_file("summary.json", text));
        break;
    }
  });
  return 0;
}
