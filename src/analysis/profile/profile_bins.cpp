#include "profile_bins.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "profile_math.h"

namespace pebblepack::analysis::profile {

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

void add_caps(const Profile& profile, double width, double height, double r,
              std::vector<double>& bins) {
  add_increasing(profile, width, height - r, height + r, 0.0, ball_volume(r),
                 [&](double w) { return ball_below(w, height, r); }, bins);
}

}  // namespace pebblepack::analysis::profile
