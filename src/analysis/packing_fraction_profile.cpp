#include "pebblepack/analysis/packing_fraction_profile.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <exception>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "pebblepack/geometry/annulus.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/geometry/sphere.h"
#include "pebblepack/geometry/triangle_mesh.h"

namespace pebblepack::analysis {

namespace {

constexpr double PI = 3.141592653589793238462643383279502884;
constexpr double INF = std::numeric_limits<double>::infinity();
/// More bins than this is a bin width far too small for the container (memory guard).
constexpr std::size_t MAX_BINS = 10'000'000;
/// Spheres per chunk of the parallel loops: partial bin sums are formed per chunk and added in
/// chunk order, so results do not depend on the number of threads.
constexpr std::size_t CHUNK = 2048;

double ball_volume(double r) { return 4.0 / 3.0 * PI * r * r * r; }

// ---------------------------------------------------------------------------------------------
// Quadrature: Gauss-Legendre on [0, 1] after the substitution u = (1 - cos phi) / 2. Between two
// breakpoints the slice areas below are analytic in t except for half-integer powers of the
// distance to either end (tangencies, the poles of the sphere); the substitution makes them
// analytic in phi, so the rule converges exponentially (docs/analysis.md).
// ---------------------------------------------------------------------------------------------

constexpr int GAUSS_POINTS = 16;

struct GaussRule {
  std::vector<double> u;       ///< nodes in [0, 1]
  std::vector<double> weight;  ///< weights, summing to 1
};

/// n-point Gauss-Legendre on [0, 1], optionally after u = (1 - cos phi) / 2.
GaussRule make_gauss_rule(int n, bool mapped) {
  GaussRule rule;
  for (int i = 0; i < n; ++i) {
    double x = std::cos(PI * (i + 0.75) / (n + 0.5));
    double derivative = 0.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0;
      double p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      derivative = n * (x * p1 - p0) / (x * x - 1.0);
      const double step = p1 / derivative;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    const double w = 2.0 / ((1.0 - x * x) * derivative * derivative);
    if (mapped) {
      const double phi = PI * (1.0 + x) / 2.0;
      rule.u.push_back((1.0 - std::cos(phi)) / 2.0);
      rule.weight.push_back(w * (PI / 2.0) * std::sin(phi) / 2.0);
    } else {
      rule.u.push_back(0.5 * (1.0 + x));
      rule.weight.push_back(0.5 * w);
    }
  }
  return rule;
}

/// The 16-point rule of the slice integrals, after the cosine substitution.
const GaussRule& mapped_rule() {
  static const GaussRule rule = make_gauss_rule(GAUSS_POINTS, true);
  return rule;
}

/// Volume of the part of a ball of radius r (centre at t = 0) with t in [t_lower, t_upper],
/// integrating area(a) over slices t, a = sqrt(r^2 - t^2) the slice radius. `critical` lists the
/// slice radii at which area() changes regime (tangencies); the integral is split at the
/// heights where a(t) equals one of them.
template <class Area>
double slice_integral(double r, double t_lower, double t_upper, const double* critical,
                      int n_critical, const Area& area) {
  const double lo = std::max(-r, t_lower);
  const double hi = std::min(r, t_upper);
  if (!(hi > lo)) return 0.0;
  const bool symmetric = lo == -r && hi == r;
  std::array<double, 24> cuts{};
  int n_cuts = 0;
  cuts[n_cuts++] = symmetric ? 0.0 : lo;
  cuts[n_cuts++] = hi;
  for (int c = 0; c < n_critical; ++c) {
    const double a = critical[c];
    if (!(a >= 0.0 && a < r)) continue;
    const double t = std::sqrt((r - a) * (r + a));
    if (t > cuts[0] && t < hi) cuts[n_cuts++] = t;
    if (!symmetric && -t > lo && -t < hi) cuts[n_cuts++] = -t;
  }
  std::sort(cuts.begin(), cuts.begin() + n_cuts);
  const GaussRule& rule = mapped_rule();
  double sum = 0.0;
  for (int piece = 0; piece + 1 < n_cuts; ++piece) {
    const double t0 = cuts[piece];
    const double length = cuts[piece + 1] - t0;
    if (!(length > 0.0)) continue;
    double piece_sum = 0.0;
    for (int k = 0; k < GAUSS_POINTS; ++k) {
      const double t = t0 + length * rule.u[k];
      const double a2 = std::max(0.0, (r - t) * (r + t));
      piece_sum += rule.weight[k] * area(std::sqrt(a2));
    }
    sum += length * piece_sum;
  }
  return symmetric ? 2.0 * sum : sum;
}

// ---------------------------------------------------------------------------------------------
// Closed-form areas and volumes
// ---------------------------------------------------------------------------------------------

/// Area of the intersection of a disc of radius a whose centre lies at distance d from the
/// origin with the disc of radius rho about the origin (circle-circle lens).
double lens_area(double rho, double a, double d) {
  if (rho <= 0.0 || a <= 0.0) return 0.0;
  if (d >= rho + a) return 0.0;
  if (d <= std::abs(rho - a)) return PI * std::min(rho, a) * std::min(rho, a);
  const double cos_alpha = std::clamp((d * d + a * a - rho * rho) / (2.0 * d * a), -1.0, 1.0);
  const double cos_beta = std::clamp((d * d + rho * rho - a * a) / (2.0 * d * rho), -1.0, 1.0);
  const double k = (-d + a + rho) * (d + a - rho) * (d - a + rho) * (d + a + rho);
  return a * a * std::acos(cos_alpha) + rho * rho * std::acos(cos_beta) -
         0.5 * std::sqrt(std::max(0.0, k));
}

/// Volume of the ball of radius r at distance d from the origin inside the ball of radius rho
/// about the origin (sphere-sphere lens; exact).
double ball_in_ball(double rho, double r, double d) {
  if (rho <= 0.0) return 0.0;
  if (d >= rho + r) return 0.0;
  if (d + r <= rho) return ball_volume(r);
  if (d + rho <= r) return ball_volume(rho);
  const double s = rho + r - d;
  return PI * s * s * (d * d + 2.0 * d * (rho + r) - 3.0 * (rho - r) * (rho - r)) / (12.0 * d);
}

/// Volume of the ball of radius r, centre at height c, below the plane z = z (spherical cap).
double ball_below(double z, double c, double r) {
  const double h = std::clamp(z - (c - r), 0.0, 2.0 * r);
  return PI * h * h * (3.0 * r - h) / 3.0;
}

/// Volume of the ball of radius r about (cx, cy, 0) inside the infinite cylinder x^2 + y^2 <=
/// rho^2 and between the heights t_lower and t_upper (relative to the centre).
double ball_in_cylinder(double rho, double r, double d, double t_lower, double t_upper) {
  if (rho <= 0.0 || d >= rho + r) return 0.0;
  const bool whole_height = t_lower <= -r && t_upper >= r;
  if (d + r <= rho && whole_height) return ball_volume(r);
  const double critical[2] = {std::abs(rho - d), rho + d};
  return slice_integral(r, t_lower, t_upper, critical, 2,
                        [&](double a) { return lens_area(rho, a, d); });
}

// ---------------------------------------------------------------------------------------------
// Sphere in cylindrical shells by the shell area (fast path of the radial profile and of the
// wall distance next to a curved side wall).
//
// A(rho) = dV/drho, the area of the cylinder x^2 + y^2 = rho^2 inside the ball of radius r whose
// centre lies at distance s from the axis: A = 4 rho int_0^pi sqrt(max(0, a + b cos t)) dt with
// a = r^2 - rho^2 - s^2, b = 2 rho s. With p = a + b, q = a - b and the substitution t = 2u:
//   q >= 0 (circle wholly inside):  int = 2 sqrt(p) E(m),            m = 2b / p;
//   q < 0 < p (partly inside):      int = 2 sqrt(2b) (E(m) - (1 - m) K(m)),  m = p / (2b)
// (sin(t/2) = sqrt(m) sin(phi) in the second case), complete elliptic integrals from the AGM.
// A is analytic on [max(0, s - r), s + r] except at rho = r - s (m -> 1, a (1-m) log(1-m) term)
// and, for s = 0, a square root at rho = r; the bin pieces are integrated by Gauss-Legendre,
// with the cosine substitution on pieces next to those points.
// ---------------------------------------------------------------------------------------------

/// K(m) and E(m) - (1 - m) K(m) (second = false: E(m)) for 0 <= m < 1, by the arithmetic-
/// geometric mean: E = K (1 - sum_n 2^(n-1) c_n^2), so E - (1 - m) K = K (m/2 - sum_{n>=1} ...).
double elliptic_combination(double m, bool e_minus_k) {
  m = std::clamp(m, 0.0, 1.0 - 1e-16);
  const double root = std::sqrt(1.0 - m);
  double a = 0.5 * (1.0 + root);
  double b = std::sqrt(root);
  double c = 0.5 * m / (1.0 + root);  // c_1 = (1 - sqrt(1 - m)) / 2 without cancellation
  double weight = 1.0;
  double tail = c * c;  // sum over n >= 1 of 2^(n-1) c_n^2
  // Quadratic convergence: once c_n < 1e-9 a_n, the next c is below 1e-18 a and a_n is the
  // mean to rounding.
  for (int iteration = 0; iteration < 40 && c > 1e-9 * a; ++iteration) {
    c = 0.5 * (a - b);
    const double next_b = std::sqrt(a * b);
    a = 0.5 * (a + b);
    b = next_b;
    weight *= 2.0;
    tail += weight * c * c;
  }
  const double k = PI / (2.0 * a);
  return e_minus_k ? k * (0.5 * m - tail) : k * (1.0 - 0.5 * m - tail);
}

/// A(rho): area of the cylinder of radius rho about the z axis inside the ball of radius r whose
/// centre is at distance s from the axis.
double shell_area(double rho, double s, double r) {
  const double p = (r - rho + s) * (r + rho - s);  // a + b = r^2 - (rho - s)^2
  if (!(p > 0.0) || rho <= 0.0) return 0.0;
  const double q = (r - rho - s) * (r + rho + s);  // a - b = r^2 - (rho + s)^2
  const double b = 2.0 * rho * s;
  if (q >= 0.0) return 8.0 * rho * std::sqrt(p) * elliptic_combination(2.0 * b / p, false);
  return 8.0 * rho * std::sqrt(2.0 * b) * elliptic_combination(p / (2.0 * b), true);
}

constexpr int SHELL_PLAIN_POINTS = 4;
constexpr int SHELL_MAPPED_POINTS = 8;

const GaussRule& shell_rule(bool mapped) {
  static const GaussRule plain = make_gauss_rule(SHELL_PLAIN_POINTS, false);
  static const GaussRule cosine = make_gauss_rule(SHELL_MAPPED_POINTS, true);
  return mapped ? cosine : plain;
}

/// Volume of the ball (radius r, centre at distance s from the axis) with rho in [x0, x1], a
/// piece of [max(0, s - r), s + r] without singular point inside.
double shell_piece(double x0, double x1, double s, double r, bool mapped) {
  const GaussRule& rule = shell_rule(mapped);
  const double length = x1 - x0;
  double sum = 0.0;
  for (std::size_t k = 0; k < rule.u.size(); ++k) {
    sum += rule.weight[k] * shell_area(x0 + length * rule.u[k], s, r);
  }
  return length * sum;
}

/// Volume with rho in [x0, x1], a piece without special point inside. A special point at an end
/// takes the cosine rule; one at a gap g shorter than the piece is approached by pieces as long
/// as their distance to it (x1 - g, x1 - 3g, ...: a geometric grading), so that no piece sees a
/// singularity nearer than its own length; pieces with a special point within four lengths take
/// the cosine rule, the others the plain one.
double graded_piece(double x0, double x1, double s, double r, const double* special,
                    int n_special) {
  double total = 0.0;
  for (int guard = 0; guard < 200 && x1 > x0; ++guard) {
    const double length = x1 - x0;
    double gap_lo = INF;
    double gap_hi = INF;
    for (int i = 0; i < n_special; ++i) {
      if (special[i] <= x0) gap_lo = std::min(gap_lo, x0 - special[i]);
      if (special[i] >= x1) gap_hi = std::min(gap_hi, special[i] - x1);
    }
    const bool lo_near = gap_lo > 0.0 && gap_lo < length;
    const bool hi_near = gap_hi > 0.0 && gap_hi < length;
    if ((!lo_near && !hi_near) || guard == 199) {
      total += shell_piece(x0, x1, s, r, std::min(gap_lo, gap_hi) < 4.0 * length);
      break;
    }
    if (hi_near && (!lo_near || gap_hi <= gap_lo)) {
      const double cut = x1 - gap_hi;
      total += shell_piece(cut, x1, s, r, true);
      x1 = cut;
    } else {
      const double cut = x0 + gap_lo;
      total += shell_piece(x0, cut, s, r, true);
      x0 = cut;
    }
  }
  return total;
}

/// Volumes of the ball (radius r, centre at distance s from the axis) between consecutive radii
/// edges[0] < edges[1] < ... < edges[n]: out[k] gets the part with rho in [edges[k], edges[k+1]].
void shell_volumes(double s, double r, const double* edges, std::size_t n, double* out) {
  const double lo = std::max(0.0, s - r);
  const double hi = s + r;
  // Points needing the cosine substitution on the pieces next to them: rho = r - s (log), and
  // for a centre near the axis (s < r) the outer end, whose square root (s = 0) is only 2s away
  // from the log point; for s just above r, the lower end lies close to rho = r - s.
  std::array<double, 3> special{};
  int n_special = 0;
  if (s < r) {
    special[n_special++] = r - s;
    special[n_special++] = hi;
  } else if (s < 2.0 * r) {
    special[n_special++] = lo;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double a = std::max(lo, edges[k]);
    const double b = std::min(hi, edges[k + 1]);
    if (!(b > a)) {
      out[k] = 0.0;
      continue;
    }
    // Split at the special points within the piece; then graded_piece below.
    std::array<double, 5> cuts{};
    int n_cuts = 0;
    cuts[n_cuts++] = a;
    for (int j = 0; j < n_special; ++j) {
      if (special[j] > a && special[j] < b) cuts[n_cuts++] = special[j];
    }
    cuts[n_cuts++] = b;
    for (int j = 1; j < n_cuts; ++j) {  // insertion sort of at most 5
      for (int i = j; i > 0 && cuts[i] < cuts[i - 1]; --i) std::swap(cuts[i], cuts[i - 1]);
    }
    double total = 0.0;
    for (int j = 0; j + 1 < n_cuts; ++j) {
      if (cuts[j + 1] > cuts[j]) {
        total += graded_piece(cuts[j], cuts[j + 1], s, r, special.data(), n_special);
      }
    }
    out[k] = total;
  }
}

/// Integral over x in [x0, x1] (inside [-a, a]) of min(y_max, h(x)) + h(x) clipped at 0, with
/// h(x) = sqrt(a^2 - x^2): the area of the disc of radius a about the origin with x in [x0, x1]
/// and y <= y_max.
double disc_below_line(double a, double x0, double x1, double y_max) {
  x0 = std::clamp(x0, -a, a);
  x1 = std::clamp(x1, -a, a);
  if (!(x1 > x0) || y_max <= -a) return 0.0;
  const auto half_chord_integral = [a](double x) {  // antiderivative of sqrt(a^2 - x^2)
    return 0.5 * (x * std::sqrt(std::max(0.0, a * a - x * x)) + a * a * std::asin(x / a));
  };
  const auto both_halves = [&](double u, double v) {  // integral of 2 h over [u, v]
    return v > u ? 2.0 * (half_chord_integral(v) - half_chord_integral(u)) : 0.0;
  };
  const auto lower_half_to_line = [&](double u, double v) {  // integral of y_max + h over [u, v]
    return v > u ? y_max * (v - u) + half_chord_integral(v) - half_chord_integral(u) : 0.0;
  };
  if (y_max >= a) return both_halves(x0, x1);
  const double x_cross = std::sqrt(std::max(0.0, (a - y_max) * (a + y_max)));
  // For |x| < x_cross the line cuts the chord (integrand y_max + h); outside it the whole chord
  // lies below the line when y_max >= 0, or none of it when y_max < 0.
  const double inner = lower_half_to_line(std::max(x0, -x_cross), std::min(x1, x_cross));
  if (y_max < 0.0) return inner;
  return inner + both_halves(x0, std::min(x1, -x_cross)) + both_halves(std::max(x0, x_cross), x1);
}

/// Area of the disc of radius a about (cx, cy) inside the rectangle [x0, x1] x [y0, y1]
/// (infinite bounds allowed).
double disc_in_rectangle(double a, double cx, double cy, double x0, double x1, double y0,
                         double y1) {
  if (a <= 0.0) return 0.0;
  const double u0 = x0 - cx;
  const double u1 = x1 - cx;
  const double v0 = y0 - cy;
  const double v1 = y1 - cy;
  return disc_below_line(a, u0, u1, v1) - disc_below_line(a, u0, u1, v0);
}

// ---------------------------------------------------------------------------------------------
// Bins and accumulation
// ---------------------------------------------------------------------------------------------

double checked_bin_width(const Spheres& spheres, const ProfileParameters& parameters,
                         const char* who) {
  if (spheres.centres.size() != spheres.radii.size()) {
    throw std::invalid_argument(std::string(who) + ": centres and radii must have the same size (got " +
                                std::to_string(spheres.centres.size()) + " and " +
                                std::to_string(spheres.radii.size()) + ")");
  }
  for (double r : spheres.radii) {
    if (!(r > 0.0) || !std::isfinite(r)) {
      throw std::invalid_argument(std::string(who) + ": sphere radii must be finite and > 0 (got " +
                                  std::to_string(r) + ")");
    }
  }
  const double width = parameters.bin_width;
  if (!(width >= 0.0) || !std::isfinite(width)) {
    throw std::invalid_argument(std::string(who) + ": bin_width must be finite and >= 0 (got " +
                                std::to_string(width) + ")");
  }
  if (width > 0.0) return width;
  const double d = mean_diameter(spheres);
  if (!(d > 0.0)) {
    throw std::invalid_argument(std::string(who) +
                                ": the default bin width (mean diameter / 20) needs at least one "
                                "sphere (got none)");
  }
  return d / 20.0;
}

/// Empty profile with bins of `width` from `lo` to `hi` (the last one narrower).
Profile make_bins(const std::string& coordinate, double lo, double hi, double width,
                  const char* who) {
  Profile profile;
  profile.coordinate = coordinate;
  const double count = std::ceil((hi - lo) / width * (1.0 - 1e-12));
  if (!(count <= static_cast<double>(MAX_BINS))) {
    throw std::invalid_argument(std::string(who) + ": bin_width gives more than " +
                                std::to_string(MAX_BINS) + " bins (got bin_width " +
                                std::to_string(width) + " over a range of " +
                                std::to_string(hi - lo) + ")");
  }
  const std::size_t n = std::max<std::size_t>(1, static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < n; ++i) {
    profile.lower.push_back(lo + static_cast<double>(i) * width);
    profile.upper.push_back(i + 1 == n ? hi : lo + static_cast<double>(i + 1) * width);
  }
  profile.sphere_volume.assign(n, 0.0);
  profile.bin_volume.assign(n, 0.0);
  return profile;
}

/// Index of the bin holding coordinate x (clamped to the range).
std::size_t bin_of(const Profile& profile, double width, double x) {
  const double lo = profile.lower.front();
  if (!(x > lo)) return 0;
  const auto i = static_cast<std::size_t>((x - lo) / width);
  return std::min(i, profile.lower.size() - 1);
}

/// Runs add(i, bins) for every sphere i: per chunk of CHUNK spheres into a chunk's own bins
/// (threads over chunks), the chunks then summed in order into profile.sphere_volume.
template <class AddSphere>
void accumulate_spheres(const Spheres& spheres, Profile& profile, const AddSphere& add) {
  const std::size_t n = spheres.centres.size();
  const std::size_t n_bins = profile.sphere_volume.size();
  const std::size_t n_chunks = (n + CHUNK - 1) / CHUNK;
  std::vector<std::vector<double>> partial(n_chunks);
  std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::ptrdiff_t c = 0; c < static_cast<std::ptrdiff_t>(n_chunks); ++c) {
    try {
      std::vector<double> bins(n_bins, 0.0);
      const std::size_t end = std::min(n, (static_cast<std::size_t>(c) + 1) * CHUNK);
      for (std::size_t i = static_cast<std::size_t>(c) * CHUNK; i < end; ++i) add(i, bins);
      partial[static_cast<std::size_t>(c)] = std::move(bins);
    } catch (...) {
#pragma omp critical
      failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  for (const std::vector<double>& bins : partial) {
    for (std::size_t b = 0; b < n_bins; ++b) profile.sphere_volume[b] += bins[b];
  }
}

/// Adds cumulative(upper) - cumulative(lower) of one sphere to the bins whose edges lie within
/// [x_min, x_max], the sphere's range of the coordinate; `cumulative` is its volume below a
/// value of the coordinate (increasing), `below` its value under x_min and `total` above x_max.
template <class Cumulative>
void add_increasing(const Profile& profile, double width, double x_min, double x_max,
                    double below, double total, const Cumulative& cumulative,
                    std::vector<double>& bins) {
  const double lo = profile.lower.front();
  const double hi = profile.upper.back();
  if (x_max <= lo || x_min >= hi) return;
  const std::size_t first = bin_of(profile, width, x_min);
  const std::size_t last = bin_of(profile, width, x_max);
  double previous = profile.lower[first] <= x_min ? below : cumulative(profile.lower[first]);
  for (std::size_t b = first; b <= last; ++b) {
    const double edge = profile.upper[b];
    const double value = edge >= x_max ? total : cumulative(edge);
    bins[b] += value - previous;
    previous = value;
  }
}

/// Adds to `bins` the volume of the ball (radius r, centre at distance s from the axis) in each
/// bin of `profile` whose coordinate x maps to rho = offset + sign * x (sign +1 or -1): the
/// radial profile (offset 0, sign +1), or the wall distance from a cylindrical wall of radius
/// `offset` seen from inside (sign -1) or outside (sign +1). With `open_last`, the last bin also
/// takes whatever lies beyond its upper edge (wall distance: the last edge is the inradius).
void add_shells(const Profile& profile, double width, double s, double r, double offset,
                double sign, bool open_last, std::vector<double>& bins) {
  const double rho_lo = std::max(0.0, s - r);
  const double rho_hi = s + r;
  const double x_min = sign > 0.0 ? rho_lo - offset : offset - rho_hi;
  const double x_max = sign > 0.0 ? rho_hi - offset : offset - rho_lo;
  if (x_max <= profile.lower.front() || x_min >= profile.upper.back()) return;
  const std::size_t first = bin_of(profile, width, x_min);
  const std::size_t last = bin_of(profile, width, x_max);
  const std::size_t n = last - first + 1;
  const bool open = open_last && last + 1 == profile.lower.size();
  thread_local std::vector<double> edges;
  thread_local std::vector<double> out;
  edges.resize(n + 1);
  out.resize(n);
  // Radii increasing: the bin edges in order (sign +1), or reversed (sign -1).
  for (std::size_t k = 0; k <= n; ++k) {
    if (sign > 0.0) {
      edges[k] = k == n ? (open ? INF : offset + profile.upper[last])
                        : offset + profile.lower[first + k];
    } else {
      edges[k] = k == 0 ? (open ? 0.0 : offset - profile.upper[last])
                        : offset - profile.lower[last + 1 - k];
    }
  }
  shell_volumes(s, r, edges.data(), n, out.data());
  for (std::size_t k = 0; k < n; ++k) bins[sign > 0.0 ? first + k : last - k] += out[k];
}

// ---------------------------------------------------------------------------------------------
// Volume of a triangle mesh below a plane z = t (divergence theorem with F = (0, 0, z - t), which
// vanishes on the cut plane: V = integral over the surface below t of (z - t) n_z dA).
// ---------------------------------------------------------------------------------------------

double mesh_volume_below(const geometry::TriangleMesh& mesh, double t) {
  double volume = 0.0;
  const std::vector<core::Vec3>& v = mesh.vertices();
  for (const geometry::TriangleMesh::Face& face : mesh.faces()) {
    const core::Vec3& p0 = v[face[0]];
    const core::Vec3& p1 = v[face[1]];
    const core::Vec3& p2 = v[face[2]];
    // Area vector (n dA summed): half the cross product; only its z component matters.
    const double nz_area = 0.5 * ((p1.x - p0.x) * (p2.y - p0.y) - (p1.y - p0.y) * (p2.x - p0.x));
    if (nz_area == 0.0) continue;
    // Clip the triangle to z <= t (Sutherland-Hodgman against one plane) and integrate the
    // linear function z - t over the clipped polygon: its area times the value at its
    // centroid, both from the projection on the xy plane scaled as the triangle's.
    std::array<core::Vec3, 4> polygon{};
    int n = 0;
    const std::array<core::Vec3, 3> corners = {p0, p1, p2};
    for (int k = 0; k < 3; ++k) {
      const core::Vec3& a = corners[k];
      const core::Vec3& b = corners[(k + 1) % 3];
      const bool a_in = a.z <= t;
      const bool b_in = b.z <= t;
      if (a_in) polygon[n++] = a;
      if (a_in != b_in) {
        const double s = (t - a.z) / (b.z - a.z);
        polygon[n++] = a + s * (b - a);
      }
    }
    if (n < 3) continue;
    // Fan triangulation: each sub-triangle's projected signed area (same orientation as the face)
    // times the mean of z - t at its corners.
    for (int k = 1; k + 1 < n; ++k) {
      const core::Vec3& a = polygon[0];
      const core::Vec3& b = polygon[k];
      const core::Vec3& c = polygon[k + 1];
      const double projected =
          0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
      volume += projected * ((a.z + b.z + c.z) / 3.0 - t);
    }
  }
  // With outward normals the flux of (0, 0, z - t) through the closed surface of the part below t
  // is its volume; the projected areas carry n_z dA.
  return volume;
}

// ---------------------------------------------------------------------------------------------
// General fallback for the wall distance (meshes and any other container): the signed distance
// is taken as affine across each small cell (value and inward normal at the cell's centre), and
// the cell's volume is spread over the bins by the exact distribution of an affine function over
// a parallelepiped: the sum of three uniform variables.
// ---------------------------------------------------------------------------------------------

/// P(a1 U1 + a2 U2 + a3 U3 <= s), U uniform on [0, 1], a sorted decreasing and >= 0.
double uniform_sum_cdf(double s, const std::array<double, 3>& a) {
  if (s <= 0.0) return 0.0;
  const double total = a[0] + a[1] + a[2];
  if (s >= total) return 1.0;
  const double scale = a[0];
  if (scale <= 0.0) return 1.0;
  // Widths below 1e-5 of the largest are taken as 0 (their effect is below 1e-5 of the cell).
  const bool use2 = a[1] > 1e-5 * scale;
  const bool use3 = use2 && a[2] > 1e-5 * scale;
  const auto p = [](double x, int k) {
    if (x <= 0.0) return 0.0;
    return k == 1 ? x : (k == 2 ? x * x : x * x * x);
  };
  if (!use2) return s / a[0];
  if (!use3) {
    const double value = p(s, 2) - p(s - a[0], 2) - p(s - a[1], 2) + p(s - a[0] - a[1], 2);
    return std::clamp(value / (2.0 * a[0] * a[1]), 0.0, 1.0);
  }
  const double value = p(s, 3) - p(s - a[0], 3) - p(s - a[1], 3) - p(s - a[2], 3) +
                       p(s - a[0] - a[1], 3) + p(s - a[0] - a[2], 3) + p(s - a[1] - a[2], 3) -
                       p(s - total, 3);
  return std::clamp(value / (6.0 * a[0] * a[1] * a[2]), 0.0, 1.0);
}

/// Spreads `volume` of a cell with centre distance w0 and edge vectors e over the bins by the
/// affine model w = w0 + n.(x - centre); the part with w < 0 (outside) is dropped and w beyond
/// the last edge goes to the last bin (a mesh's inradius is a lower bound).
void add_affine_cell(const Profile& profile, double width, double w0, const core::Vec3& normal,
                     const std::array<core::Vec3, 3>& edges, double volume,
                     std::vector<double>& bins) {
  std::array<double, 3> a = {std::abs(dot(normal, edges[0])), std::abs(dot(normal, edges[1])),
                             std::abs(dot(normal, edges[2]))};
  std::sort(a.begin(), a.end(), [](double x, double y) { return x > y; });
  const double base = w0 - 0.5 * (a[0] + a[1] + a[2]);
  const double top = base + a[0] + a[1] + a[2];
  if (top <= 0.0) return;
  const std::size_t last_bin = profile.lower.size() - 1;
  const std::size_t first = bin_of(profile, width, std::max(base, 0.0));
  const std::size_t last = bin_of(profile, width, top);
  double previous = uniform_sum_cdf(std::max(0.0, profile.lower[first]) - base, a);
  for (std::size_t b = first; b <= last; ++b) {
    const double value = b == last_bin ? 1.0 : uniform_sum_cdf(profile.upper[b] - base, a);
    bins[b] += volume * (value - previous);
    previous = value;
  }
}

// ---------------------------------------------------------------------------------------------
// Mesh fast paths: a sphere over which the wall distance is the minimum of a few planes (one
// face, or the faces meeting at a convex edge or corner, or facing each other across a medial
// plane). The planes are read off the distance and inward normal at check points of the ball
// (centre, 26 points on its surface and 6 at half its radius), and the model is accepted only
// when it reproduces the distance at all of them. One plane: exact spherical caps. Several:
// the volume of the ball where every plane is at least w away, by slices across the first
// plane: each slice is a disc cut by half-planes (area in closed form), integrated in t by the
// cosine-mapped Gauss rule between the heights where a line becomes tangent to the disc or a
// corner of the cut crosses its rim.
// ---------------------------------------------------------------------------------------------

/// A wall plane near a sphere: distance value at the sphere's centre and inward unit normal.
struct LocalPlane {
  double h = 0.0;
  core::Vec3 n;
};

constexpr int MAX_LOCAL_PLANES = 4;

struct Vec2 {
  double u = 0.0;
  double v = 0.0;
};

/// Signed area of the disc of radius a about the origin intersected with the triangle (0, p, q).
double disc_triangle_area(double a, const Vec2& p, const Vec2& q) {
  const double du = q.u - p.u;
  const double dv = q.v - p.v;
  const double qa = du * du + dv * dv;
  if (!(qa > 0.0)) return 0.0;
  const double qb = 2.0 * (p.u * du + p.v * dv);
  const double qc = p.u * p.u + p.v * p.v - a * a;
  std::array<double, 4> s = {0.0, 0.0, 0.0, 1.0};
  int n = 1;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (disc > 0.0) {
    const double root = std::sqrt(disc);
    const double s1 = (-qb - root) / (2.0 * qa);
    const double s2 = (-qb + root) / (2.0 * qa);
    if (s1 > 0.0 && s1 < 1.0) s[n++] = s1;
    if (s2 > 0.0 && s2 < 1.0) s[n++] = s2;
  }
  s[n++] = 1.0;
  double area = 0.0;
  for (int k = 0; k + 1 < n; ++k) {
    const Vec2 x{p.u + s[k] * du, p.v + s[k] * dv};
    const Vec2 y{p.u + s[k + 1] * du, p.v + s[k + 1] * dv};
    const double sm = 0.5 * (s[k] + s[k + 1]);
    const double mu = p.u + sm * du;
    const double mv = p.v + sm * dv;
    const double cross = x.u * y.v - x.v * y.u;
    if (mu * mu + mv * mv <= a * a) {
      area += 0.5 * cross;
    } else {
      area += 0.5 * a * a * std::atan2(cross, x.u * y.u + x.v * y.v);
    }
  }
  return area;
}

/// Half-plane m.(u, v) >= c of a slice.
struct HalfPlane {
  Vec2 m;
  double c0 = 0.0;  ///< c = c0 - t * beta
  double beta = 0.0;
};

/// The square [-half, half]^2 clipped by the half-planes m_k.(u, v) >= c0_k - t beta_k
/// (Sutherland-Hodgman): a convex polygon of n vertices, counter-clockwise.
struct ClippedSquare {
  std::array<Vec2, 4 + MAX_LOCAL_PLANES + 2> vertex{};
  int n = 4;

  ClippedSquare(double half, const HalfPlane* lines, int n_lines, double t) {
    vertex[0] = {-half, -half};
    vertex[1] = {half, -half};
    vertex[2] = {half, half};
    vertex[3] = {-half, half};
    std::array<Vec2, 4 + MAX_LOCAL_PLANES + 2> next{};
    for (int k = 0; k < n_lines && n > 0; ++k) {
      const HalfPlane& line = lines[k];
      const double c = line.c0 - t * line.beta;
      int m = 0;
      for (int i = 0; i < n; ++i) {
        const Vec2& p = vertex[i];
        const Vec2& q = vertex[(i + 1) % n];
        const double fp = line.m.u * p.u + line.m.v * p.v - c;
        const double fq = line.m.u * q.u + line.m.v * q.v - c;
        if (fp >= 0.0) next[m++] = p;
        if ((fp >= 0.0) != (fq >= 0.0)) {
          const double s = fp / (fp - fq);
          next[m++] = {p.u + s * (q.u - p.u), p.v + s * (q.v - p.v)};
        }
      }
      vertex = next;
      n = m;
    }
  }
  const Vec2& operator[](int i) const { return vertex[i]; }
};

/// Area of the disc of radius a about the origin within the half-planes m_k.(u, v) >= c_k.
double disc_in_half_planes(double a, const HalfPlane* lines, int n_lines, double t) {
  if (!(a > 0.0)) return 0.0;
  const ClippedSquare poly(1.01 * a, lines, n_lines, t);
  const int n = poly.n;
  double area = 0.0;
  for (int i = 0; i < n; ++i) area += disc_triangle_area(a, poly[i], poly[(i + 1) % n]);
  return std::max(0.0, area);
}

/// Volume of the ball of radius r about c (frame: x - c) where every plane is >= w, the planes
/// given by their value h at the centre and unit normal n: plane 0 is the slicing axis.
double ball_within_planes(double r, const LocalPlane* planes, int n_planes, double w) {
  const core::Vec3 e3 = planes[0].n;
  // An orthonormal frame (e1, e2, e3).
  const core::Vec3 helper = std::abs(e3.x) < 0.6 ? core::Vec3{1, 0, 0} : core::Vec3{0, 1, 0};
  core::Vec3 e1 = helper - dot(helper, e3) * e3;
  e1 = (1.0 / norm(e1)) * e1;
  const core::Vec3 e2{e3.y * e1.z - e3.z * e1.y, e3.z * e1.x - e3.x * e1.z,
                      e3.x * e1.y - e3.y * e1.x};
  // Plane k at x = c + t e3 + u e1 + v e2: h_k + t beta_k + m_k.(u, v) >= w.
  double t_lo = std::max(-r, w - planes[0].h);
  double t_hi = r;
  std::array<HalfPlane, MAX_LOCAL_PLANES> lines{};
  int n_lines = 0;
  for (int k = 1; k < n_planes; ++k) {
    const LocalPlane& p = planes[k];
    const HalfPlane line{{dot(p.n, e1), dot(p.n, e2)}, w - p.h, dot(p.n, e3)};
    const double mu = std::hypot(line.m.u, line.m.v);
    if (mu < 1e-9) {  // parallel to plane 0: a bound on t
      if (line.beta > 0.0) t_lo = std::max(t_lo, line.c0 / line.beta);
      if (line.beta < 0.0) t_hi = std::min(t_hi, line.c0 / line.beta);
      continue;
    }
    lines[n_lines++] = line;
  }
  if (!(t_hi > t_lo)) return 0.0;
  // Breakpoints: a line tangent to the slice disc, (c0 - t beta)^2 = mu^2 (r^2 - t^2), and a
  // corner of two lines on its rim, |V0 + t V1|^2 = r^2 - t^2.
  std::array<double, 40> cuts{};
  int n_cuts = 0;
  cuts[n_cuts++] = t_lo;
  cuts[n_cuts++] = t_hi;
  const auto add_roots = [&](double qa, double qb, double qc) {
    // qa t^2 + qb t + qc = 0
    if (std::abs(qa) < 1e-300) return;
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc < 0.0) return;
    const double root = std::sqrt(disc);
    for (double t : {(-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa)}) {
      if (t > t_lo && t < t_hi && n_cuts < static_cast<int>(cuts.size())) cuts[n_cuts++] = t;
    }
  };
  for (int k = 0; k < n_lines; ++k) {
    const HalfPlane& l = lines[k];
    const double mu2 = l.m.u * l.m.u + l.m.v * l.m.v;
    add_roots(l.beta * l.beta + mu2, -2.0 * l.c0 * l.beta, l.c0 * l.c0 - mu2 * r * r);
    for (int j = k + 1; j < n_lines; ++j) {
      const HalfPlane& q = lines[j];
      const double det = l.m.u * q.m.v - l.m.v * q.m.u;
      if (std::abs(det) < 1e-12) continue;
      // Solve [l.m; q.m] V = (c_l, c_q), c = c0 - t beta.
      const Vec2 v0{(l.c0 * q.m.v - q.c0 * l.m.v) / det, (l.m.u * q.c0 - q.m.u * l.c0) / det};
      const Vec2 v1{(-l.beta * q.m.v + q.beta * l.m.v) / det,
                    (-l.m.u * q.beta + q.m.u * l.beta) / det};
      add_roots(v1.u * v1.u + v1.v * v1.v + 1.0, 2.0 * (v0.u * v1.u + v0.v * v1.v),
                v0.u * v0.u + v0.v * v0.v - r * r);
    }
  }
  // The ball's poles are square-root ends of the slice radius.
  std::sort(cuts.begin(), cuts.begin() + n_cuts);
  const GaussRule& rule = mapped_rule();
  double volume = 0.0;
  for (int piece = 0; piece + 1 < n_cuts; ++piece) {
    const double t0 = cuts[piece];
    const double length = cuts[piece + 1] - t0;
    if (!(length > 0.0)) continue;
    double sum = 0.0;
    for (int k = 0; k < GAUSS_POINTS; ++k) {
      const double t = t0 + length * rule.u[k];
      const double a = std::sqrt(std::max(0.0, (r - t) * (r + t)));
      sum += rule.weight[k] * disc_in_half_planes(a, lines.data(), n_lines, t);
    }
    volume += length * sum;
  }
  return volume;
}

/// Reads the planes of the wall distance over the ball (c, r) off check points; false when the
/// distance there is not the minimum of at most MAX_LOCAL_PLANES planes.
bool local_planes(const geometry::Container& container, const core::Vec3& c, double r,
                  std::array<LocalPlane, MAX_LOCAL_PLANES>& planes, int& n_planes) {
  std::array<core::Vec3, 33> points{};
  int n_points = 0;
  points[n_points++] = c;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const core::Vec3 u{static_cast<double>(dx), static_cast<double>(dy),
                           static_cast<double>(dz)};
        points[n_points++] = c + (r / norm(u)) * u;
        if (std::abs(dx) + std::abs(dy) + std::abs(dz) == 1) points[n_points++] = c + (0.5 * r) * u;
      }
    }
  }
  const double tolerance = 1e-9 * r + 1e-13 * (norm(c) + r);
  std::array<double, 33> value{};
  n_planes = 0;
  for (int i = 0; i < n_points; ++i) {
    core::Vec3 normal;
    value[i] = container.signed_distance(points[i], &normal);
    const core::Vec3 offset = points[i] - c;
    const double h = value[i] - dot(normal, offset);  // the plane's value at the centre
    bool known = false;
    for (int k = 0; k < n_planes && !known; ++k) {
      known = norm(planes[k].n - normal) < 1e-9 && std::abs(planes[k].h - h) <= tolerance;
    }
    if (known) continue;
    if (n_planes == MAX_LOCAL_PLANES) return false;
    planes[n_planes++] = {h, normal};
  }
  // The model: the distance at every check point is the least of the planes there.
  const auto model = [&](const core::Vec3& offset) {
    double least = INF;
    for (int k = 0; k < n_planes; ++k) least = std::min(least, planes[k].h + dot(planes[k].n, offset));
    return least;
  };
  for (int i = 0; i < n_points; ++i) {
    if (std::abs(model(points[i] - c) - value[i]) > tolerance) return false;
  }
  // A wall not yet seen would first show where the model is deepest on the ball's surface:
  // along the sums of two or more of the planes' normals. Those points are checked too; a new
  // plane found there joins the model, and the check is repeated.
  for (int round = 0; round < MAX_LOCAL_PLANES; ++round) {
    bool grown = false;
    for (int subset = 1; subset < (1 << n_planes) && !grown; ++subset) {
      if ((subset & (subset - 1)) == 0) continue;  // single planes: their poles are sampled
      core::Vec3 direction{0.0, 0.0, 0.0};
      for (int k = 0; k < n_planes; ++k) {
        if (subset & (1 << k)) direction += planes[k].n;
      }
      const double length = norm(direction);
      if (!(length > 1e-9)) continue;
      const core::Vec3 offset = (r / length) * direction;
      core::Vec3 normal;
      const double v = container.signed_distance(c + offset, &normal);
      const double expected = model(offset);
      if (std::abs(v - expected) <= tolerance) continue;
      if (v > expected || n_planes == MAX_LOCAL_PLANES) return false;
      planes[n_planes++] = {v - dot(normal, offset), normal};
      grown = true;
    }
    if (!grown) return true;
    for (int i = 0; i < n_points; ++i) {
      if (std::abs(model(points[i] - c) - value[i]) > tolerance) return false;
    }
  }
  return false;
}

/// Volume of the cube of edge h about the origin where every plane (value h_k at the origin,
/// normal n_k) is >= w: slices across z are the square cut by half-planes, polygons whose
/// corners move linearly in z, so that the area is a quadratic in z between the heights where
/// the cut changes shape (a line through a corner of the square, two lines meeting on its side,
/// three lines meeting): the two-point Gauss rule on each piece is exact.
double cube_within_planes(double h, const LocalPlane* planes, int n_planes, double w) {
  const double half = 0.5 * h;
  double t_lo = -half;
  double t_hi = half;
  std::array<HalfPlane, MAX_LOCAL_PLANES> lines{};
  int n_lines = 0;
  for (int k = 0; k < n_planes; ++k) {
    const LocalPlane& p = planes[k];
    const HalfPlane line{{p.n.x, p.n.y}, w - p.h, p.n.z};
    if (std::hypot(line.m.u, line.m.v) < 1e-12) {
      if (line.beta > 0.0) t_lo = std::max(t_lo, line.c0 / line.beta);
      if (line.beta < 0.0) t_hi = std::min(t_hi, line.c0 / line.beta);
      continue;
    }
    lines[n_lines++] = line;
  }
  if (!(t_hi > t_lo)) return 0.0;
  std::array<double, 64> cuts{};
  int n_cuts = 0;
  cuts[n_cuts++] = t_lo;
  cuts[n_cuts++] = t_hi;
  const auto add_root = [&](double slope, double value) {  // slope t + value = 0
    if (std::abs(slope) < 1e-300) return;
    const double t = -value / slope;
    if (t > t_lo && t < t_hi && n_cuts < static_cast<int>(cuts.size())) cuts[n_cuts++] = t;
  };
  for (int k = 0; k < n_lines; ++k) {
    const HalfPlane& l = lines[k];
    for (double cu : {-half, half}) {
      for (double cv : {-half, half}) add_root(l.beta, l.m.u * cu + l.m.v * cv - l.c0);
    }
    for (int j = k + 1; j < n_lines; ++j) {
      const HalfPlane& q = lines[j];
      const double det = l.m.u * q.m.v - l.m.v * q.m.u;
      if (std::abs(det) < 1e-12) continue;
      const Vec2 v0{(l.c0 * q.m.v - q.c0 * l.m.v) / det, (l.m.u * q.c0 - q.m.u * l.c0) / det};
      const Vec2 v1{(-l.beta * q.m.v + q.beta * l.m.v) / det,
                    (-l.m.u * q.beta + q.m.u * l.beta) / det};
      for (double side : {-half, half}) {
        add_root(v1.u, v0.u - side);
        add_root(v1.v, v0.v - side);
      }
      for (int i = j + 1; i < n_lines; ++i) {
        const HalfPlane& o = lines[i];
        // o.m.(v0 + t v1) = o.c0 - t o.beta
        add_root(o.m.u * v1.u + o.m.v * v1.v + o.beta, o.m.u * v0.u + o.m.v * v0.v - o.c0);
      }
    }
  }
  std::sort(cuts.begin(), cuts.begin() + n_cuts);
  const double g = 0.5 / std::sqrt(3.0);
  double volume = 0.0;
  for (int piece = 0; piece + 1 < n_cuts; ++piece) {
    const double t0 = cuts[piece];
    const double length = cuts[piece + 1] - t0;
    if (!(length > 0.0)) continue;
    double sum = 0.0;
    for (double u : {0.5 - g, 0.5 + g}) {
      const double t = t0 + length * u;
      const ClippedSquare poly(half, lines.data(), n_lines, t);
      const int n = poly.n;
      double area = 0.0;
      for (int i = 0; i < n; ++i) {
        const Vec2& p = poly[i];
        const Vec2& q = poly[(i + 1) % n];
        area += 0.5 * (p.u * q.v - p.v * q.u);
      }
      sum += 0.5 * std::max(0.0, area);
    }
    volume += length * sum;
  }
  return volume;
}

/// Planes of the wall distance over the cube of edge h about `centre`, from its 5^3 lattice
/// points (spacing h/4); false unless the distance at every one inside the container is the
/// least of at most MAX_LOCAL_PLANES planes, and the planes put every one outside outside.
bool cube_planes(const geometry::Container& container, const core::Vec3& centre, double h,
                 std::array<LocalPlane, MAX_LOCAL_PLANES>& planes, int& n_planes) {
  std::array<core::Vec3, 125> offsets{};
  std::array<double, 125> value{};
  int n_points = 0;
  for (int i = -2; i <= 2; ++i) {
    for (int j = -2; j <= 2; ++j) {
      for (int k = -2; k <= 2; ++k) offsets[n_points++] = {0.25 * h * i, 0.25 * h * j, 0.25 * h * k};
    }
  }
  const double tolerance = 1e-9 * h + 1e-13 * (norm(centre) + h);
  n_planes = 0;
  for (int i = 0; i < n_points; ++i) {
    core::Vec3 normal;
    value[i] = container.signed_distance(centre + offsets[i], &normal);
    if (value[i] < 0.0) continue;  // outside: only required to be outside in the model
    const double v = value[i] - dot(normal, offsets[i]);
    bool known = false;
    for (int k = 0; k < n_planes && !known; ++k) {
      known = norm(planes[k].n - normal) < 1e-9 && std::abs(planes[k].h - v) <= tolerance;
    }
    if (known) continue;
    if (n_planes == MAX_LOCAL_PLANES) return false;
    planes[n_planes++] = {v, normal};
  }
  if (n_planes == 0) return false;
  for (int i = 0; i < n_points; ++i) {
    double least = INF;
    for (int k = 0; k < n_planes; ++k) least = std::min(least, planes[k].h + dot(planes[k].n, offsets[i]));
    if (value[i] < 0.0 ? least > tolerance : std::abs(least - value[i]) > tolerance) return false;
  }
  return true;
}

/// Spreads the cube (edge h) over the bins by its exact planes model; the part below 0 dropped.
void add_cube_by_planes(const Profile& profile, double width, double h, const LocalPlane* planes,
                        int n_planes, std::vector<double>& bins) {
  double w_lo = INF;
  double w_hi = INF;
  for (int k = 0; k < n_planes; ++k) {
    const double spread = 0.5 * h * (std::abs(planes[k].n.x) + std::abs(planes[k].n.y) +
                                     std::abs(planes[k].n.z));
    w_lo = std::min(w_lo, planes[k].h - spread);
    w_hi = std::min(w_hi, planes[k].h + spread);
  }
  if (w_hi <= 0.0) return;
  const double full = h * h * h;
  const std::size_t n_bins = bins.size();
  const std::size_t first = bin_of(profile, width, std::max(0.0, w_lo));
  const std::size_t last = bin_of(profile, width, w_hi);
  const auto g = [&](double w) {
    if (w <= w_lo) return full;
    if (w >= w_hi) return 0.0;
    return cube_within_planes(h, planes, n_planes, w);
  };
  double previous = g(profile.lower[first]);
  for (std::size_t b = first; b <= last; ++b) {
    const double value = b + 1 == n_bins ? 0.0 : g(profile.upper[b]);
    bins[b] += previous - value;
    previous = value;
  }
}

/// Cells per edge of the container's lattice of the general quadrature: cells of about four
/// bins, no more than this many along the longest edge, refined where needed.
constexpr int MAX_LATTICE_CELLS = 128;
/// Levels of refinement (each halves the cell) below a lattice cell or a sphere's cube.
constexpr int MAX_REFINEMENT = 4;
/// Initial cells per edge of a sphere's bounding cube.
constexpr int SPHERE_CELLS = 4;

/// The general quadrature's cell: a cube of edge h about `centre`. Cells wholly within one bin
/// take their whole volume there; cells where the wall distance is not affine (within
/// tol, tested at the 8 corners), or that cross the surface of `ball` (when given), are halved
/// up to MAX_REFINEMENT times; the rest are spread by the affine model.
struct CellQuadrature {
  const geometry::Container& container;
  const Profile& profile;
  double width;
  double tolerance;
  const core::Vec3* ball_centre = nullptr;
  double ball_radius = 0.0;

  void add(const core::Vec3& centre, double h, int level, std::vector<double>& bins) const {
    const double half_diagonal = 0.5 * std::sqrt(3.0) * h;
    bool inside_ball = true;
    double ball_distance = 0.0;
    if (ball_centre) {
      ball_distance = norm(centre - *ball_centre);
      if (ball_distance - half_diagonal >= ball_radius) return;
      inside_ball = ball_distance + half_diagonal <= ball_radius;
    }
    core::Vec3 normal;
    const double w = container.signed_distance(centre, &normal);
    if (w + half_diagonal <= 0.0) return;  // wholly outside (the distance is 1-Lipschitz)
    const double volume = h * h * h;
    if (inside_ball && w - half_diagonal >= 0.0 &&
        bin_of(profile, width, w - half_diagonal) == bin_of(profile, width, w + half_diagonal)) {
      bins[bin_of(profile, width, w)] += volume;
      return;
    }
    if (level < MAX_REFINEMENT) {
      bool refine = !inside_ball;
      for (int corner = 0; corner < 8 && !refine; ++corner) {
        const core::Vec3 offset{(corner & 1 ? 0.5 : -0.5) * h, (corner & 2 ? 0.5 : -0.5) * h,
                                (corner & 4 ? 0.5 : -0.5) * h};
        const double wc = container.signed_distance(centre + offset, nullptr);
        refine = std::abs(wc - (w + dot(normal, offset))) > tolerance;
      }
      if (refine && !ball_centre) {
        // A lattice cell across a medial surface or a convex edge: exact by its planes.
        std::array<LocalPlane, MAX_LOCAL_PLANES> planes{};
        int n_planes = 0;
        if (cube_planes(container, centre, h, planes, n_planes)) {
          std::array<LocalPlane, MAX_LOCAL_PLANES> local = planes;
          add_cube_by_planes(profile, width, h, local.data(), n_planes, bins);
          return;
        }
      }
      if (refine) {
        for (int child = 0; child < 8; ++child) {
          const core::Vec3 offset{(child & 1 ? 0.25 : -0.25) * h, (child & 2 ? 0.25 : -0.25) * h,
                                  (child & 4 ? 0.25 : -0.25) * h};
          add(centre + offset, 0.5 * h, level + 1, bins);
        }
        return;
      }
    }
    if (!inside_ball && ball_distance > ball_radius) return;  // finest level: by the centre
    const std::array<core::Vec3, 3> edges = {core::Vec3{h, 0.0, 0.0}, core::Vec3{0.0, h, 0.0},
                                             core::Vec3{0.0, 0.0, h}};
    add_affine_cell(profile, width, w, normal, edges, volume, bins);
  }
};

void general_bin_volumes(const geometry::Container& container, double width, Profile& profile) {
  const core::Aabb box = container.bounding_box();
  const core::Vec3 extent = box.extent();
  const double longest = std::max({extent.x, extent.y, extent.z});
  const double h = std::max(4.0 * width, longest / MAX_LATTICE_CELLS);
  std::array<int, 3> cells{};
  for (int axis = 0; axis < 3; ++axis) {
    cells[axis] = std::max(1, static_cast<int>(std::ceil(extent[axis] / h)));
  }
  const CellQuadrature quadrature{container, profile, width, 1e-4 * width};
  const std::size_t n_bins = profile.bin_volume.size();
  std::vector<std::vector<double>> partial(static_cast<std::size_t>(cells[2]));
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < cells[2]; ++k) {
    std::vector<double> bins(n_bins, 0.0);
    for (int j = 0; j < cells[1]; ++j) {
      for (int i = 0; i < cells[0]; ++i) {
        const core::Vec3 centre{box.lower.x + (i + 0.5) * h, box.lower.y + (j + 0.5) * h,
                                box.lower.z + (k + 0.5) * h};
        quadrature.add(centre, h, 0, bins);
      }
    }
    partial[static_cast<std::size_t>(k)] = std::move(bins);
  }
  for (const std::vector<double>& bins : partial) {
    for (std::size_t b = 0; b < n_bins; ++b) profile.bin_volume[b] += bins[b];
  }
  // The lattice's total is rescaled to the container's volume (exact for every shape here).
  double sum = 0.0;
  for (double v : profile.bin_volume) sum += v;
  if (sum > 0.0) {
    const double factor = container.volume() / sum;
    for (double& v : profile.bin_volume) v *= factor;
  }
}

void general_sphere_cells(const geometry::Container& container, const Profile& profile,
                          double width, const core::Vec3& c, double r, std::vector<double>& bins) {
  const double full = ball_volume(r);
  const double wc = container.signed_distance(c, nullptr);
  if (wc - r >= 0.0) {  // fast path: the whole ball within one bin
    const std::size_t b0 = bin_of(profile, width, wc - r);
    if (b0 == bin_of(profile, width, wc + r)) {
      bins[b0] += full;
      return;
    }
  }
  std::array<LocalPlane, MAX_LOCAL_PLANES> planes{};
  int n_planes = 0;
  // Spheres touching a wall may cross it by rounding (the packings are verified to 1e-9 r).
  if (wc >= r * (1.0 - 1e-9) && local_planes(container, c, r, planes, n_planes)) {
    if (n_planes == 1) {  // one wall: the bins are spherical zones (exact)
      add_increasing(profile, width, planes[0].h - r, planes[0].h + r, 0.0, full,
                     [&](double w) { return ball_below(w, planes[0].h, r); }, bins);
      return;
    }
    // Several planes: G(w), the ball where every plane is >= w, from the slices; decreasing
    // from the full ball (at the least of the planes' minima over the ball) to 0.
    double w_lo = INF;
    double w_hi = INF;
    for (int k = 0; k < n_planes; ++k) {
      w_lo = std::min(w_lo, planes[k].h - r);
      w_hi = std::min(w_hi, planes[k].h + r);
    }
    const std::size_t n_bins = bins.size();
    const std::size_t first = bin_of(profile, width, w_lo);
    const std::size_t last = bin_of(profile, width, w_hi);
    const auto g = [&](double w) {
      if (w <= w_lo) return full;
      if (w >= w_hi) return 0.0;
      return ball_within_planes(r, planes.data(), n_planes, w);
    };
    double previous = g(profile.lower[first]);
    for (std::size_t b = first; b <= last; ++b) {
      const double value = b + 1 == n_bins ? 0.0 : g(profile.upper[b]);
      bins[b] += previous - value;
      previous = value;
    }
    return;
  }
  std::vector<double> own(bins.size(), 0.0);
  CellQuadrature quadrature{container, profile, width, 1e-4 * width};
  quadrature.ball_centre = &c;
  quadrature.ball_radius = r;
  const double h = 2.0 * r / SPHERE_CELLS;
  for (int k = 0; k < SPHERE_CELLS; ++k) {
    for (int j = 0; j < SPHERE_CELLS; ++j) {
      for (int i = 0; i < SPHERE_CELLS; ++i) {
        const core::Vec3 centre{c.x - r + (i + 0.5) * h, c.y - r + (j + 0.5) * h,
                                c.z - r + (k + 0.5) * h};
        quadrature.add(centre, h, 0, own);
      }
    }
  }
  // A sphere inside the container has exactly its own volume: the cells' total is rescaled to
  // it (the ball's surface is resolved only to the finest cells).
  double sum = 0.0;
  for (double v : own) sum += v;
  const double factor = wc >= r && sum > 0.0 ? full / sum : 1.0;
  for (std::size_t b = 0; b < bins.size(); ++b) bins[b] += own[b] * factor;
}

// ---------------------------------------------------------------------------------------------
// Shapes
// ---------------------------------------------------------------------------------------------

/// Centre coordinate z wrapped into the period [z0, z0 + period) when periodic.
double wrapped(double z, double z0, double period) {
  double u = std::fmod(z - z0, period);
  if (u < 0.0) u += period;
  return z0 + u;
}

}  // namespace

double Profile::packing_fraction(std::size_t i) const {
  return bin_volume[i] > 0.0 ? sphere_volume[i] / bin_volume[i] : 0.0;
}

double packing_fraction(const Spheres& spheres, const geometry::Container& container) {
  double volume = 0.0;
  for (double r : spheres.radii) volume += ball_volume(r);
  return volume / container.volume();
}

Profile radial_profile(const Spheres& spheres, const geometry::Container& container,
                       const ProfileParameters& parameters) {
  const char* who = "radial_profile";
  const double width = checked_bin_width(spheres, parameters, who);
  if (const auto* sphere = dynamic_cast<const geometry::Sphere*>(&container)) {
    const double big_r = sphere->radius();
    Profile profile = make_bins("r", 0.0, big_r, width, who);
    for (std::size_t b = 0; b < profile.lower.size(); ++b) {
      profile.bin_volume[b] = ball_volume(profile.upper[b]) - ball_volume(profile.lower[b]);
    }
    accumulate_spheres(spheres, profile, [&](std::size_t i, std::vector<double>& bins) {
      const double r = spheres.radii[i];
      const double d = norm(spheres.centres[i]);
      add_increasing(profile, width, std::max(0.0, d - r), d + r, 0.0, ball_volume(r),
                     [&](double rho) { return ball_in_ball(rho, r, d); }, bins);
    });
    return profile;
  }
  double inner = 0.0;
  double outer = 0.0;
  double height = 0.0;
  if (const auto* cylinder = dynamic_cast<const geometry::Cylinder*>(&container)) {
    outer = cylinder->radius();
    height = cylinder->height();
  } else if (const auto* annulus = dynamic_cast<const geometry::Annulus*>(&container)) {
    inner = annulus->inner_radius();
    outer = annulus->outer_radius();
    height = annulus->height();
  } else {
    throw std::invalid_argument(
        "radial_profile: container must be a cylinder, an annulus or a sphere (got '" +
        container.shape() + "')");
  }
  Profile profile = make_bins("r", inner, outer, width, who);
  for (std::size_t b = 0; b < profile.lower.size(); ++b) {
    const double lo = profile.lower[b];
    const double hi = profile.upper[b];
    profile.bin_volume[b] = PI * (hi - lo) * (hi + lo) * height;
  }
  accumulate_spheres(spheres, profile, [&](std::size_t i, std::vector<double>& bins) {
    const double r = spheres.radii[i];
    const core::Vec3& c = spheres.centres[i];
    add_shells(profile, width, std::hypot(c.x, c.y), r, 0.0, 1.0, false, bins);
  });
  return profile;
}

Profile axial_profile(const Spheres& spheres, const geometry::Container& container,
                      const ProfileParameters& parameters) {
  const char* who = "axial_profile";
  const double width = checked_bin_width(spheres, parameters, who);
  const core::Aabb box = container.bounding_box();
  const double z0 = box.lower.z;
  const double z1 = box.upper.z;
  Profile profile = make_bins("z", z0, z1, width, who);
  // Container volume below height z, per shape.
  std::function<double(double)> below;
  if (const auto* b = dynamic_cast<const geometry::Box*>(&container)) {
    const double area = b->edges().x * b->edges().y;
    below = [area, z0](double z) { return area * (z - z0); };
  } else if (const auto* p = dynamic_cast<const geometry::PeriodicBox*>(&container)) {
    const double area = p->edges().x * p->edges().y;
    below = [area, z0](double z) { return area * (z - z0); };
  } else if (const auto* cyl = dynamic_cast<const geometry::Cylinder*>(&container)) {
    const double area = PI * cyl->radius() * cyl->radius();
    below = [area, z0](double z) { return area * (z - z0); };
  } else if (const auto* ann = dynamic_cast<const geometry::Annulus*>(&container)) {
    const double ri = ann->inner_radius();
    const double ro = ann->outer_radius();
    const double area = PI * (ro - ri) * (ro + ri);
    below = [area, z0](double z) { return area * (z - z0); };
  } else if (const auto* sph = dynamic_cast<const geometry::Sphere*>(&container)) {
    const double big_r = sph->radius();
    below = [big_r](double z) { return ball_below(z, 0.0, big_r); };
  } else if (const auto* mesh = dynamic_cast<const geometry::TriangleMesh*>(&container)) {
    below = [mesh](double z) { return mesh_volume_below(*mesh, z); };
  } else {
    throw std::invalid_argument("axial_profile: no cross-section for container shape '" +
                                container.shape() + "'");
  }
  for (std::size_t b = 0; b < profile.lower.size(); ++b) {
    profile.bin_volume[b] = below(profile.upper[b]) - below(profile.lower[b]);
  }
  const bool periodic = container.periodic_axes()[2];
  const double period = z1 - z0;
  accumulate_spheres(spheres, profile, [&](std::size_t i, std::vector<double>& bins) {
    const double r = spheres.radii[i];
    const double c = periodic ? wrapped(spheres.centres[i].z, z0, period) : spheres.centres[i].z;
    const auto add_image = [&](double cz) {
      add_increasing(profile, width, cz - r, cz + r, 0.0, ball_volume(r),
                     [&](double z) { return ball_below(z, cz, r); }, bins);
    };
    add_image(c);
    if (periodic) {
      // Images reaching into the period from below and above (several when r > period).
      for (double shift = period; c - shift + r > z0; shift += period) add_image(c - shift);
      for (double shift = period; c + shift - r < z1; shift += period) add_image(c + shift);
    }
  });
  return profile;
}

Profile wall_distance_profile(const Spheres& spheres, const geometry::Container& container,
                              const ProfileParameters& parameters) {
  const char* who = "wall_distance_profile";
  const double width = checked_bin_width(spheres, parameters, who);
  const std::array<bool, 3> periodic = container.periodic_axes();
  if (periodic[0] && periodic[1] && periodic[2]) {
    throw std::invalid_argument("wall_distance_profile: container has no walls (got '" +
                                container.shape() + "', periodic along x, y and z)");
  }
  const double depth = container.inradius();
  Profile profile = make_bins("wall_distance", 0.0, depth, width, who);
  const std::size_t n_bins = profile.lower.size();

  // Analytic shapes: the points at least w from every wall form a shape of the same kind
  // (the box, cylinder, annulus or ball shrunk by w), whose volume is a closed form and whose
  // intersection with a sphere is a sphere-sphere lens or a slice integral.
  std::function<double(double)> region_volume;  // volume of {wall distance >= w}
  std::function<double(std::size_t, double)> sphere_in_region;
  // Exact fast paths: a sphere whose wall distance is, over all of it, the distance to one plane
  // wall (spherical caps) or to one cylindrical wall (the shells of the radial profile); returns
  // false when the sphere sees more than one wall (edges, rims, corners, medial surfaces).
  std::function<bool(std::size_t, std::vector<double>&)> one_wall;
  const auto add_caps = [&](double height, double r, std::vector<double>& bins) {
    // The sphere's material with height above the wall in each bin; the last bin open.
    const double full = ball_volume(r);
    add_increasing(profile, width, height - r, height + r, 0.0, full,
                   [&](double w) { return ball_below(w, height, r); }, bins);
  };
  if (const auto* b = dynamic_cast<const geometry::Box*>(&container)) {
    const core::Vec3 l = b->edges();
    region_volume = [l, periodic](double w) {
      double v = 1.0;
      for (int axis = 0; axis < 3; ++axis) v *= periodic[axis] ? l[axis] : std::max(0.0, l[axis] - 2.0 * w);
      return v;
    };
    sphere_in_region = [&spheres, l, periodic](std::size_t i, double w) {
      const core::Vec3& c = spheres.centres[i];
      const double r = spheres.radii[i];
      const double x0 = periodic[0] ? -INF : w;
      const double x1 = periodic[0] ? INF : l.x - w;
      const double y0 = periodic[1] ? -INF : w;
      const double y1 = periodic[1] ? INF : l.y - w;
      const double t0 = periodic[2] ? -INF : w - c.z;
      const double t1 = periodic[2] ? INF : l.z - w - c.z;
      if (x1 <= x0 || y1 <= y0 || t1 <= t0) return 0.0;
      const double cx = periodic[0] ? 0.0 : c.x;
      const double cy = periodic[1] ? 0.0 : c.y;
      // Tangencies: the slice disc touching a side line or reaching a corner of the rectangle.
      std::array<double, 8> critical{};
      int n = 0;
      const std::array<double, 2> xs = {x0, x1};
      const std::array<double, 2> ys = {y0, y1};
      for (double x : xs) {
        if (std::isfinite(x)) critical[n++] = std::abs(x - cx);
      }
      for (double y : ys) {
        if (std::isfinite(y)) critical[n++] = std::abs(y - cy);
      }
      for (double x : xs) {
        for (double y : ys) {
          if (std::isfinite(x) && std::isfinite(y)) critical[n++] = std::hypot(x - cx, y - cy);
        }
      }
      return slice_integral(r, t0, t1, critical.data(), n, [&](double a) {
        return disc_in_rectangle(a, cx, cy, x0, x1, y0, y1);
      });
    };
    one_wall = [&spheres, l, periodic, &add_caps](std::size_t i, std::vector<double>& bins) {
      const core::Vec3& c = spheres.centres[i];
      const double r = spheres.radii[i];
      // Heights above the six faces (periodic axes have none); the nearest face is the only
      // one seen when the sphere's highest point above it is below its lowest above any other.
      std::array<double, 6> height{};
      int n = 0;
      int nearest = -1;
      for (int axis = 0; axis < 3; ++axis) {
        if (periodic[axis]) continue;
        for (double h : {c[axis], l[axis] - c[axis]}) {
          if (nearest < 0 || h < height[nearest]) nearest = n;
          height[n++] = h;
        }
      }
      for (int f = 0; f < n; ++f) {
        if (f != nearest && height[f] - r < height[nearest] + r) return false;
      }
      add_caps(height[nearest], r, bins);
      return true;
    };
  } else if (const auto* cyl = dynamic_cast<const geometry::Cylinder*>(&container)) {
    const double big_r = cyl->radius();
    const double height = cyl->height();
    const bool ends = !periodic[2];
    region_volume = [=](double w) {
      const double rho = std::max(0.0, big_r - w);
      return PI * rho * rho * (ends ? std::max(0.0, height - 2.0 * w) : height);
    };
    sphere_in_region = [&spheres, big_r, height, ends](std::size_t i, double w) {
      const core::Vec3& c = spheres.centres[i];
      const double r = spheres.radii[i];
      const double d = std::hypot(c.x, c.y);
      return ball_in_cylinder(big_r - w, r, d, ends ? w - c.z : -INF,
                              ends ? height - w - c.z : INF);
    };
    one_wall = [&, big_r, height, ends](std::size_t i, std::vector<double>& bins) {
      const core::Vec3& c = spheres.centres[i];
      const double r = spheres.radii[i];
      const double s = std::hypot(c.x, c.y);
      const double side_lo = big_r - (s + r);  // side distance over the sphere: [lo, hi]
      const double side_hi = big_r - std::max(0.0, s - r);
      const double bottom = c.z;
      const double top = height - c.z;
      const double end_lo = ends ? std::min(bottom, top) - r : INF;
      if (side_hi <= end_lo) {
        add_shells(profile, width, s, r, big_r, -1.0, true, bins);
        return true;
      }
      if (!ends) return false;
      const double end = std::min(bottom, top);
      const double other_end = std::max(bottom, top);
      if (end + r <= side_lo && end + r <= other_end - r) {
        add_caps(end, r, bins);
        return true;
      }
      return false;
    };
  } else if (const auto* ann = dynamic_cast<const geometry::Annulus*>(&container)) {
    const double ri = ann->inner_radius();
    const double ro = ann->outer_radius();
    const double height = ann->height();
    const bool ends = !periodic[2];
    region_volume = [=](double w) {
      const double a = ri + w;
      const double b = ro - w;
      if (b <= a) return 0.0;
      return PI * (b - a) * (b + a) * (ends ? std::max(0.0, height - 2.0 * w) : height);
    };
    sphere_in_region = [&spheres, ri, ro, height, ends](std::size_t i, double w) {
      const core::Vec3& c = spheres.centres[i];
      const double r = spheres.radii[i];
      const double d = std::hypot(c.x, c.y);
      const double t0 = ends ? w - c.z : -INF;
      const double t1 = ends ? height - w - c.z : INF;
      return ball_in_cylinder(ro - w, r, d, t0, t1) - ball_in_cylinder(ri + w, r, d, t0, t1);
    };
    one_wall = [&, ri, ro, height, ends](std::size_t i, std::vector<double>& bins) {
      const core::Vec3& c = spheres.centres[i];
      const double r = spheres.radii[i];
      const double s = std::hypot(c.x, c.y);
      const double rho_lo = std::max(0.0, s - r);
      const double rho_hi = s + r;
      const double outer_lo = ro - rho_hi;
      const double outer_hi = ro - rho_lo;
      const double inner_lo = rho_lo - ri;
      const double inner_hi = rho_hi - ri;
      const double end = std::min(c.z, height - c.z);
      const double other_end = std::max(c.z, height - c.z);
      const double end_lo = ends ? end - r : INF;
      if (outer_hi <= std::min(inner_lo, end_lo)) {
        add_shells(profile, width, s, r, ro, -1.0, true, bins);
        return true;
      }
      if (inner_hi <= std::min(outer_lo, end_lo)) {
        add_shells(profile, width, s, r, ri, 1.0, true, bins);
        return true;
      }
      if (ends && end + r <= std::min(outer_lo, inner_lo) && end + r <= other_end - r) {
        add_caps(end, r, bins);
        return true;
      }
      return false;
    };
  } else if (const auto* sph = dynamic_cast<const geometry::Sphere*>(&container)) {
    const double big_r = sph->radius();
    region_volume = [big_r](double w) { return ball_volume(std::max(0.0, big_r - w)); };
    sphere_in_region = [&spheres, big_r](std::size_t i, double w) {
      return ball_in_ball(big_r - w, spheres.radii[i], norm(spheres.centres[i]));
    };
  }

  if (region_volume) {
    for (std::size_t b = 0; b < n_bins; ++b) {
      profile.bin_volume[b] = region_volume(profile.lower[b]) - region_volume(profile.upper[b]);
    }
    accumulate_spheres(spheres, profile, [&](std::size_t i, std::vector<double>& bins) {
      const double r = spheres.radii[i];
      const double wc = container.signed_distance(spheres.centres[i], nullptr);
      const double full = ball_volume(r);
      // G(w) = volume of the sphere at least w from every wall, decreasing; w in [wc - r, wc + r]
      // by the 1-Lipschitz wall distance. A sphere inside the container has G(0) = full exactly.
      const double w_min = std::max(0.0, wc - r);
      const double w_max = wc + r;
      if (w_max <= 0.0) return;
      if (wc >= r && bin_of(profile, width, w_min) == bin_of(profile, width, w_max)) {
        bins[bin_of(profile, width, w_min)] += full;  // the whole sphere within one bin
        return;
      }
      if (one_wall && one_wall(i, bins)) return;
      const std::size_t first = bin_of(profile, width, w_min);
      const std::size_t last = bin_of(profile, width, w_max);
      const auto g = [&](double w) {
        if (w <= wc - r) return full;
        if (w >= w_max) return 0.0;
        return sphere_in_region(i, w);
      };
      double previous = g(profile.lower[first]);
      for (std::size_t b = first; b <= last; ++b) {
        const double value = b + 1 == n_bins ? 0.0 : g(profile.upper[b]);
        bins[b] += previous - value;
        previous = value;
      }
    });
    return profile;
  }

  general_bin_volumes(container, width, profile);
  accumulate_spheres(spheres, profile, [&](std::size_t i, std::vector<double>& bins) {
    general_sphere_cells(container, profile, width, spheres.centres[i], spheres.radii[i], bins);
  });
  return profile;
}

}  // namespace pebblepack::analysis
