#pragma once

// Internal to the packing-factor profiles (src/analysis): exact and quadrature volumes of a ball
// cut by planes, cylinders and balls, the 16-point mapped Gauss-Legendre rule behind them, and
// the cylindrical-shell volumes of the radial and wall-distance profiles (docs/analysis.md).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace pebblepack::analysis::profile {

constexpr double PI = 3.141592653589793238462643383279502884;
constexpr double INF = std::numeric_limits<double>::infinity();

/// Volume of a ball of radius r.
inline double ball_volume(double r) { return 4.0 / 3.0 * PI * r * r * r; }

constexpr int GAUSS_POINTS = 16;

struct GaussRule {
  std::vector<double> u;       ///< nodes in [0, 1]
  std::vector<double> weight;  ///< weights, summing to 1
};

/// n-point Gauss-Legendre on [0, 1], optionally after u = (1 - cos phi) / 2.
GaussRule make_gauss_rule(int n, bool mapped);

/// The GAUSS_POINTS-point rule after the substitution u = (1 - cos phi) / 2, made once.
const GaussRule& mapped_rule();

/// The ball of radius r (centre at t = 0) integrated by slices: the sum over the pieces between
/// consecutive `cuts` (sorted; n_cuts of them) of the mapped rule applied to area(t, a), the
/// area of the slice at t whose radius is a = sqrt(r^2 - t^2). Pieces end where area() changes
/// regime, so that it is smooth on each.
template <class Area>
double sum_of_slices(double r, const double* cuts, int n_cuts, const Area& area) {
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
      piece_sum += rule.weight[k] * area(t, std::sqrt(a2));
    }
    sum += length * piece_sum;
  }
  return sum;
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
  const double sum =
      sum_of_slices(r, cuts.data(), n_cuts, [&](double, double a) { return area(a); });
  return symmetric ? 2.0 * sum : sum;
}

/// Area of the part of the disc of radius `a` within the disc of radius `rho` whose centre is
/// `d` away (a lens).
double lens_area(double rho, double a, double d);

/// Volume of the ball of radius r (centre d from the origin) inside the ball of radius rho
/// about the origin.
double ball_in_ball(double rho, double r, double d);

/// Volume of the ball of radius r centred at height c below the height z.
double ball_below(double z, double c, double r);

/// Volume of the ball of radius r (axis distance d) inside the cylinder of radius rho between
/// the heights t_lower and t_upper relative to the ball's centre.
double ball_in_cylinder(double rho, double r, double d, double t_lower, double t_upper);

/// The volume of the ball of radius r whose centre is s from the z axis between the cylinders
/// of radii edges[k] and edges[k + 1] (increasing), into out[k], k < n.
void shell_volumes(double s, double r, const double* edges, std::size_t n, double* out);

/// Area of the disc of radius a centred at (cx, cy) inside the rectangle [x0, x1] x [y0, y1]
/// (infinite bounds allowed).
double disc_in_rectangle(double a, double cx, double cy, double x0, double x1, double y0,
                         double y1);

}  // namespace pebblepack::analysis::profile
