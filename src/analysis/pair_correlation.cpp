#include "pebblepack/analysis/pair_correlation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "pebblepack/geometry/shapes.h"
#include "pebblepack/grid/sorted_cells.h"

namespace pebblepack::analysis {

namespace {

/// Directions of the shell quadrature: a spherical Fibonacci lattice, whose points are equally
/// spaced in z (z_k = 1 - (2k+1)/M), so that, with z along the inward normal of the nearest wall,
/// the inside fraction of a shell cut by one flat wall is exact to within 1/M.
constexpr std::size_t QUADRATURE_POINTS = 512;

std::vector<core::Vec3> fibonacci_directions(std::size_t count) {
  std::vector<core::Vec3> directions(count);
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (std::size_t k = 0; k < count; ++k) {
    const double z = 1.0 - (2.0 * static_cast<double>(k) + 1.0) / static_cast<double>(count);
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden_angle * static_cast<double>(k);
    directions[k] = {s * std::cos(phi), s * std::sin(phi), z};
  }
  return directions;
}

/// Cut reference spheres per chunk: partial sums per chunk, added in chunk order, make the
/// result independent of the thread count.
constexpr std::size_t CHUNK = 256;

/// The directions of the quadrature, made once.
const std::vector<core::Vec3>& quadrature_directions() {
  static const std::vector<core::Vec3> directions = fibonacci_directions(QUADRATURE_POINTS);
  return directions;
}

/// Where a ray c + t u (t >= 0, u a unit vector) runs inside a container of a known shape, in
/// closed form: at most two intervals [t0, t1). Shapes without a closed form (meshes) return
/// false and are walked with signed_distance instead.
class RayCutter {
 public:
  explicit RayCutter(const geometry::Container& container) {
    geometry::visit(
        container,
        [&](const geometry::PeriodicBox&) {
          kind_ = Kind::box;
          periodic_ = {true, true, true};
        },
        [&](const geometry::Box& box) {
          kind_ = Kind::box;
          edges_ = box.edges();
          periodic_ = box.periodic_axes();
        },
        [&](const geometry::Cylinder& cylinder) {
          kind_ = Kind::cylinder;
          outer_ = cylinder.radius();
          height_ = cylinder.height();
          periodic_ = cylinder.periodic_axes();
        },
        [&](const geometry::Annulus& annulus) {
          kind_ = Kind::annulus;
          inner_ = annulus.inner_radius();
          outer_ = annulus.outer_radius();
          height_ = annulus.height();
          periodic_ = annulus.periodic_axes();
        },
        [&](const geometry::SphericalContainer& sphere) {
          kind_ = Kind::sphere;
          outer_ = sphere.radius();
        },
        [&](const geometry::TriangleMesh&) { kind_ = Kind::other; },
        [&](const geometry::ConicalCylinder&) { kind_ = Kind::other; });
  }

  /// Whether the shape has a closed form.
  bool closed_form() const { return kind_ != Kind::other; }

  /// The inside intervals of the ray, into t[0..2 count); returns count (0, 1 or 2).
  int intervals(const core::Vec3& c, const core::Vec3& u, std::array<double, 4>& t) const {
    double lo = 0.0;
    double hi = INF;
    switch (kind_) {
      case Kind::box:
        for (int a = 0; a < 3; ++a) {
          if (!periodic_[a]) slab(c[a], u[a], 0.0, edges_[a], lo, hi);
        }
        break;
      case Kind::cylinder:
        if (!periodic_[2]) slab(c.z, u.z, 0.0, height_, lo, hi);
        inside_circle(c, u, outer_, lo, hi);
        break;
      case Kind::annulus: {
        if (!periodic_[2]) slab(c.z, u.z, 0.0, height_, lo, hi);
        inside_circle(c, u, outer_, lo, hi);
        if (!(lo < hi)) return 0;
        double hole_lo = 0.0;
        double hole_hi = INF;
        inside_circle(c, u, inner_, hole_lo, hole_hi);
        // [lo, hi) minus the hole [hole_lo, hole_hi).
        if (!(hole_lo < hole_hi) || hole_hi <= lo || hole_lo >= hi) break;
        int count = 0;
        if (lo < hole_lo) {
          t[0] = lo;
          t[1] = hole_lo;
          count = 1;
        }
        if (hole_hi < hi) {
          t[2 * count] = hole_hi;
          t[2 * count + 1] = hi;
          ++count;
        }
        return count;
      }
      case Kind::sphere: {
        const double b = dot(c, u);
        const double disc = b * b - (core::norm2(c) - outer_ * outer_);
        if (disc <= 0.0) return 0;
        const double root = std::sqrt(disc);
        lo = std::max(lo, -b - root);
        hi = std::min(hi, -b + root);
        break;
      }
      case Kind::other:
        return 0;
    }
    if (!(lo < hi)) return 0;
    t[0] = lo;
    t[1] = hi;
    return 1;
  }

 private:
  enum class Kind { box, cylinder, annulus, sphere, other };
  static constexpr double INF = std::numeric_limits<double>::infinity();

  /// Intersects [lo, hi) with the t where lower <= c + t u <= upper along one axis.
  static void slab(double c, double u, double lower, double upper, double& lo, double& hi) {
    if (u == 0.0) {
      if (c < lower || c > upper) hi = -INF;
      return;
    }
    const double t1 = (lower - c) / u;
    const double t2 = (upper - c) / u;
    lo = std::max(lo, std::min(t1, t2));
    hi = std::min(hi, std::max(t1, t2));
  }

  /// Intersects [lo, hi) with the t where x^2 + y^2 <= radius^2.
  static void inside_circle(const core::Vec3& c, const core::Vec3& u, double radius, double& lo,
                            double& hi) {
    const double a = u.x * u.x + u.y * u.y;
    const double cc = c.x * c.x + c.y * c.y - radius * radius;
    if (a == 0.0) {
      if (cc > 0.0) hi = -INF;
      return;
    }
    const double b = c.x * u.x + c.y * u.y;
    const double disc = b * b - a * cc;
    if (disc <= 0.0) {
      hi = -INF;
      return;
    }
    const double root = std::sqrt(disc);
    // Roots (-b -+ root) / a, the smaller one written to avoid cancellation.
    const double q = b > 0.0 ? -(b + root) : -(b - root);
    const double t1 = q / a;
    const double t2 = cc / q;
    lo = std::max(lo, std::min(t1, t2));
    hi = std::min(hi, std::max(t1, t2));
  }

  Kind kind_ = Kind::other;
  core::Vec3 edges_;
  std::array<bool, 3> periodic_{};
  double inner_ = 0.0;
  double outer_ = 0.0;
  double height_ = 0.0;
};

/// Inside fractions of the spheres of radius (b + 1/2) `width` about `centre`, b = first..bins-1,
/// into fraction[b]: the share of the quadrature's points c + r u inside `container`, u in the
/// Fibonacci directions with their z along `normal` (the inward normal of the wall nearest the
/// centre). Each ray's inside stretches come in closed form for the built-in shapes; otherwise
/// the ray is walked through the mid-shell points with signed_distance, a point whose signed
/// distance is s settling the side of every other point of the ray within |s| of it (a true
/// distance), so that it takes one evaluation per bin only near a wall crossing.
void inside_fractions(const geometry::Container& container, const RayCutter& cutter,
                      const core::Vec3& centre, const core::Vec3& normal, double width,
                      std::size_t first, std::size_t bins, std::vector<int>& inside_change,
                      std::vector<double>& fraction) {
  // Frame (e1, e2, normal).
  const core::Vec3 helper =
      std::abs(normal.x) < 0.9 ? core::Vec3{1.0, 0.0, 0.0} : core::Vec3{0.0, 1.0, 0.0};
  core::Vec3 e1 = helper - dot(helper, normal) * normal;
  e1 *= 1.0 / core::norm(e1);
  const core::Vec3 e2{normal.y * e1.z - normal.z * e1.y, normal.z * e1.x - normal.x * e1.z,
                      normal.x * e1.y - normal.y * e1.x};
  inside_change.assign(bins + 1, 0);  // difference array of the inside points per bin
  // The bin of the first mid-shell radius at or beyond t.
  const auto bin_from = [&](double t) {
    const double b = std::ceil(t / width - 0.5);
    if (!(b > static_cast<double>(first))) return first;
    return b >= static_cast<double>(bins) ? bins : static_cast<std::size_t>(b);
  };
  const bool closed_form = cutter.closed_form();
  for (const core::Vec3& u : quadrature_directions()) {
    const core::Vec3 direction = u.x * e1 + u.y * e2 + u.z * normal;
    if (closed_form) {
      std::array<double, 4> t;
      const int count = cutter.intervals(centre, direction, t);
      for (int k = 0; k < count; ++k) {
        const std::size_t from = bin_from(t[2 * k]);
        const std::size_t to = bin_from(t[2 * k + 1]);
        if (from < to) {
          ++inside_change[from];
          --inside_change[to];
        }
      }
      continue;
    }
    std::size_t b = first;
    while (b < bins) {
      const double radius = (static_cast<double>(b) + 0.5) * width;
      const double s = container.signed_distance(centre + radius * direction, nullptr);
      std::size_t last = b;
      const double steps = std::min(std::abs(s) / width, static_cast<double>(bins));
      if (steps > 1.0) {
        last = std::min(bins - 1, b + static_cast<std::size_t>(std::ceil(steps)) - 1);
      }
      if (s > 0.0) {
        ++inside_change[b];
        --inside_change[last + 1];
      }
      b = last + 1;
    }
  }
  fraction.resize(bins);
  int inside = 0;
  for (std::size_t b = first; b < bins; ++b) {
    inside += inside_change[b];
    fraction[b] = static_cast<double>(inside) / static_cast<double>(QUADRATURE_POINTS);
  }
}

}  // namespace

double shell_inside_fraction(const geometry::Container& container, const core::Vec3& centre,
                             double radius) {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw std::invalid_argument(fmt::format(
        "shell_inside_fraction: radius must be a finite number > 0 (got {})", radius));
  }
  core::Vec3 normal;
  const double clearance = container.signed_distance(centre, &normal);
  if (radius <= clearance) return 1.0;
  if (core::norm2(normal) == 0.0) normal = {0.0, 0.0, 1.0};
  std::vector<int> inside_change;
  std::vector<double> fraction;
  inside_fractions(container, RayCutter(container), centre, normal, 2.0 * radius, 0, 1,
                   inside_change, fraction);
  return fraction[0];
}

PairCorrelation pair_correlation(const Spheres& spheres, const geometry::Container& container,
                                 const PairCorrelationParameters& parameters) {
  const auto check_positive = [](const char* name, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw std::invalid_argument(
          fmt::format("pair_correlation: {} must be a finite number > 0 (got {})", name, value));
    }
  };
  check_positive("max_distance", parameters.max_distance);
  check_positive("bin_width", parameters.bin_width);
  if (!std::isfinite(parameters.interior_wall_distance)) {
    throw std::invalid_argument(
        fmt::format("pair_correlation: interior_wall_distance must be finite (got {})",
                    parameters.interior_wall_distance));
  }
  const std::size_t n = spheres.centres.size();
  if (spheres.radii.size() != n) {
    throw std::invalid_argument(
        fmt::format("pair_correlation: radii must be as many as centres ({}) (got {})", n,
                    spheres.radii.size()));
  }
  const double ratio = parameters.max_distance / parameters.bin_width;
  if (ratio > 1e7) {
    throw std::invalid_argument(fmt::format(
        "pair_correlation: max_distance / bin_width must be <= 1e7 (got {})", ratio));
  }
  // Bins of bin_width up to the first edge at or beyond max_distance.
  const auto bins = static_cast<std::size_t>(std::max(1.0, std::ceil(ratio * (1.0 - 1e-12))));

  PairCorrelation result;
  if (n == 0) return result;
  const double diameter = mean_diameter(spheres);
  const double width = parameters.bin_width * diameter;
  const double reach = static_cast<double>(bins) * width;
  const core::Aabb domain = container.bounding_box();
  const core::Vec3 edges = domain.extent();
  const std::array<bool, 3> periodic = container.periodic_axes();
  for (int a = 0; a < 3; ++a) {
    if (periodic[a] && !(2.0 * reach < edges[a])) {
      throw std::invalid_argument(fmt::format(
          "pair_correlation: max_distance must be < half the periodic edge {} (got {})",
          edges[a], reach));
    }
  }
  if (!(reach > 0.0) || !std::isfinite(reach)) {
    throw std::invalid_argument(fmt::format(
        "pair_correlation: radii must give a mean diameter > 0 (got {})", diameter));
  }

  result.lower.resize(bins);
  result.upper.resize(bins);
  std::vector<double> shell_volume(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    result.lower[b] = static_cast<double>(b) * width;
    result.upper[b] = static_cast<double>(b + 1) * width;
    shell_volume[b] = 4.0 / 3.0 * std::numbers::pi *
                      (std::pow(result.upper[b], 3) - std::pow(result.lower[b], 3));
  }
  result.number_density = static_cast<double>(n) / container.volume();

  const std::vector<std::uint8_t> interior =
      interior_spheres(spheres, container, parameters.interior_wall_distance * diameter);
  const grid::SortedCells cells(spheres.centres, domain, periodic, reach);
  // Reference spheres whose shells up to `reach` all lie inside ("bulk": every reference in a
  // periodic box) need no correction, and their counts are plain integers; the others ("cut")
  // are corrected sphere by sphere. Both lists in cell order, for memory locality.
  std::vector<std::uint8_t> bulk(n, 0);
  std::vector<std::uint32_t> cut;
  std::vector<double> clearance(n, 0.0);
  std::vector<core::Vec3> normal(n);
  {
    const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < count; ++i) {
      if (interior[i]) clearance[i] = container.signed_distance(spheres.centres[i], &normal[i]);
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = cells.original(k);
    if (!interior[i]) continue;
    ++result.reference_count;
    if (clearance[i] >= reach) {
      bulk[i] = 1;
    } else {
      cut.push_back(i);
    }
  }
  result.g.assign(bins, 0.0);
  result.cumulative.assign(bins, 0.0);
  if (result.reference_count == 0) return result;
  quadrature_directions();  // made before the threads start
  const double reach2 = reach * reach;
  const double inverse_width = 1.0 / width;
  const auto bin_of = [&](double d2) {
    return std::min(bins - 1, static_cast<std::size_t>(std::sqrt(d2) * inverse_width));
  };

  // Bulk references: every pair once (half stencil), counted for each bulk end. Integer sums,
  // so the order of the threads does not matter.
  std::vector<std::uint64_t> whole(bins, 0);
#pragma omp parallel
  {
    std::vector<std::uint64_t> local(bins, 0);
    const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp for schedule(dynamic, 4096)
    for (std::ptrdiff_t k = 0; k < count; ++k) {
      cells.for_each_forward(static_cast<std::size_t>(k),
                             [&](std::uint32_t i, std::uint32_t j, const core::Vec3& d) {
                               const unsigned ends = bulk[i] + bulk[j];
                               if (ends == 0) return;
                               const double d2 = core::norm2(d);
                               if (d2 < reach2) local[bin_of(d2)] += ends;
                             });
    }
#pragma omp critical
    for (std::size_t b = 0; b < bins; ++b) whole[b] += local[b];
  }

  // Cut references: each sphere's counts divided by the inside volumes of its shells; partial
  // sums per chunk of spheres, added in chunk order, make the result independent of threads.
  const std::size_t chunks = (cut.size() + CHUNK - 1) / CHUNK;
  std::vector<double> partial(chunks * bins, 0.0);
  const RayCutter cutter(container);
  const auto chunk_count = static_cast<std::ptrdiff_t>(chunks);
#pragma omp parallel
  {
    std::vector<std::uint32_t> counts(bins);
    std::vector<int> inside_change(bins + 1);
    std::vector<double> inside_fraction(bins);
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t chunk = 0; chunk < chunk_count; ++chunk) {
      double* sum = partial.data() + static_cast<std::size_t>(chunk) * bins;
      const std::size_t begin = static_cast<std::size_t>(chunk) * CHUNK;
      const std::size_t end = std::min(cut.size(), begin + CHUNK);
      for (std::size_t r = begin; r < end; ++r) {
        const std::uint32_t i = cut[r];
        std::fill(counts.begin(), counts.end(), 0u);
        cells.for_each_near(cells.wrapped(i), [&](std::uint32_t j, const core::Vec3& d) {
          const double d2 = core::norm2(d);
          if (d2 < reach2 && j != i) ++counts[bin_of(d2)];
        });
        // Shells within the centre's wall distance lie wholly inside (the signed distance is a
        // true distance); the others get their inside fraction by the quadrature at mid-shell.
        std::size_t first_cut = bins;
        for (std::size_t b = 0; b < bins; ++b) {
          if (result.upper[b] > clearance[i]) {
            first_cut = b;
            break;
          }
        }
        inside_fractions(container, cutter, spheres.centres[i], normal[i], width, first_cut, bins,
                         inside_change, inside_fraction);
        for (std::size_t b = 0; b < bins; ++b) {
          if (counts[b] == 0) continue;
          double volume = shell_volume[b];
          // A count in a shell the quadrature sees wholly outside (possible only within the
          // quadrature's resolution) is given the smallest fraction it can resolve.
          if (b >= first_cut) volume *= std::max(inside_fraction[b], 0.5 / QUADRATURE_POINTS);
          sum[b] += static_cast<double>(counts[b]) / volume;
        }
      }
    }
  }

  std::vector<double> total(bins, 0.0);
  for (std::size_t b = 0; b < bins; ++b) total[b] = static_cast<double>(whole[b]) / shell_volume[b];
  for (std::size_t chunk = 0; chunk < chunks; ++chunk) {
    for (std::size_t b = 0; b < bins; ++b) total[b] += partial[chunk * bins + b];
  }
  const auto reference_count = static_cast<double>(result.reference_count);
  double cumulative = 0.0;
  for (std::size_t b = 0; b < bins; ++b) {
    // g = sum_i count_i / (inside shell volume of i) / (N_ref rho); N(r) = rho sum g V_shell.
    result.g[b] = total[b] / (reference_count * result.number_density);
    cumulative += total[b] * shell_volume[b] / reference_count;
    result.cumulative[b] = cumulative;
  }
  return result;
}

}  // namespace pebblepack::analysis
