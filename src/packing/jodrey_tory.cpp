#include "pebblepack/packing/jodrey_tory.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "pebblepack/core/random.h"
#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/grid/cell_grid.h"
#include "pebblepack/grid/close_pairs.h"
#include "pebblepack/grid/verlet_lists.h"
#include "pebblepack/packing/indexed_heap.h"
#include "pebblepack/packing/overlap_check.h"
#include "pebblepack/psd/size_distribution.h"

namespace pebblepack::packing {

namespace {

using core::Vec3;
using grid::VerletLists;

constexpr double INFINITE = std::numeric_limits<double>::infinity();
constexpr std::uint32_t NONE = 0xffffffffu;
/// Iterations between progress reports.
constexpr std::uint64_t REPORT_INTERVAL = std::uint64_t{1} << 18;
/// Image code of the unshifted image (kx = ky = kz = 0).
constexpr std::uint32_t CENTRAL_IMAGE = 13;

/// Centre (unwrapped, engine units) and size factor of one sphere, one half cache line.
struct alignas(32) Sphere {
  double x, y, z, f;
};

/// f^n for the move law of Eq. 3.
double power(double f, int n) {
  switch (n) {
    case 0:
      return 1.0;
    case 1:
      return f;
    case 2:
      return f * f;
    default:
      return f * f * f;
  }
}

/// Interleaves the low 10 bits of x, y, z (Morton order along a Z curve).
std::uint32_t morton_code(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  auto spread = [](std::uint32_t v) {
    v &= 0x3ffu;
    v = (v | (v << 16)) & 0x030000ffu;
    v = (v | (v << 8)) & 0x0300f00fu;
    v = (v | (v << 4)) & 0x030c30c3u;
    v = (v | (v << 2)) & 0x09249249u;
    return v;
  };
  return spread(x) | (spread(y) << 1) | (spread(z) << 2);
}

}  // namespace

/// Everything a Jodrey-Tory run keeps between iterations.
class JodreyToryState {
 public:
  JodreyToryState(const geometry::Container& container, std::vector<double> diameters,
                  const JodreyToryParameters& parameters, std::vector<Vec3> start_centres,
                  double outer_radius_scale);

  bool finished() const { return outer_ <= inner(); }
  bool step();
  Packing finish(std::uint64_t iterations_before_finish);
  double inner() const { return std::sqrt(heap_.top_key()); }
  double nominal() const { return volume_factor_ * outer_ * outer_ * outer_; }
  double true_fraction() const {
    const double r = inner();
    return std::isfinite(r) ? volume_factor_ * r * r * r : INFINITE;
  }
  std::pair<std::size_t, std::size_t> worst_pair() const {
    const std::uint32_t i = heap_.top();
    return {i, VerletLists::index_of(nearest_[i])};
  }
  double brute_force_inner() const;

  std::size_t size() const { return spheres_.size(); }
  std::uint64_t iterations() const { return iterations_; }
  double outer() const { return outer_; }
  double size_factor(std::size_t i) const { return spheres_[i].f; }
  Vec3 centre(std::size_t i) const { return {spheres_[i].x, spheres_[i].y, spheres_[i].z}; }

 private:
  Vec3 position(std::uint32_t i) const { return {spheres_[i].x, spheres_[i].y, spheres_[i].z}; }
  /// Squared scaled distance (delta(I,J) / (f_I + f_J))^2 of Eq. 2 for list entry `word` of i.
  double scaled2(std::uint32_t i, std::uint32_t word) const {
    const Sphere& a = spheres_[i];
    const Sphere& b = spheres_[VerletLists::index_of(word)];
    const Vec3& s = shift_[VerletLists::code_of(word)];
    const double dx = b.x + s.x - a.x;
    const double dy = b.y + s.y - a.y;
    const double dz = b.z + s.z - a.z;
    const double fs = a.f + b.f;
    return (dx * dx + dy * dy + dz * dz) / (fs * fs);
  }
  void link(std::uint32_t i, std::uint32_t j);
  void rebuild_list(std::uint32_t i);
  /// Recomputes nearest_[i] and key_[i] from i's whole list; fills scratch with each entry's
  /// squared scaled distance if given.
  void rescan(std::uint32_t i, std::vector<double>* scratch);
  void update_neighbours_of(std::uint32_t moved, const std::vector<double>& scaled2_of_entries,
                            std::uint32_t other);
  void mark_changed(std::uint32_t k);
  void mark_rescan(std::uint32_t k);
  void next_stamp();

  std::unique_ptr<geometry::PeriodicBox> box_;
  std::vector<double> diameters_;
  JodreyToryParameters parameters_;
  core::RandomEngine engine_;

  std::vector<Sphere> spheres_;
  std::vector<double> f_power_;  ///< f_I^n of Eq. 3
  std::vector<Vec3> reference_;  ///< centre at the last rebuild of the sphere's list
  std::array<Vec3, 27> shift_;   ///< periodic image vectors by image code
  grid::CellGrid grid_;          ///< spheres filed by reference position
  VerletLists lists_;            ///< symmetric: j in list(i) <=> i in list(j)
  std::vector<std::uint32_t> nearest_;  ///< list entry of each sphere's nearest neighbour
  std::vector<double> key_;             ///< squared scaled distance to that neighbour
  IndexedHeap heap_;

  // Per-iteration bookkeeping, kept to avoid allocation inside the loop.
  std::vector<std::uint32_t> stamp_;
  std::uint32_t stamp_base_ = 0;
  std::vector<std::uint32_t> changed_;
  std::vector<std::uint32_t> to_rescan_;
  std::vector<double> scratch_i_;
  std::vector<double> scratch_j_;

  double volume_factor_ = 0.0;  ///< phi_n = volume_factor_ * r_out^3
  double initial_outer_ = 0.0;  ///< r~_out(0)
  double tau_ = 1.0;            ///< r~_out / r~_out(0) of Eq. 1
  double outer_ = 0.0;          ///< r~_out
  double skin_ = 0.0;
  double half_skin2_ = 0.0;
  double initial_nominal_ = 1.0;
  std::uint64_t iterations_ = 0;
};

JodreyToryState::JodreyToryState(const geometry::Container& container,
                                 std::vector<double> diameters,
                                 const JodreyToryParameters& parameters,
                                 std::vector<Vec3> start_centres, double outer_radius_scale)
    : diameters_(std::move(diameters)),
      parameters_(parameters),
      engine_(core::make_random_engine(parameters.seed)),
      grid_({{0, 0, 0}, {1, 1, 1}}, {true, true, true}, 1.0, 0),
      lists_(0, 1) {
  parameters_.validate();
  const auto* box = dynamic_cast<const geometry::PeriodicBox*>(&container);
  if (box == nullptr) {
    throw std::invalid_argument(fmt::format(
        "JodreyTory: container shape '{}' is not supported yet (only periodic_box)",
        container.shape()));
  }
  box_ = std::make_unique<geometry::PeriodicBox>(*box);
  psd::validate_diameters(diameters_, "JodreyTory");
  const std::size_t n = diameters_.size();
  if (n < 2) throw std::invalid_argument("JodreyTory: at least 2 spheres are needed (got 1)");
  if (n > VerletLists::MAX_ITEMS) {
    throw std::invalid_argument(
        fmt::format("JodreyTory: at most {} spheres (got {})", VerletLists::MAX_ITEMS, n));
  }
  if (!start_centres.empty() && start_centres.size() != n) {
    throw std::invalid_argument(fmt::format("JodreyTory: {} start centres for {} spheres",
                                            start_centres.size(), n));
  }

  const double d_max = *std::max_element(diameters_.begin(), diameters_.end());
  const Vec3 edges = box_->edges();
  const double volume = box_->volume();

  // Start positions: uniform in the box, then renumbered along a Morton curve so that spheres
  // near in space are near in memory.
  std::vector<Vec3> centres = std::move(start_centres);
  const bool renumber = centres.empty();
  if (renumber) {
    centres.reserve(n);
    for (std::size_t i = 0; i < n; ++i) centres.push_back(box_->sample_interior(engine_, 0.0));
    std::vector<std::uint32_t> order(n);
    std::vector<std::uint32_t> code(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 w = box_->wrap(centres[i]);
      auto cell = [&](int a) {
        return static_cast<std::uint32_t>(std::min(1023.0, std::floor(w[a] / edges[a] * 1024.0)));
      };
      code[i] = morton_code(cell(0), cell(1), cell(2));
    }
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return code[a] != code[b] ? code[a] < code[b] : a < b;
    });
    std::vector<Vec3> sorted_centres(n);
    std::vector<double> sorted_diameters(n);
    for (std::size_t k = 0; k < n; ++k) {
      sorted_centres[k] = centres[order[k]];
      sorted_diameters[k] = diameters_[order[k]];
    }
    centres.swap(sorted_centres);
    diameters_.swap(sorted_diameters);
  }

  spheres_.resize(n);
  f_power_.resize(n);
  double sum_f3 = 0.0;
  double sum_f = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double f = diameters_[i] / d_max;
    spheres_[i] = {centres[i].x, centres[i].y, centres[i].z, f};
    f_power_[i] = power(f, parameters_.move_exponent);
    sum_f3 += f * f * f;
    sum_f += f;
  }
  volume_factor_ = 4.0 / 3.0 * std::numbers::pi * sum_f3 / volume;
  // r~_out(0) gives phi_n = 1 unless the caller fixes it.
  initial_outer_ = outer_radius_scale > 0.0 ? outer_radius_scale : std::cbrt(1.0 / volume_factor_);
  outer_ = initial_outer_;
  initial_nominal_ = nominal();
  skin_ = parameters_.verlet_skin * 2.0 * initial_outer_ * (sum_f / static_cast<double>(n));
  half_skin2_ = 0.25 * skin_ * skin_;

  // Minimum image must be unique for every pair in reach.
  const double reach = 2.0 * initial_outer_ + skin_;  // largest pair cutoff (f_max = 1)
  const double min_edge = std::min({edges.x, edges.y, edges.z});
  if (reach >= 0.5 * min_edge) {
    throw std::invalid_argument(fmt::format(
        "JodreyTory: too few spheres for a periodic box: the largest spheres' contact range is "
        "{:.3f} of the box edge at phi_n = 1 and must stay below 0.5 (got N = {}; use more "
        "spheres)",
        reach / min_edge, n));
  }

  for (int kz = -1; kz <= 1; ++kz) {
    for (int ky = -1; ky <= 1; ++ky) {
      for (int kx = -1; kx <= 1; ++kx) {
        shift_[(kx + 1) + 3 * (ky + 1) + 9 * (kz + 1)] = {kx * edges.x, ky * edges.y,
                                                           kz * edges.z};
      }
    }
  }

  grid_ = grid::CellGrid(box_->bounding_box(), {true, true, true}, reach, n);
  // Room for the expected number of neighbours of a mean sphere in reach at phi_n = 1, with
  // margin; larger spheres' lists grow on demand.
  const double mean_cut = 2.0 * initial_outer_ * (sum_f / static_cast<double>(n)) + skin_;
  const double expected =
      static_cast<double>(n) / volume * 4.0 / 3.0 * std::numbers::pi * mean_cut * mean_cut * mean_cut;
  lists_ = VerletLists(n, static_cast<std::uint32_t>(std::ceil(1.5 * expected)) + 8);
  reference_ = centres;
  for (std::uint32_t i = 0; i < n; ++i) {
    grid_.for_each_near(reference_[i], [&](std::uint32_t j) { link(i, j); });
    grid_.insert(i, reference_[i]);
  }

  nearest_.assign(n, NONE);
  key_.assign(n, INFINITE);
  for (std::uint32_t i = 0; i < n; ++i) rescan(i, nullptr);
  heap_ = IndexedHeap(key_);

  stamp_.assign(n, 0);
  changed_.reserve(256);
  to_rescan_.reserve(256);
}

void JodreyToryState::link(std::uint32_t i, std::uint32_t j) {
  Vec3 d = reference_[j] - reference_[i];
  const Vec3 edges = box_->edges();
  int k[3];
  for (int a = 0; a < 3; ++a) {
    // Round to the nearest whole period by truncation (one instruction, unlike nearbyint).
    const double t = d[a] / edges[a];
    k[a] = -static_cast<int>(t + (t >= 0.0 ? 0.5 : -0.5));
    d[a] += k[a] * edges[a];
  }
  const double cut = (spheres_[i].f + spheres_[j].f) * outer_ + skin_;
  if (core::norm2(d) >= cut * cut) return;
  const auto code = static_cast<std::uint32_t>((k[0] + 1) + 3 * (k[1] + 1) + 9 * (k[2] + 1));
  lists_.append(i, VerletLists::entry(j, code));
  lists_.append(j, VerletLists::entry(i, 26 - code));
}

void JodreyToryState::rebuild_list(std::uint32_t i) {
  for (const std::uint32_t* w = lists_.begin(i); w != lists_.end(i); ++w) {
    const std::uint32_t k = VerletLists::index_of(*w);
    lists_.remove(k, i);
    if (VerletLists::index_of(nearest_[k]) == i) mark_rescan(k);
  }
  lists_.clear(i);
  reference_[i] = position(i);
  grid_.move(i, reference_[i]);
  grid_.for_each_near(reference_[i], [&](std::uint32_t j) {
    if (j != i) link(i, j);
  });
}

void JodreyToryState::rescan(std::uint32_t i, std::vector<double>* scratch) {
  double best = INFINITE;
  std::uint32_t best_word = NONE;
  const std::uint32_t* first = lists_.begin(i);
  const std::uint32_t count = lists_.size(i);
  if (scratch != nullptr) scratch->resize(count);
  for (std::uint32_t k = 0; k < count; ++k) {
    const double s2 = scaled2(i, first[k]);
    if (scratch != nullptr) (*scratch)[k] = s2;
    if (s2 < best) {
      best = s2;
      best_word = first[k];
    }
  }
  nearest_[i] = best_word;
  key_[i] = best;
}

void JodreyToryState::next_stamp() {
  // Stamps base+1 (changed) and base+2 (rescan) mark spheres in this iteration.
  if (stamp_base_ >= 0xfffffff0u) {
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    stamp_base_ = 0;
  }
  stamp_base_ += 2;
  changed_.clear();
  to_rescan_.clear();
}

void JodreyToryState::mark_changed(std::uint32_t k) {
  if (stamp_[k] <= stamp_base_) {
    stamp_[k] = stamp_base_ + 1;
    changed_.push_back(k);
  }
}

void JodreyToryState::mark_rescan(std::uint32_t k) {
  if (stamp_[k] != stamp_base_ + 2) {
    if (stamp_[k] != stamp_base_ + 1) changed_.push_back(k);
    stamp_[k] = stamp_base_ + 2;
    to_rescan_.push_back(k);
  }
}

void JodreyToryState::update_neighbours_of(std::uint32_t moved,
                                           const std::vector<double>& scaled2_of_entries,
                                           std::uint32_t other) {
  const std::uint32_t* first = lists_.begin(moved);
  const std::uint32_t count = lists_.size(moved);
  for (std::uint32_t e = 0; e < count; ++e) {
    const std::uint32_t k = VerletLists::index_of(first[e]);
    if (k == other || stamp_[k] == stamp_base_ + 2) continue;
    const double s2 = scaled2_of_entries[e];
    if (VerletLists::index_of(nearest_[k]) == moved) {
      if (s2 <= key_[k]) {
        key_[k] = s2;
        mark_changed(k);
      } else {
        mark_rescan(k);  // it moved away from k: another neighbour may now be nearest
      }
    } else if (s2 < key_[k]) {
      nearest_[k] = VerletLists::entry(moved, 26 - VerletLists::code_of(first[e]));
      key_[k] = s2;
      mark_changed(k);
    }
  }
}

bool JodreyToryState::step() {
  if (finished()) return false;
  next_stamp();

  // 1. The worst overlap (Eq. 2): the sphere on top of the heap and its nearest neighbour.
  // The pair is oriented from its lower index so the result does not depend on which of its
  // two equal heap keys the heap happens to hold on top.
  std::uint32_t i = heap_.top();
  std::uint32_t word = nearest_[i];
  std::uint32_t j = VerletLists::index_of(word);
  if (j < i) {
    word = VerletLists::entry(i, 26 - VerletLists::code_of(word));
    std::swap(i, j);
  }
  Sphere& a = spheres_[i];
  Sphere& b = spheres_[j];
  const Vec3& s = shift_[VerletLists::code_of(word)];
  Vec3 u{b.x + s.x - a.x, b.y + s.y - a.y, b.z + s.z - a.z};
  const double distance = core::norm(u);
  if (distance > 0.0) {
    u *= 1.0 / distance;
  } else {
    // Coincident centres: any direction separates them; draw one from the run's engine.
    const double cos_theta = 2.0 * core::uniform01(engine_) - 1.0;
    const double phi = 2.0 * std::numbers::pi * core::uniform01(engine_);
    const double sin_theta = std::sqrt(1.0 - cos_theta * cos_theta);
    u = {sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta};
  }

  // 2. Remove the overlap omega = (f_I + f_J) r~_out - delta(I,J), split by Eq. 3.
  const double omega = (a.f + b.f) * outer_ - distance;
  const double move_i = omega * f_power_[j] / (f_power_[i] + f_power_[j]);
  const double move_j = omega - move_i;
  a.x -= move_i * u.x;
  a.y -= move_i * u.y;
  a.z -= move_i * u.z;
  b.x += move_j * u.x;
  b.y += move_j * u.y;
  b.z += move_j * u.z;
  // 3. Walls: none in a periodic box.

  // 4. r~_in incrementally: only the moved spheres and their neighbours change.
  if (core::norm2(position(i) - reference_[i]) > half_skin2_) rebuild_list(i);
  if (core::norm2(position(j) - reference_[j]) > half_skin2_) rebuild_list(j);
  rescan(i, &scratch_i_);
  rescan(j, &scratch_j_);
  mark_changed(i);
  mark_changed(j);
  update_neighbours_of(i, scratch_i_, j);
  update_neighbours_of(j, scratch_j_, i);
  for (const std::uint32_t k : to_rescan_) rescan(k, nullptr);
  for (const std::uint32_t k : changed_) heap_.update(k, key_[k]);
  ++iterations_;

  // 5. Contract the outer radius (Eq. 1): tau <- tau - (1/2)^j delta / N,
  //    j = floor(-log10(phi_n - phi_t)), clamped at 0.
  const double gap = nominal() - true_fraction();
  if (gap > 0.0) {
    const double j_exponent = std::max(0.0, std::floor(-std::log10(gap)));
    tau_ -= std::ldexp(parameters_.contraction_rate / static_cast<double>(spheres_.size()),
                       -static_cast<int>(std::min(j_exponent, 1000.0)));
    outer_ = tau_ * initial_outer_;
  }
  // 6. Finished once r~_out <= r~_in.
  return !finished();
}

double JodreyToryState::brute_force_inner() const {
  double best = INFINITE;
  const std::size_t n = spheres_.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3 d = box_->minimum_image(position(static_cast<std::uint32_t>(i)),
                                         position(static_cast<std::uint32_t>(j)));
      best = std::min(best, core::norm(d) / (spheres_[i].f + spheres_[j].f));
    }
  }
  return best;
}

Packing JodreyToryState::finish(std::uint64_t /*unused*/) {
  const std::size_t n = spheres_.size();
  std::vector<Vec3> wrapped(n);
  for (std::uint32_t i = 0; i < n; ++i) wrapped[i] = box_->wrap(position(i));

  // The tracked minimum covers every pair closer than r~_out; pairs beyond it are not tracked,
  // so take the final r~_in from all pairs within a little more than the outer contact range.
  const double search_scale = outer_ * (1.0 + 1e-6);
  double inner = search_scale;
  grid::for_each_close_pair(wrapped, box_->bounding_box(), {true, true, true},
                            2.0 * search_scale, [&](std::uint32_t i, std::uint32_t j, double d) {
                              inner = std::min(inner, d / (spheres_[i].f + spheres_[j].f));
                            });

  Packing packing;
  const double d_max = *std::max_element(diameters_.begin(), diameters_.end());
  packing.length_scale = d_max / (2.0 * inner);  // a sphere with f = 1 gets diameter d_max
  packing.centres.resize(n);
  packing.radii.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    packing.centres[i] = wrapped[i] * packing.length_scale;
    packing.radii[i] = 0.5 * diameters_[i];
  }
  auto physical_box = box_->scaled(packing.length_scale);
  packing.box_edges = box_->edges() * packing.length_scale;
  packing.container_volume = physical_box->volume();
  double sphere_volume = 0.0;
  for (double r : packing.radii) sphere_volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  packing.packing_fraction = sphere_volume / packing.container_volume;
  packing.status = PackingStatus::converged;
  packing.iterations = iterations_;
  packing.initial_nominal_packing_fraction = initial_nominal_;
  packing.inner_radius_scale = inner;
  packing.outer_radius_scale = outer_;
  packing.max_relative_overlap = verify_no_overlap(packing.centres, packing.radii, *physical_box);
  return packing;
}

JodreyTory::JodreyTory(const geometry::Container& container, std::vector<double> diameters,
                       const JodreyToryParameters& parameters)
    : state_(std::make_unique<JodreyToryState>(container, std::move(diameters), parameters,
                                               std::vector<Vec3>{}, 0.0)) {}

JodreyTory::JodreyTory(const geometry::Container& container, std::vector<double> diameters,
                       const JodreyToryParameters& parameters,
                       std::vector<core::Vec3> start_centres, double outer_radius_scale) {
  if (start_centres.empty()) {
    throw std::invalid_argument("JodreyTory: no start centres given");
  }
  state_ = std::make_unique<JodreyToryState>(container, std::move(diameters), parameters,
                                             std::move(start_centres), outer_radius_scale);
}

JodreyTory::~JodreyTory() = default;
JodreyTory::JodreyTory(JodreyTory&&) noexcept = default;
JodreyTory& JodreyTory::operator=(JodreyTory&&) noexcept = default;

Packing JodreyTory::run(core::ProgressObserver* observer) {
  std::uint64_t next_report = state_->iterations() + REPORT_INTERVAL;
  while (state_->step()) {
    if (observer != nullptr && state_->iterations() >= next_report) {
      observer->report({state_->iterations(), state_->nominal(), state_->true_fraction()});
      next_report += REPORT_INTERVAL;
    }
  }
  if (observer != nullptr) {
    observer->report({state_->iterations(), state_->nominal(), state_->true_fraction()});
  }
  return state_->finish(0);
}

bool JodreyTory::step() { return state_->step(); }
bool JodreyTory::finished() const { return state_->finished(); }
std::size_t JodreyTory::size() const { return state_->size(); }
std::uint64_t JodreyTory::iterations() const { return state_->iterations(); }
double JodreyTory::outer_radius_scale() const { return state_->outer(); }
double JodreyTory::inner_radius_scale() const { return state_->inner(); }
std::pair<std::size_t, std::size_t> JodreyTory::worst_pair() const {
  return state_->worst_pair();
}
double JodreyTory::nominal_packing_fraction() const { return state_->nominal(); }
double JodreyTory::true_packing_fraction() const { return state_->true_fraction(); }
double JodreyTory::size_factor(std::size_t i) const { return state_->size_factor(i); }
core::Vec3 JodreyTory::centre(std::size_t i) const { return state_->centre(i); }
double JodreyTory::brute_force_inner_radius_scale() const { return state_->brute_force_inner(); }

}  // namespace pebblepack::packing
