#pragma once

// Internal to the packing-factor profiles (src/analysis): the bins of a profile, and the
// accumulation of the spheres' material into them (threads over chunks, summed in order).

#include <algorithm>
#include <cstddef>
#include <exception>
#include <string>
#include <vector>

#include "pebblepack/analysis/packing_fraction_profile.h"

namespace pebblepack::analysis::profile {

/// More bins than this is a bin width far too small for the container (memory guard).
constexpr std::size_t MAX_BINS = 10'000'000;
/// Spheres per chunk of the parallel loops: partial bin sums are formed per chunk and added in
/// chunk order, so results do not depend on the number of threads.
constexpr std::size_t CHUNK = 2048;

/// The profiles' bin width: parameters.bin_width, or mean diameter / 20 when it is 0; checks the
/// spheres and the width, naming `who` in messages.
double checked_bin_width(const Spheres& spheres, const ProfileParameters& parameters,
                         const char* who);

/// Empty profile with bins of `width` from `lo` to `hi` (the last one narrower).
Profile make_bins(const std::string& coordinate, double lo, double hi, double width,
                  const char* who);

/// Index of the bin holding coordinate x (clamped to the range).
std::size_t bin_of(const Profile& profile, double width, double x);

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
                double sign, bool open_last, std::vector<double>& bins);

/// Adds to `bins` the material of a ball of radius r whose centre is `height` above a plane
/// wall, binned by its height above the wall (spherical caps); the last bin is open.
void add_caps(const Profile& profile, double width, double height, double r,
              std::vector<double>& bins);

}  // namespace pebblepack::analysis::profile
