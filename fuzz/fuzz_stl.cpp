// libFuzzer harness of the STL reader, io::read_stl (stream overload): ASCII and binary STL
// told apart by content, vertex merging, then the TriangleMesh checks (closed, manifold,
// consistently oriented, non-degenerate) and the mesh's set-up (clearance grid, inradius). A
// mesh that is accepted is also queried: volume, bounding box, signed distance and push_inside
// at a few points.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_support.h"
#include "pebblepack/core/vec3.h"
#include "pebblepack/geometry/triangle_mesh.h"
#include "pebblepack/io/formats/stl_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using pebblepack::core::Vec3;
  std::istringstream in(std::string(pebblepack::fuzz::as_text(data, size)), std::ios::binary);
  pebblepack::fuzz::expect_return_or_exception([&] {
    const pebblepack::geometry::TriangleMesh mesh = pebblepack::io::read_stl(in, "fuzz.stl");
    (void)mesh.volume();
    (void)mesh.inradius();
    const auto box = mesh.bounding_box();
    const Vec3 centre = 0.5 * (box.lower + box.upper);
    for (const Vec3& p : {centre, box.lower, box.upper, mesh.vertices().front()}) {
      Vec3 normal;
      (void)mesh.signed_distance(p, &normal);
      (void)mesh.push_inside(p, 0.25 * mesh.inradius());
    }
  });
  return 0;
}
