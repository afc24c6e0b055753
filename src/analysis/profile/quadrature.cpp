#include "profile_math.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace pebblepack::analysis::profile {

// ---------------------------------------------------------------------------------------------
// Quadrature: Gauss-Legendre on [0, 1] after the substitution u = (1 - cos phi) / 2. Between two
// breakpoints the slice areas below are analytic in t except for half-integer powers of the
// distance to either end (tangencies, the poles of the sphere); the substitution makes them
// analytic in phi, so the rule converges exponentially (docs/analysis.md).
// ---------------------------------------------------------------------------------------------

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
}  // namespace pebblepack::analysis::profile
