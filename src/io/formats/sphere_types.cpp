#include "pebblepack/io/formats/sphere_types.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "pebblepack/grid/size_class.h"

namespace pebblepack::io {

SphereTypes sphere_types(const std::vector<double>& radii) {
  for (std::size_t i = 0; i < radii.size(); ++i) {
    if (!(std::isfinite(radii[i]) && radii[i] > 0.0)) {
      throw std::invalid_argument(fmt::format(
          "sphere types: radius {} must be finite and > 0 (got {})", i + 1, radii[i]));
    }
  }
  SphereTypes result;
  result.types.resize(radii.size());
  std::vector<double> distinct(radii);
  std::sort(distinct.begin(), distinct.end(), std::greater<>());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() <= static_cast<std::size_t>(MAX_DISTINCT_DIAMETER_TYPES)) {
    for (double r : distinct) result.diameters.push_back(2.0 * r);
    for (std::size_t i = 0; i < radii.size(); ++i) {
      const auto it = std::lower_bound(distinct.begin(), distinct.end(), radii[i], std::greater<>());
      result.types[i] = static_cast<int>(it - distinct.begin()) + 1;
    }
    return result;
  }
  result.by_diameter = false;
  const double largest = distinct.front();
  std::map<int, double> classes;  // size class -> its largest diameter
  for (double r : distinct) classes.emplace(grid::size_class(r, largest), 2.0 * r);
  std::map<int, int> type_of;
  for (const auto& [c, d] : classes) {
    type_of[c] = static_cast<int>(result.diameters.size()) + 1;
    result.diameters.push_back(d);
  }
  for (std::size_t i = 0; i < radii.size(); ++i) {
    result.types[i] = type_of[grid::size_class(radii[i], largest)];
  }
  return result;
}

}  // namespace pebblepack::io
