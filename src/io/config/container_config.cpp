#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "pebblepack/geometry/shapes.h"
#include "pebblepack/io/config/config.h"
#include "pebblepack/io/formats/stl_reader.h"

#include "config_reader.h"

// The [container] section: the shape, its keys, and the container built from them.

namespace pebblepack::io::detail {

namespace fs = std::filesystem;

/// The registry of container shapes: a shape's config name, the keys of [container] besides
/// `shape` that it takes, and how it is built from them. (Its summary.json fields are written by
/// a visit of the shape in io/records/json_writer.cpp.)
struct ShapeSpec {
  std::string_view name;
  std::vector<std::string_view> required;
  std::vector<std::string_view> optional;
  /// Builds the container from the keys (checked present and known) into `c.container`.
  void (ConfigReader::*build)(const ShapeSpec& spec, ContainerConfig& c) const;
};

namespace {

constexpr std::string_view NOT_FOR_PERIODIC_BOX =
    "does not apply to container.shape = \"periodic_box\" (a periodic box is dimensionless: its "
    "edges follow from the final packing fraction)";

/// Largest cone half-angle, degrees (exclusive): a flat bottom is a cylinder.
constexpr double MAX_CONE_HALF_ANGLE = 90.0;

const std::vector<ShapeSpec>& shapes() {
  using R = ConfigReader;
  static const std::vector<ShapeSpec> specs = {
      {"periodic_box", {}, {}, &R::build_periodic_box},
      {"box", {"size"}, {"periodic"}, &R::build_box},
      {"cylinder", {"radius", "height"}, {"periodic"}, &R::build_cylinder},
      {"annulus", {"inner_radius", "outer_radius", "height"}, {"periodic"}, &R::build_annulus},
      {"sphere", {"radius"}, {}, &R::build_sphere},
      {"mesh", {"file"}, {"scale"}, &R::read_mesh},
      {"conical_cylinder", {"radius", "height", "cone_half_angle", "outlet_radius"}, {},
       &R::build_conical_cylinder},
  };
  return specs;
}

}  // namespace

ContainerConfig ConfigReader::read_container() const {
  std::vector<std::string> known;
  for (const ShapeSpec& spec : shapes()) known.emplace_back(spec.name);
  const toml::node* n = find("container", "shape");
  if (!n) {
    fail("container.shape", nullptr,
         fmt::format("container.shape is missing (supported: {})", join(known, ", ")));
  }
  const std::string shape = string_value("container.shape", *n);
  const auto spec = std::find_if(shapes().begin(), shapes().end(),
                                 [&](const ShapeSpec& s) { return s.name == shape; });
  if (spec == shapes().end()) {
    const auto hint = closest(shape, known);
    fail("container.shape", n,
         fmt::format("container.shape \"{}\" is not a known shape{}", shape,
                     hint ? fmt::format(" (did you mean \"{}\"?)", *hint)
                          : fmt::format(" (supported: {})", join(known, ", "))));
  }
  check_container_keys(*spec);

  ContainerConfig c;
  c.shape = shape;
  // The constructors check their values again; the config has named the key of every value
  // it checked itself, and anything left is reported against the shape.
  try {
    (this->*(spec->build))(*spec, c);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    fail("container.shape", n, fmt::format("container.shape = \"{}\": {}", shape, e.what()));
  }
  return c;
}

void ConfigReader::build_periodic_box(const ShapeSpec&, ContainerConfig& c) const {
  c.container = std::make_shared<const geometry::PeriodicBox>();
}

void ConfigReader::build_box(const ShapeSpec& spec, ContainerConfig& c) const {
  const std::vector<double> size = box_size();
  c.container = std::make_shared<const geometry::Box>(core::Vec3{size[0], size[1], size[2]},
                                                      periodic_axes(spec));
}

void ConfigReader::build_cylinder(const ShapeSpec& spec, ContainerConfig& c) const {
  const double radius = length("radius");
  const double height = length("height");
  c.container = std::make_shared<const geometry::Cylinder>(radius, height, periodic_axes(spec)[2]);
}

void ConfigReader::build_annulus(const ShapeSpec& spec, ContainerConfig& c) const {
  const double inner = length("inner_radius");
  const double outer = length("outer_radius");
  const double height = length("height");
  if (!(inner < outer)) {
    fail("container.inner_radius", find("container", "inner_radius"),
         fmt::format("container.inner_radius must be < container.outer_radius (got {} and {})",
                     show(*find("container", "inner_radius")),
                     show(*find("container", "outer_radius"))));
  }
  c.container =
      std::make_shared<const geometry::Annulus>(inner, outer, height, periodic_axes(spec)[2]);
}

void ConfigReader::build_sphere(const ShapeSpec&, ContainerConfig& c) const {
  c.container = std::make_shared<const geometry::SphericalContainer>(length("radius"));
}

void ConfigReader::build_conical_cylinder(const ShapeSpec&, ContainerConfig& c) const {
  const double radius = length("radius");
  const double height = length("height");
  const toml::node* angle = find("container", "cone_half_angle");
  const double degrees =
      number_value("container.cone_half_angle", *angle, "a number of degrees in (0, 90)");
  if (!(degrees > 0.0 && degrees < MAX_CONE_HALF_ANGLE)) {
    fail("container.cone_half_angle", angle,
         fmt::format("container.cone_half_angle must be a number of degrees in (0, 90) (the "
                     "angle between the cone and the axis; got {})",
                     show(*angle)));
  }
  const toml::node* outlet = find("container", "outlet_radius");
  const double outlet_radius = number_value("container.outlet_radius", *outlet, "a number >= 0");
  if (!(outlet_radius >= 0.0 && outlet_radius < radius)) {
    fail("container.outlet_radius", outlet,
         fmt::format("container.outlet_radius must be >= 0 and < container.radius (got {} and "
                     "{})",
                     show(*outlet), show(*find("container", "radius"))));
  }
  c.container = std::make_shared<const geometry::ConicalCylinder>(
      radius, height, degrees * std::numbers::pi / 180.0, outlet_radius);
}

void ConfigReader::check_container_keys(const ShapeSpec& spec) const {
  const auto takes = [&](std::string_view key) {
    return std::find(spec.required.begin(), spec.required.end(), key) != spec.required.end() ||
           std::find(spec.optional.begin(), spec.optional.end(), key) != spec.optional.end();
  };
  std::vector<std::string> own(spec.required.begin(), spec.required.end());
  own.insert(own.end(), spec.optional.begin(), spec.optional.end());
  for (const KeyDecl* decl : section_keys("container")) {
    const KeyDecl& k = *decl;
    const toml::node* v = find("container", k.name);
    if (k.name == "shape" || !v || takes(k.name)) continue;
    const std::string full = fmt::format("container.{}", k.name);
    if (spec.name == "periodic_box")
      fail(full, v, fmt::format("{} {}", full, NOT_FOR_PERIODIC_BOX));
    fail(full, v,
         fmt::format("{} does not apply to container.shape = \"{}\" (its keys: {})", full,
                     spec.name, join(own, ", ")));
  }
  std::vector<std::string> needed(spec.required.begin(), spec.required.end());
  for (std::string_view key : spec.required) {
    if (!find("container", key)) {
      fail(fmt::format("container.{}", key), nullptr,
           fmt::format("container.{} is missing (container.shape = \"{}\" needs {})", key,
                       spec.name, join(needed, ", ")));
    }
  }
}

double ConfigReader::length(std::string_view key) const {
  const std::string full = fmt::format("container.{}", key);
  const toml::node* v = find("container", key);
  const double x = number_value(full, *v, "a number > 0");
  if (!(x > 0.0) || !std::isfinite(x)) {
    fail(full, v, fmt::format("{} must be a finite number > 0 (got {})", full, show(*v)));
  }
  return x;
}

std::vector<double> ConfigReader::box_size() const {
  const toml::node* v = find("container", "size");
  const std::vector<double> size = numbers_value("container.size", *v, 3);
  for (double x : size) {
    if (!(x > 0.0) || !std::isfinite(x)) {
      fail("container.size", v,
           fmt::format("container.size must hold 3 finite numbers > 0 (got {})", show(*v)));
    }
  }
  return size;
}

std::array<bool, 3> ConfigReader::periodic_axes(const ShapeSpec& spec) const {
  std::array<bool, 3> axes = {false, false, false};
  const toml::node* v = find("container", "periodic");
  if (!v) return axes;
  const bool z_only = spec.name != "box";
  const auto bad = [&]() {
    fail("container.periodic", v,
         z_only ? fmt::format("container.periodic must be [] or [\"z\"] for container.shape = "
                              "\"{}\" (got {})",
                              spec.name, show(*v))
                : fmt::format("container.periodic must be an array of distinct axis names "
                              "\"x\", \"y\", \"z\" (got {})",
                              show(*v)));
  };
  const toml::array* a = v->as_array();
  if (!a) bad();
  for (const toml::node& element : *a) {
    const auto* name = element.as_string();
    if (!name) bad();
    const std::string& axis = name->get();
    const int i = axis == "x" ? 0 : axis == "y" ? 1 : axis == "z" ? 2 : -1;
    if (i < 0 || axes[static_cast<std::size_t>(i)] || (z_only && i != 2)) bad();
    axes[static_cast<std::size_t>(i)] = true;
  }
  return axes;
}

void ConfigReader::read_mesh(const ShapeSpec&, ContainerConfig& c) const {
  const toml::node* f = find("container", "file");
  const fs::path given = string_value("container.file", *f);
  if (given.empty()) fail("container.file", f, "container.file must not be empty");
  if (find("container", "scale")) c.scale = length("scale");
  c.file = given.is_absolute() ? given : source_.parent_path() / given;
  try {
    c.container = std::make_shared<const geometry::TriangleMesh>(read_stl(c.file, c.scale));
  } catch (const std::invalid_argument& e) {
    fail("container.file", f, fmt::format("container.file: {}", e.what()));
  } catch (const std::runtime_error& e) {  // filesystem errors
    fail("container.file", f, fmt::format("container.file: {}", e.what()));
  }
}

}  // namespace pebblepack::io::detail
