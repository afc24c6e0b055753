#pragma once

// The standard normal distribution: density, CDF in either tail, interval masses and the inverse
// CDF (private to src/psd). std::erfc is used for all tail probabilities; no random numbers here.

#include <cmath>
#include <limits>

namespace pebblepack::psd::detail {

constexpr double SQRT2 = 1.41421356237309504880;
constexpr double SQRT2PI = 2.50662827463100050242;

/// phi(z), the standard normal density (0 at +-infinity).
inline double normal_pdf(double z) { return std::exp(-0.5 * z * z) / SQRT2PI; }

/// Phi(z) = P(Z <= z), accurate in the lower tail.
inline double normal_cdf(double z) { return 0.5 * std::erfc(-z / SQRT2); }

/// Q(z) = 1 - Phi(z) = P(Z > z), accurate in the upper tail.
inline double normal_upper(double z) { return 0.5 * std::erfc(z / SQRT2); }

/// Phi(hi) - Phi(lo) for lo <= hi (either may be infinite), without cancellation in the tails.
inline double normal_mass(double lo, double hi) {
  if (lo >= 0.0) return normal_upper(lo) - normal_upper(hi);
  if (hi <= 0.0) return normal_cdf(hi) - normal_cdf(lo);
  return 1.0 - normal_cdf(lo) - normal_upper(hi);
}

/// Phi^-1(p) for p in (0, 1): Acklam's rational approximation (relative error 1.15e-9) refined
/// by one Halley step on std::erfc, which brings it to near full double precision. p <= 0 gives
/// -infinity, p >= 1 +infinity.
inline double inverse_normal_cdf(double p) {
  if (!(p > 0.0)) return -std::numeric_limits<double>::infinity();
  if (!(p < 1.0)) return std::numeric_limits<double>::infinity();
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double P_LOW = 0.02425;
  double x = 0.0;
  if (p < P_LOW) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - P_LOW) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // Halley's step, with the residual taken in the tail that holds x (no cancellation).
  const double e = x <= 0.0 ? normal_cdf(x) - p : (1.0 - p) - normal_upper(x);
  const double u = e * SQRT2PI * std::exp(0.5 * x * x);
  if (std::isfinite(u)) x -= u / (1.0 + 0.5 * x * u);
  return x;
}

/// The p-quantile (p in [0, 1]) of the standard normal truncated to [lo, hi] (lo < hi, either
/// may be infinite; `mass` = normal_mass(lo, hi) > 0). The target is met in whichever tail
/// keeps its precision: Q(z) = Q(hi) + (1 - p) mass when that is below 1/2, else
/// Phi(z) = Phi(lo) + p mass. The result is clamped to [lo, hi].
inline double truncated_normal_quantile(double p, double lo, double hi, double mass) {
  const double upper = normal_upper(hi) + (1.0 - p) * mass;
  const double z =
      upper < 0.5 ? -inverse_normal_cdf(upper) : inverse_normal_cdf(normal_cdf(lo) + p * mass);
  return z < lo ? lo : (z > hi ? hi : z);
}

}  // namespace pebblepack::psd::detail
