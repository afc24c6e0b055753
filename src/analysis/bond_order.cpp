#include "pebblepack/analysis/bond_order.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "pebblepack/core/minimum_image.h"
#include "pebblepack/grid/sorted_cells.h"

namespace pebblepack::analysis {

namespace {

/// Y_lm for l = 4 and l = 6, m = 0..l, of one bond direction; the m < 0 terms follow from
/// Y_l,-m = (-1)^m conj(Y_lm) and enter the invariants through |q_l,-m| = |q_lm|.
struct Harmonics {
  std::array<std::complex<double>, 5> y4;
  std::array<std::complex<double>, 7> y6;
};

/// N_lm (-1)^m with N_lm = sqrt((2l+1)/(4 pi) (l-m)!/(l+m)!), the factor of Y_lm.
template <int L>
std::array<double, L + 1> normalisation() {
  std::array<double, L + 1> n{};
  for (int m = 0; m <= L; ++m) {
    double ratio = 1.0;  // (l-m)! / (l+m)!
    for (int k = L - m + 1; k <= L + m; ++k) ratio /= k;
    n[m] = (m % 2 == 0 ? 1.0 : -1.0) * std::sqrt((2.0 * L + 1.0) / (4.0 * std::numbers::pi) * ratio);
  }
  return n;
}

const std::array<double, 5> N4 = normalisation<4>();
const std::array<double, 7> N6 = normalisation<6>();

/// Y_lm(theta, phi) of the direction of `d` (non-zero), orthonormal on the unit sphere with the
/// Condon-Shortley phase (as std::sph_legendre), from the explicit Legendre polynomials.
Harmonics harmonics(const core::Vec3& d) {
  const double inverse = 1.0 / core::norm(d);
  const double z = d.z * inverse;
  const double wx = d.x * inverse;  // w = sin theta e^{i phi} = wx + i wy
  const double wy = d.y * inverse;
  // P_l^m(z) = (-1)^m (1 - z^2)^{m/2} d^m P_l / dz^m; with (1 - z^2)^{1/2} e^{i phi} = w,
  // Y_lm = N_lm (-1)^m (d^m P_l / dz^m)(z) w^m. The derivatives of
  // P_4 = (35 z^4 - 30 z^2 + 3) / 8 and P_6 = (231 z^6 - 315 z^4 + 105 z^2 - 5) / 16:
  const double z2 = z * z;
  const double z4 = z2 * z2;
  const std::array<double, 5> d4 = {(35.0 * z4 - 30.0 * z2 + 3.0) / 8.0,
                                    (35.0 * z2 - 15.0) * z / 2.0, (105.0 * z2 - 15.0) / 2.0,
                                    105.0 * z, 105.0};
  const std::array<double, 7> d6 = {(231.0 * z4 * z2 - 315.0 * z4 + 105.0 * z2 - 5.0) / 16.0,
                                    (1386.0 * z4 - 1260.0 * z2 + 210.0) * z / 16.0,
                                    (6930.0 * z4 - 3780.0 * z2 + 210.0) / 16.0,
                                    (27720.0 * z2 - 7560.0) * z / 16.0,
                                    (83160.0 * z2 - 7560.0) / 16.0,
                                    10395.0 * z,
                                    10395.0};
  Harmonics h;
  double px = 1.0;  // w^m = px + i py, multiplied out by hand (std::complex's operator* checks
  double py = 0.0;  // for infinities and NaN, which costs a call per product)
  for (int m = 0; m <= 6; ++m) {
    if (m > 0) {
      const double x = px * wx - py * wy;
      py = px * wy + py * wx;
      px = x;
    }
    if (m <= 4) {
      const double f = N4[m] * d4[m];
      h.y4[m] = {f * px, f * py};
    }
    const double f = N6[m] * d6[m];
    h.y6[m] = {f * px, f * py};
  }
  return h;
}

/// Per-sphere sums of Y_lm over its bonds.
struct BondSums {
  std::array<std::complex<double>, 5> s4{};
  std::array<std::complex<double>, 7> s6{};
  std::size_t bonds = 0;

  void add(const Harmonics& h) {
    for (std::size_t m = 0; m < s4.size(); ++m) s4[m] += h.y4[m];
    for (std::size_t m = 0; m < s6.size(); ++m) s6[m] += h.y6[m];
    ++bonds;
  }
};

/// q_l = sqrt(4 pi / (2l+1) sum_{m=-l..l} |s_lm / count|^2).
template <std::size_t M>
double invariant(const std::array<std::complex<double>, M>& s, double count) {
  const int l = static_cast<int>(M) - 1;
  double sum = std::norm(s[0]);
  for (std::size_t m = 1; m < M; ++m) sum += 2.0 * std::norm(s[m]);
  return std::sqrt(4.0 * std::numbers::pi / (2.0 * l + 1.0) * sum) / count;
}

/// Spheres per chunk: the global sums are added per chunk of spheres in cell order, and the
/// chunks in order, whatever the number of threads.
constexpr std::size_t CHUNK = 1024;

/// What the per-sphere pass leaves: the local order of every sphere and, per chunk, the sums
/// over its interior spheres.
struct Pass {
  BondOrder& result;
  const std::vector<std::uint8_t>& interior;
  std::vector<BondSums> chunk_sums;
  std::vector<double> chunk_q4;
  std::vector<double> chunk_q6;

  Pass(BondOrder& r, const std::vector<std::uint8_t>& in, std::size_t chunks)
      : result(r), interior(in), chunk_sums(chunks), chunk_q4(chunks, 0.0), chunk_q6(chunks, 0.0) {}

  /// Records sphere i's bond sums `s` in chunk `chunk`.
  void record(std::uint32_t i, const BondSums& s, std::size_t chunk) {
    result.neighbour_count[i] = s.bonds;
    if (s.bonds > 0) {
      result.q4[i] = invariant(s.s4, static_cast<double>(s.bonds));
      result.q6[i] = invariant(s.s6, static_cast<double>(s.bonds));
    }
    if (!interior[i]) return;
    BondSums& total = chunk_sums[chunk];
    for (std::size_t m = 0; m < total.s4.size(); ++m) total.s4[m] += s.s4[m];
    for (std::size_t m = 0; m < total.s6.size(); ++m) total.s6[m] += s.s6[m];
    total.bonds += s.bonds;
    chunk_q4[chunk] += result.q4[i];
    chunk_q6[chunk] += result.q6[i];
  }
};

/// Cutoff rule: every other centre closer than `cutoff`.
void cutoff_bonds(const Spheres& spheres, const geometry::Container& container, double cutoff,
                  Pass& pass) {
  const std::size_t n = spheres.centres.size();
  const grid::SortedCells cells(spheres.centres, container.bounding_box(),
                                  container.periodic_axes(), cutoff);
  const double cutoff2 = cutoff * cutoff;
  const auto chunks = static_cast<std::ptrdiff_t>(pass.chunk_sums.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::ptrdiff_t chunk = 0; chunk < chunks; ++chunk) {
    const std::size_t end = std::min(n, static_cast<std::size_t>(chunk + 1) * CHUNK);
    for (std::size_t k = static_cast<std::size_t>(chunk) * CHUNK; k < end; ++k) {
      const std::uint32_t i = cells.original(k);
      BondSums s;
      cells.for_each_near(cells.wrapped(i), [&](std::uint32_t j, const core::Vec3& d) {
        if (j != i && core::norm2(d) < cutoff2) s.add(harmonics(d));
      });
      pass.record(i, s, static_cast<std::size_t>(chunk));
    }
  }
}

/// Nearest rule: the `k` nearest other centres of every sphere (fewer where the container holds
/// fewer, or, in a periodic box, where fewer lie within half an edge), ties by index. First the
/// neighbours, with a search reach that doubles for the spheres not yet served; then the sums.
void nearest_bonds(const Spheres& spheres, const geometry::Container& container, std::size_t k,
                   Pass& pass) {
  const std::size_t n = spheres.centres.size();
  const core::Aabb domain = container.bounding_box();
  const core::Vec3 edges = domain.extent();
  const std::array<bool, 3> periodic = container.periodic_axes();
  double limit = std::numeric_limits<double>::infinity();  // largest reach minimum image allows
  double diagonal = 0.0;
  for (int a = 0; a < 3; ++a) {
    diagonal += edges[a] * edges[a];
    if (periodic[a]) limit = std::min(limit, 0.5 * edges[a] * (1.0 - 1e-12));
  }
  diagonal = std::sqrt(diagonal);
  const std::size_t wanted = std::min(k, n - 1);
  // Start where a uniform density would put about 1.5 k centres.
  const double density = static_cast<double>(n) / container.volume();
  double reach = std::cbrt(1.5 * static_cast<double>(k + 1) /
                           (4.0 / 3.0 * std::numbers::pi * std::max(density, 1e-300)));
  reach = std::min({reach, limit, 2.0 * diagonal});
  std::vector<std::uint32_t> neighbours(n * wanted);  // wanted per sphere, nearest first
  std::vector<std::uint32_t> found(n, 0);
  std::vector<std::uint8_t> served(n, 0);
  std::vector<std::uint32_t> pending;
  std::vector<std::uint32_t> cell_order;
  for (;;) {
    const bool last = reach >= limit || reach > diagonal;
    const grid::SortedCells cells(spheres.centres, domain, periodic, reach);
    if (cell_order.empty()) {
      cell_order.resize(n);
      for (std::size_t p = 0; p < n; ++p) cell_order[p] = cells.original(p);
    }
    pending.clear();
    for (std::size_t p = 0; p < n; ++p) {
      if (!served[cells.original(p)]) pending.push_back(cells.original(p));
    }
    if (pending.empty()) break;
    const double reach2 = reach * reach;
    const auto count = static_cast<std::ptrdiff_t>(pending.size());
#pragma omp parallel
    {
      std::vector<std::pair<double, std::uint32_t>> candidates;
#pragma omp for schedule(dynamic, 256)
      for (std::ptrdiff_t p = 0; p < count; ++p) {
        const std::uint32_t i = pending[p];
        candidates.clear();
        cells.for_each_near(cells.wrapped(i), [&](std::uint32_t j, const core::Vec3& d) {
          const double d2 = core::norm2(d);
          if (j != i && d2 < reach2) candidates.emplace_back(d2, j);
        });
        if (candidates.size() < wanted && !last) continue;
        const std::size_t take = std::min(wanted, candidates.size());
        std::partial_sort(candidates.begin(), candidates.begin() + take, candidates.end());
        for (std::size_t t = 0; t < take; ++t) neighbours[i * wanted + t] = candidates[t].second;
        found[i] = static_cast<std::uint32_t>(take);
        served[i] = 1;
      }
    }
    if (last) break;
    reach = std::min(2.0 * reach, limit);
  }
  const auto chunks = static_cast<std::ptrdiff_t>(pass.chunk_sums.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::ptrdiff_t chunk = 0; chunk < chunks; ++chunk) {
    const std::size_t end = std::min(n, static_cast<std::size_t>(chunk + 1) * CHUNK);
    for (std::size_t p = static_cast<std::size_t>(chunk) * CHUNK; p < end; ++p) {
      const std::uint32_t i = cell_order[p];
      BondSums s;
      for (std::size_t t = 0; t < found[i]; ++t) {
        s.add(harmonics(core::minimum_image(
            spheres.centres[neighbours[i * wanted + t]] - spheres.centres[i], edges, periodic)));
      }
      pass.record(i, s, static_cast<std::size_t>(chunk));
    }
  }
}

}  // namespace

BondOrder bond_order(const Spheres& spheres, const geometry::Container& container,
                     const BondOrderParameters& parameters) {
  const std::size_t n = spheres.centres.size();
  if (spheres.radii.size() != n) {
    throw std::invalid_argument(fmt::format(
        "bond_order: radii must be as many as centres ({}) (got {})", n, spheres.radii.size()));
  }
  if (!std::isfinite(parameters.interior_wall_distance)) {
    throw std::invalid_argument(
        fmt::format("bond_order: interior_wall_distance must be finite (got {})",
                    parameters.interior_wall_distance));
  }
  if (parameters.rule == NeighbourRule::cutoff) {
    if (!(parameters.cutoff > 0.0) || !std::isfinite(parameters.cutoff)) {
      throw std::invalid_argument(fmt::format(
          "bond_order: cutoff must be a finite number > 0 (got {})", parameters.cutoff));
    }
  } else if (parameters.nearest < 1) {
    throw std::invalid_argument(
        fmt::format("bond_order: nearest must be >= 1 (got {})", parameters.nearest));
  }
  const double diameter = mean_diameter(spheres);
  const double cutoff = parameters.cutoff * diameter;
  if (parameters.rule == NeighbourRule::cutoff) {
    const core::Vec3 edges = container.bounding_box().extent();
    for (int a = 0; a < 3; ++a) {
      if (container.periodic_axes()[a] && !(2.0 * cutoff < edges[a])) {
        throw std::invalid_argument(fmt::format(
            "bond_order: cutoff must be < half the periodic edge {} (got {})", edges[a], cutoff));
      }
    }
  }
  if (n == 0) return BondOrder{};

  BondOrder result;
  result.q4.assign(n, 0.0);
  result.q6.assign(n, 0.0);
  result.neighbour_count.assign(n, 0);
  const std::vector<std::uint8_t> interior =
      interior_spheres(spheres, container, parameters.interior_wall_distance * diameter);
  Pass pass(result, interior, (n + CHUNK - 1) / CHUNK);
  if (parameters.rule == NeighbourRule::cutoff) {
    cutoff_bonds(spheres, container, cutoff, pass);
  } else {
    nearest_bonds(spheres, container, parameters.nearest, pass);
  }

  // Means and the bond-weighted global Q_l: chunk sums added in chunk order (reproducible).
  for (std::uint8_t in : interior) result.interior_count += in;
  BondSums total;
  double q4_sum = 0.0;
  double q6_sum = 0.0;
  for (std::size_t c = 0; c < pass.chunk_sums.size(); ++c) {
    const BondSums& s = pass.chunk_sums[c];
    for (std::size_t m = 0; m < total.s4.size(); ++m) total.s4[m] += s.s4[m];
    for (std::size_t m = 0; m < total.s6.size(); ++m) total.s6[m] += s.s6[m];
    total.bonds += s.bonds;
    q4_sum += pass.chunk_q4[c];
    q6_sum += pass.chunk_q6[c];
  }
  if (result.interior_count > 0) {
    const auto interior_count = static_cast<double>(result.interior_count);
    result.mean_q4 = q4_sum / interior_count;
    result.mean_q6 = q6_sum / interior_count;
    result.mean_neighbours = static_cast<double>(total.bonds) / interior_count;
  }
  if (total.bonds > 0) {
    result.global_q4 = invariant(total.s4, static_cast<double>(total.bonds));
    result.global_q6 = invariant(total.s6, static_cast<double>(total.bonds));
  }
  return result;
}

}  // namespace pebblepack::analysis
