#include "json_writer.h"

#include <numbers>

#include "pebblepack/geometry/shapes.h"

namespace pebblepack::io::detail {

std::vector<std::string> periodic_names(const geometry::Container& container) {
  std::vector<std::string> names;
  const std::array<bool, 3> axes = container.periodic_axes();
  for (std::size_t i = 0; i < 3; ++i) {
    if (axes[i]) names.emplace_back(1, static_cast<char>('x' + i));
  }
  return names;
}

void write_container(JsonWriter& json, const geometry::Container& c,
                     const ContainerConfig& config, const core::Vec3* box_edges) {
  json.key("container");
  json.begin_object();
  json.member("shape", c.shape());
  if (c.scales_with_packing()) {
    const core::Vec3 e = box_edges ? *box_edges : c.bounding_box().extent();
    json.member("box_edges", std::vector<double>{e.x, e.y, e.z});
    json.end_object();
    return;
  }
  geometry::visit(
      c, [](const geometry::PeriodicBox&) {},  // a box at fixed edges: its volume only
      [&](const geometry::Box& box) {
        json.member("size", std::vector<double>{box.edges().x, box.edges().y, box.edges().z});
        json.member("periodic", periodic_names(c));
      },
      [&](const geometry::Cylinder& cylinder) {
        json.member("radius", cylinder.radius());
        json.member("height", cylinder.height());
        json.member("periodic", periodic_names(c));
      },
      [&](const geometry::Annulus& annulus) {
        json.member("inner_radius", annulus.inner_radius());
        json.member("outer_radius", annulus.outer_radius());
        json.member("height", annulus.height());
        json.member("periodic", periodic_names(c));
      },
      [&](const geometry::SphericalContainer& sphere) { json.member("radius", sphere.radius()); },
      [&](const geometry::TriangleMesh& mesh) {
        json.member("file", config.file.string());
        json.member("scale", config.scale);
        json.member("faces", static_cast<std::uint64_t>(mesh.faces().size()));
      },
      [&](const geometry::ConicalCylinder& vessel) {
        json.member("radius", vessel.radius());
        json.member("height", vessel.height());
        // In degrees, as the config gives it.
        json.member("cone_half_angle", vessel.cone_half_angle() * 180.0 / std::numbers::pi);
        json.member("outlet_radius", vessel.outlet_radius());
        json.member("cone_height", vessel.cone_height());
      });
  json.member("volume", c.volume());
  json.end_object();
}

}  // namespace pebblepack::io::detail
