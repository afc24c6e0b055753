#include "pebblepack/geometry/triangle_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "triangle_bvh.h"

namespace pebblepack::geometry {

using core::Vec3;

namespace {

constexpr double INFINITE = std::numeric_limits<double>::infinity();
/// A face whose area is below this fraction of the bounding-box diagonal squared is degenerate:
/// its normal would be rounding noise.
constexpr double MINIMUM_RELATIVE_AREA = 1e-14;
/// A mesh enclosing less than this fraction of the bounding-box diagonal cubed is rejected.
constexpr double MINIMUM_RELATIVE_VOLUME = 1e-12;
/// Length tolerance relative to the mesh size: far above the rounding of a distance evaluation
/// (some 1e-16 relative), far below any length that matters to a packing.
constexpr double RELATIVE_TOLERANCE = 1e-12;
/// Cells of the clearance grid along the longest axis of the bounding box.
constexpr double GRID_CELLS_LONGEST_AXIS = 32.0;
/// The candidate grid splits each clearance-grid cell into this many cells along each axis.
constexpr std::uint32_t CANDIDATE_SUBDIVISION = 2;
/// Clearance-grid cells (and the layer around them) whose centre is within this many cell sizes
/// plus half a diagonal inside the surface get candidate lists for each of their subcells.
constexpr double CANDIDATE_NEAR_BAND_CELLS = 1.5;
/// Deeper cells, to this depth, get one list each; the deepest are left to the BVH.
constexpr double CANDIDATE_DEEP_BAND_CELLS = 4.0;
/// The same outside the surface.
constexpr double CANDIDATE_OUTSIDE_BAND_CELLS = 0.0;
/// A clearance-grid cell whose faces that can be nearest number more than this is left to the
/// BVH (a mesh finely faceted compared with the grid: its candidate lists would be long).
constexpr std::size_t CANDIDATE_GATHER_LIMIT = 256;
/// Longest candidate list kept: a query scanning more would be no faster than the BVH.
constexpr std::size_t MAX_CANDIDATES = 32;
/// The same for the single list of a deeper cell.
constexpr std::size_t MAX_DEEP_CANDIDATES = 48;

/// Pushes along the nearest wall's normal before push_inside falls back to bisection.
constexpr int MAX_PUSHES = 64;
/// Best grid cells that seed the inradius search.
constexpr std::size_t INRADIUS_SEEDS = 4;
/// Pattern-search iterations per seed (each tries up to 26 neighbours).
constexpr int INRADIUS_MAX_ITERATIONS = 400;
/// Attempts to raise the clearance of the deepest point found, at most; the refinement stops
/// after so many failed attempts in a row, each of at most so many pushes (a raise beyond the
/// inradius never succeeds, and next to the deepest point of a finely faceted sphere every
/// distance evaluation visits nearly all faces).
constexpr int INRADIUS_MAX_RAISES = 60;
constexpr int INRADIUS_MAX_FAILED_RAISES = 10;
constexpr int INRADIUS_MAX_PUSHES = 6;
/// Pattern search stops once its step is below this fraction of the diagonal.
constexpr double INRADIUS_RELATIVE_STEP = 1e-8;
/// Draws before sample_interior gives up on a region too small to hit (clearance within a hair
/// of the inradius) and returns the deepest point found.
constexpr int MAX_SAMPLE_ATTEMPTS = 1 << 16;

/// Signed distance of `point` (positive inside) from the surface, given the nearest triangle
/// `hit`. The inward normal is the direction from the nearest surface point to `point` inside,
/// its opposite outside, and the inward pseudonormal where the point is within `tolerance` of the
/// surface and that direction is noise.
double signed_distance_of_hit(const TriangleBvh& bvh, const Vec3& point,
                              const TriangleBvh::Hit& hit, double tolerance, Vec3* inward_normal) {
  const double distance = std::sqrt(hit.distance2);
  const Vec3& outward = bvh.outward_pseudonormal(hit);
  const Vec3 offset = point - hit.point;
  const bool outside = dot(offset, outward) > 0.0;
  if (inward_normal != nullptr) {
    if (distance > tolerance) {
      *inward_normal = offset * ((outside ? -1.0 : 1.0) / distance);
    } else {
      *inward_normal = outward * -1.0;
    }
  }
  return outside ? -distance : distance;
}

/// The nearest triangle to `point`, searching first within sqrt(bound2) (which should hold it;
/// else the search is repeated without bound); false only for a NaN point.
bool nearest_triangle(const TriangleBvh& bvh, const Vec3& point, double bound2,
                      TriangleBvh::Hit& hit) {
  return bvh.closest(point, bound2, hit) || bvh.closest(point, INFINITE, hit);
}

/// Signed distance through `bvh` (see signed_distance_of_hit); NaN for a NaN point.
double evaluate_signed_distance(const TriangleBvh& bvh, const Vec3& point, double bound2,
                                double tolerance, Vec3* inward_normal) {
  TriangleBvh::Hit hit;
  if (!nearest_triangle(bvh, point, bound2, hit)) {
    if (inward_normal != nullptr) *inward_normal = {0.0, 0.0, 0.0};
    return std::numeric_limits<double>::quiet_NaN();
  }
  return signed_distance_of_hit(bvh, point, hit, tolerance, inward_normal);
}

/// A wall met by a pushed sphere: the half-space dot(normal, x) >= offset its centre must reach.
struct WallConstraint {
  Vec3 normal;
  double offset = 0.0;
};

/// The shortest shift of `p` onto the planes of walls[subset] (one to three walls), or false
/// when their normals are too nearly dependent for the planes to meet nearby.
bool shift_onto_planes(const Vec3& p, const std::array<const WallConstraint*, 3>& subset, int count,
                       Vec3& shift) {
  const WallConstraint& a = *subset[0];
  const double ba = a.offset - dot(a.normal, p);
  if (count == 1) {
    shift = a.normal * ba;
    return true;
  }
  const WallConstraint& b = *subset[1];
  const double bb = b.offset - dot(b.normal, p);
  if (count == 2) {
    // shift = la a.normal + lb b.normal with a.normal . shift = ba, b.normal . shift = bb.
    const double g = dot(a.normal, b.normal);
    const double det = 1.0 - g * g;
    if (!(det > 1e-8)) return false;
    shift = a.normal * ((ba - g * bb) / det) + b.normal * ((bb - g * ba) / det);
    return true;
  }
  const WallConstraint& c = *subset[2];
  const double bc = c.offset - dot(c.normal, p);
  const Vec3 bc_cross = cross(b.normal, c.normal);
  const double triple = dot(a.normal, bc_cross);
  if (!(std::abs(triple) > 1e-4)) return false;
  shift = (bc_cross * ba + cross(c.normal, a.normal) * bb + cross(a.normal, b.normal) * bc) *
          (1.0 / triple);
  return true;
}

/// The shortest shift of `p` into the newest wall and the walls met before it (`walls`, at most
/// three kept, updated): the nearest point of the intersection of their half-spaces, found by
/// trying the newest wall alone and with every subset of the others. A wall parallel to the
/// newest is the same wall, replaced; if no combination satisfies all, the older walls are
/// forgotten and the shift is along the newest normal alone.
Vec3 shift_into_walls(const Vec3& p, const WallConstraint& newest,
                      std::array<WallConstraint, 3>& walls, int& count, double tolerance) {
  int kept = 0;
  for (int i = 0; i < count; ++i) {
    if (dot(walls[static_cast<std::size_t>(i)].normal, newest.normal) < 1.0 - 1e-9) {
      walls[static_cast<std::size_t>(kept++)] = walls[static_cast<std::size_t>(i)];
    }
  }
  if (kept == 3) {  // keep the two most recent older walls
    walls[0] = walls[1];
    walls[1] = walls[2];
    kept = 2;
  }
  walls[static_cast<std::size_t>(kept)] = newest;
  count = kept + 1;

  const auto satisfies_all = [&](const Vec3& x) {
    for (int i = 0; i < count; ++i) {
      const WallConstraint& w = walls[static_cast<std::size_t>(i)];
      if (dot(w.normal, x) < w.offset - tolerance) return false;
    }
    return true;
  };
  const WallConstraint* last = &walls[static_cast<std::size_t>(count - 1)];
  Vec3 best = newest.normal * (newest.offset - dot(newest.normal, p));
  if (satisfies_all(p + best)) return best;
  double best_length2 = std::numeric_limits<double>::infinity();
  bool found = false;
  // Subsets of the older walls (bit i: wall i), each with the newest.
  for (int mask = 1; mask < (1 << (count - 1)); ++mask) {
    std::array<const WallConstraint*, 3> subset{last, nullptr, nullptr};
    int size = 1;
    for (int i = 0; i < count - 1; ++i) {
      if ((mask >> i) & 1)
        subset[static_cast<std::size_t>(size++)] = &walls[static_cast<std::size_t>(i)];
    }
    Vec3 shift;
    if (shift_onto_planes(p, subset, size, shift) && norm2(shift) < best_length2 &&
        satisfies_all(p + shift)) {
      best = shift;
      best_length2 = norm2(shift);
      found = true;
    }
  }
  if (!found) {
    walls[0] = newest;
    count = 1;
  }
  return best;
}

/// Shifts `point`, whose nearest triangle is `hit`, along the inward normal of the nearest wall
/// until it is at least `radius` inside (paper section 4.1): true on success, with `point` and
/// `hit` updated; false after `max_pushes` pushes. In a corner the next nearest wall takes over;
/// pushing along each normal in turn would zig-zag towards the apex of an acute corner, so the
/// walls met so far are kept as half-spaces and the point goes to the nearest point that
/// satisfies them all (at most three walls: a vertex). Each target lies a little beyond the
/// radius so that rounding cannot leave the sphere a hair short of it. `nearest(point, bound2,
/// hit)` finds the nearest triangle (false for a NaN point), searching first within
/// sqrt(bound2): the last nearest point bounds the next search.
template <class Nearest>
bool push_clear(const TriangleBvh& bvh, double tolerance, double radius, int max_pushes,
                Vec3& point, TriangleBvh::Hit& hit, const Nearest& nearest) {
  Vec3 normal;
  double distance = signed_distance_of_hit(bvh, point, hit, tolerance, &normal);
  if (distance >= radius) return true;
  const double overshoot = RELATIVE_TOLERANCE * radius + tolerance;
  std::array<WallConstraint, 3> walls{};
  int wall_count = 0;
  for (int push = 0; push < max_pushes; ++push) {
    const WallConstraint wall{normal, dot(normal, point) + (radius - distance) + overshoot};
    point += shift_into_walls(point, wall, walls, wall_count, tolerance);
    const double bound = norm(point - hit.point) + 2.0 * tolerance;
    if (!nearest(point, bound * bound, hit)) return false;  // NaN
    distance = signed_distance_of_hit(bvh, point, hit, tolerance, &normal);
    if (distance >= radius) return true;
  }
  return false;
}

}  // namespace

TriangleMesh::TriangleMesh(std::vector<Vec3> vertices, std::vector<Face> faces)
    : vertices_(std::move(vertices)), faces_(std::move(faces)) {
  validate_and_orient();
  bvh_ = std::make_unique<TriangleBvh>(vertices_, faces_);
  build_clearance_grid();
  find_inradius();
  build_candidate_grid();
}

TriangleMesh::~TriangleMesh() = default;

TriangleMesh::TriangleMesh(const TriangleMesh& other)
    : vertices_(other.vertices_),
      faces_(other.faces_),
      bvh_(other.bvh_ ? std::make_unique<TriangleBvh>(*other.bvh_) : nullptr),
      bounding_box_(other.bounding_box_),
      volume_(other.volume_),
      tolerance_(other.tolerance_),
      inradius_(other.inradius_),
      deepest_point_(other.deepest_point_),
      grid_(other.grid_),
      candidates_(other.candidates_) {}

TriangleMesh& TriangleMesh::operator=(const TriangleMesh& other) {
  if (this != &other) {
    TriangleMesh copy(other);
    *this = std::move(copy);
  }
  return *this;
}

TriangleMesh::TriangleMesh(TriangleMesh&&) noexcept = default;
TriangleMesh& TriangleMesh::operator=(TriangleMesh&&) noexcept = default;

void TriangleMesh::validate_and_orient() {
  if (faces_.size() < 4) {
    throw std::invalid_argument(
        fmt::format("TriangleMesh: a closed mesh needs at least 4 faces (got {})", faces_.size()));
  }
  if (vertices_.size() > std::numeric_limits<std::uint32_t>::max() ||
      faces_.size() > std::numeric_limits<std::uint32_t>::max() / 3) {
    throw std::invalid_argument(fmt::format("TriangleMesh: too large ({} vertices, {} faces)",
                                            vertices_.size(), faces_.size()));
  }
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    const Vec3& v = vertices_[i];
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
      throw std::invalid_argument(fmt::format(
          "TriangleMesh: vertex {} has a non-finite coordinate ({}, {}, {})", i, v.x, v.y, v.z));
    }
  }
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    const Face& face = faces_[f];
    for (const std::uint32_t index : face) {
      if (index >= vertices_.size()) {
        throw std::invalid_argument(
            fmt::format("TriangleMesh: face {} has vertex index {} out of range ({} vertices)", f,
                        index, vertices_.size()));
      }
    }
    if (face[0] == face[1] || face[1] == face[2] || face[2] == face[0]) {
      throw std::invalid_argument(
          fmt::format("TriangleMesh: degenerate face {} (vertex indices {}, {}, {}: one repeated)",
                      f, face[0], face[1], face[2]));
    }
  }

  // The region lies within the hull of the vertices its faces use.
  Vec3 lower = vertices_[faces_[0][0]];
  Vec3 upper = lower;
  for (const Face& face : faces_) {
    for (const std::uint32_t index : face) {
      const Vec3& v = vertices_[index];
      for (int axis = 0; axis < 3; ++axis) {
        lower[axis] = std::min(lower[axis], v[axis]);
        upper[axis] = std::max(upper[axis], v[axis]);
      }
    }
  }
  bounding_box_ = {lower, upper};
  const double diagonal = norm(upper - lower);
  double largest_coordinate = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    largest_coordinate =
        std::max({largest_coordinate, std::abs(lower[axis]), std::abs(upper[axis])});
  }
  tolerance_ = RELATIVE_TOLERANCE * (diagonal + largest_coordinate);

  const double minimum_area = MINIMUM_RELATIVE_AREA * diagonal * diagonal;
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    const Face& face = faces_[f];
    const Vec3& a = vertices_[face[0]];
    const double area = 0.5 * norm(cross(vertices_[face[1]] - a, vertices_[face[2]] - a));
    if (!(area > minimum_area)) {
      throw std::invalid_argument(fmt::format(
          "TriangleMesh: degenerate face {} (vertices {}, {}, {}: area {:g}, below {:g} of the "
          "bounding-box diagonal squared)",
          f, face[0], face[1], face[2], area, MINIMUM_RELATIVE_AREA));
    }
  }

  // Every undirected edge must be used by exactly two faces, once in each direction.
  struct EdgeUse {
    std::uint64_t edge;  // (smaller index << 32) | larger index
    std::uint32_t face;
    bool ascending;  // traversed from the smaller index to the larger
  };
  std::vector<EdgeUse> uses;
  uses.reserve(3 * faces_.size());
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t u = faces_[f][e];
      const std::uint32_t v = faces_[f][(e + 1) % 3];
      const std::uint32_t low = std::min(u, v);
      const std::uint32_t high = std::max(u, v);
      uses.push_back({(std::uint64_t{low} << 32) | high, static_cast<std::uint32_t>(f), u < v});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& p, const EdgeUse& q) {
    return p.edge < q.edge || (p.edge == q.edge && p.face < q.face);
  });
  const auto low_of = [](std::uint64_t edge) { return static_cast<std::uint32_t>(edge >> 32); };
  const auto high_of = [](std::uint64_t edge) { return static_cast<std::uint32_t>(edge); };
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i + 1;
    while (j < uses.size() && uses[j].edge == uses[i].edge) ++j;
    if (j - i != 2) {
      throw std::invalid_argument(fmt::format("TriangleMesh: {} (edge {}-{} has {} adjacent {})",
                                              j - i < 2 ? "not closed" : "not manifold",
                                              low_of(uses[i].edge), high_of(uses[i].edge), j - i,
                                              j - i == 1 ? "face" : "faces"));
    }
    i = j;
  }
  for (std::size_t i = 0; i < uses.size(); i += 2) {
    if (uses[i].ascending == uses[i + 1].ascending) {
      const std::uint32_t low = low_of(uses[i].edge);
      const std::uint32_t high = high_of(uses[i].edge);
      throw std::invalid_argument(fmt::format(
          "TriangleMesh: not consistently oriented (faces {} and {} both traverse edge {}->{})",
          uses[i].face, uses[i + 1].face, uses[i].ascending ? low : high,
          uses[i].ascending ? high : low));
    }
  }

  // Divergence theorem: the volume is the sum of the signed tetrahedra spanned by each face and
  // a reference point (the box centre, for accuracy).
  const Vec3 origin = (lower + upper) * 0.5;
  double six_volume = 0.0;
  for (const Face& face : faces_) {
    six_volume += dot(vertices_[face[0]] - origin,
                      cross(vertices_[face[1]] - origin, vertices_[face[2]] - origin));
  }
  double volume = six_volume / 6.0;
  if (!(std::abs(volume) > MINIMUM_RELATIVE_VOLUME * diagonal * diagonal * diagonal)) {
    throw std::invalid_argument(
        fmt::format("TriangleMesh: encloses no volume (signed volume {:g})", volume));
  }
  if (volume < 0.0) {
    // Every face points inwards: turn them all.
    for (Face& face : faces_) std::swap(face[1], face[2]);
    volume = -volume;
  }
  volume_ = volume;
}

void TriangleMesh::build_clearance_grid() {
  const Vec3 extent = bounding_box_.extent();
  const double longest = std::max({extent.x, extent.y, extent.z});
  grid_.origin = bounding_box_.lower;
  grid_.cell_size = longest / GRID_CELLS_LONGEST_AXIS;
  grid_.inverse_cell_size = 1.0 / grid_.cell_size;
  grid_.half_diagonal = 0.5 * std::sqrt(3.0) * grid_.cell_size;
  for (int axis = 0; axis < 3; ++axis) {
    const double cells = std::ceil(extent[axis] * grid_.inverse_cell_size);
    grid_.cells[static_cast<std::size_t>(axis)] =
        static_cast<std::uint32_t>(std::clamp(cells, 1.0, GRID_CELLS_LONGEST_AXIS + 1.0));
  }
  const std::size_t count =
      std::size_t{grid_.cells[0]} * std::size_t{grid_.cells[1]} * std::size_t{grid_.cells[2]};
  grid_.centre_distance.resize(count);
  for (std::uint32_t cell = 0; cell < count; ++cell) {
    grid_.centre_distance[cell] =
        evaluate_signed_distance(*bvh_, cell_centre(cell), INFINITE, tolerance_, nullptr);
  }

  // Upper bound on the signed distance of any point of a cell: the distance is 1-Lipschitz.
  grid_.cells_by_upper_bound.resize(count);
  for (std::uint32_t cell = 0; cell < count; ++cell) grid_.cells_by_upper_bound[cell] = cell;
  std::sort(grid_.cells_by_upper_bound.begin(), grid_.cells_by_upper_bound.end(),
            [&](std::uint32_t i, std::uint32_t j) {
              const double di = grid_.centre_distance[i];
              const double dj = grid_.centre_distance[j];
              return di > dj || (di == dj && i < j);
            });
  grid_.upper_bounds.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    grid_.upper_bounds[k] =
        grid_.centre_distance[grid_.cells_by_upper_bound[k]] + grid_.half_diagonal + tolerance_;
  }
}

void TriangleMesh::find_inradius() {
  const double diagonal = norm(bounding_box_.extent());
  const double minimum_step = INRADIUS_RELATIVE_STEP * diagonal;
  // Compass search over the 26 neighbours of a cubic stencil, moving to the first that improves
  // and halving the step when none does: the signed distance has ridges (the medial axis) where
  // axis moves alone stall. Deep inside, every face is nearly as near as the nearest, so an exact
  // distance costs a visit to most of them; "is any face nearer than the current distance?"
  // stops at the first and settles the usual, unimproving neighbour cheaply.
  const auto climb = [&](Vec3 x) {
    double f = signed_distance(x, nullptr);
    double step = 0.5 * grid_.cell_size;
    for (int iteration = 0; iteration < INRADIUS_MAX_ITERATIONS && step > minimum_step;
         ++iteration) {
      bool improved = false;
      for (int neighbour = 0; neighbour < 27 && !improved; ++neighbour) {
        if (neighbour == 13) continue;  // the centre of the stencil
        const Vec3 y = x + Vec3{(neighbour % 3 - 1) * step, (neighbour / 3 % 3 - 1) * step,
                                (neighbour / 9 - 1) * step};
        if (f > 0.0 && bvh_->any_within(y, f * f)) continue;  // |signed distance| < f there
        const double fy = signed_distance(y, nullptr);
        if (fy > f) {
          x = y;
          f = fy;
          improved = true;
        }
      }
      if (!improved) step *= 0.5;
    }
    return std::make_pair(x, f);
  };

  double best = -INFINITE;
  const std::size_t seeds = std::min(INRADIUS_SEEDS, grid_.cells_by_upper_bound.size());
  for (std::size_t k = 0; k < seeds; ++k) {
    const auto [x, f] = climb(cell_centre(grid_.cells_by_upper_bound[k]));
    if (f > best) {
      best = f;
      deepest_point_ = x;
    }
  }
  if (!(best > 0.0)) {
    // A region thinner than the grid cells: start just inside the largest face.
    std::size_t largest = 0;
    double largest_area = 0.0;
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const Vec3& a = vertices_[faces_[f][0]];
      const double area = norm(cross(vertices_[faces_[f][1]] - a, vertices_[faces_[f][2]] - a));
      if (area > largest_area) {
        largest_area = area;
        largest = f;
      }
    }
    const Vec3& a = vertices_[faces_[largest][0]];
    const Vec3& b = vertices_[faces_[largest][1]];
    const Vec3& c = vertices_[faces_[largest][2]];
    const Vec3 outward = cross(b - a, c - a) * (1.0 / largest_area);
    const Vec3 start = (a + b + c) * (1.0 / 3.0) - outward * (1e-6 * std::sqrt(largest_area));
    const auto [x, f] = climb(start);
    if (f > best) {
      best = f;
      deepest_point_ = x;
    }
  }
  // The compass search stalls on ridges where no stencil direction climbs (the incentre of a
  // wedge, where three walls meet). Raising the target clearance and pushing the point clear of
  // the walls (projecting onto the intersection of up to three offset walls) climbs there.
  {
    Vec3 x = deepest_point_;
    double f = best;
    double raise = 0.25 * grid_.cell_size;
    int failures = 0;
    TriangleBvh::Hit hit;
    for (int iteration = 0;
         iteration < INRADIUS_MAX_RAISES && raise > minimum_step &&
         failures < INRADIUS_MAX_FAILED_RAISES && nearest_triangle(*bvh_, x, INFINITE, hit);
         ++iteration) {
      Vec3 y = x;
      const bool clear =
          push_clear(*bvh_, tolerance_, f + raise, INRADIUS_MAX_PUSHES, y, hit,
                     [this](const Vec3& p, double bound2, TriangleBvh::Hit& h) {
                       return nearest_hit(p, bound2, h);
                     });
      // Even pushes that did not reach the target may have found a deeper point.
      const double fy = signed_distance(y, nullptr);
      if (fy > f) {
        x = y;
        f = fy;
      }
      if (clear) {
        raise = std::min(2.0 * raise, 0.25 * grid_.cell_size);
        failures = 0;
      } else {
        raise *= 0.5;
        ++failures;
      }
    }
    if (f > best) {
      best = f;
      deepest_point_ = x;
    }
  }
  // deepest_point_ is a point of the region at distance `best` from the wall: the largest
  // inscribed sphere is at least that large. The tolerance keeps the promise through rounding.
  inradius_ = std::max(0.0, best - tolerance_);
}

void TriangleMesh::build_candidate_grid() {
  // Blocks: the clearance-grid cells and one layer of them around the grid (points just outside
  // the bounding box), each split into SUBDIVISION^3 candidate cells.
  const double block = grid_.cell_size;
  const std::uint32_t k = CANDIDATE_SUBDIVISION;
  std::array<std::uint32_t, 3> blocks{};
  for (std::size_t a = 0; a < 3; ++a) blocks[a] = grid_.cells[a] + 2;
  CandidateGrid& g = candidates_;
  g.origin = grid_.origin - Vec3{block, block, block};
  g.cell_size = block / k;
  g.inverse_cell_size = 1.0 / g.cell_size;
  g.cells = {k * blocks[0], k * blocks[1], k * blocks[2]};
  const std::size_t cell_count =
      std::size_t{g.cells[0]} * std::size_t{g.cells[1]} * std::size_t{g.cells[2]};
  g.first.assign(cell_count, 0);
  g.count.assign(cell_count, 0);
  g.triangles.clear();

  // Every bound is taken over a box grown by the tolerance, which covers the rounding of
  // candidates_of's cell index; comparisons keep the same margin for the rounding of distances.
  const double margin = 4.0 * tolerance_;
  const double block_half_edge = 0.5 * block + tolerance_;
  const double block_half_diagonal = std::sqrt(3.0) * block_half_edge;
  std::vector<std::uint32_t> gathered;
  std::vector<std::pair<double, std::uint32_t>> by_block_distance;
  std::vector<std::pair<double, std::uint32_t>> kept;
  // The faces of `by_block_distance` that can be nearest to a point of the cube about `centre`
  // (half edge `half_edge`, tolerance included) into `kept`, by increasing lower bound; false
  // when more than `limit`. `upper` bounds the distance from any point of the cell to the
  // surface; lower bounds of a face's distance to the cell come from the centre (the distance
  // to a face is 1-Lipschitz) and from the face's plane and edge planes.
  const auto list_faces = [&](const Vec3& centre, double half_edge, std::size_t limit) {
    const double half_diagonal = std::sqrt(3.0) * half_edge;
    double upper = INFINITE;
    std::uint32_t nearest = 0;
    kept.clear();
    for (const auto& entry : by_block_distance) {
      // The cell lies in the block: the faces from here on are all farther than `upper`.
      if (entry.first - block_half_diagonal > upper + margin) break;
      const std::uint32_t f = entry.second;
      double lower = bvh_->box_distance_lower_bound(f, centre, half_edge);
      if (lower > upper + margin) continue;
      double e = std::sqrt(bvh_->distance2_lower_bound(f, centre));
      if (e + half_diagonal < upper) {
        e = std::sqrt(bvh_->distance2_to(f, centre));  // exact
        if (e + half_diagonal < upper) {
          upper = e + half_diagonal;
          nearest = f;
        }
      }
      lower = std::max(lower, e - half_diagonal);
      if (lower <= upper + margin) kept.emplace_back(lower, f);
    }
    // Tighter: the distance to the face nearest the centre is convex, so largest over the cell
    // at one of its corners.
    double corner_upper = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 p = centre + Vec3{(corner & 1) ? half_edge : -half_edge,
                                   (corner & 2) ? half_edge : -half_edge,
                                   (corner & 4) ? half_edge : -half_edge};
      corner_upper = std::max(corner_upper, bvh_->distance2_to(nearest, p));
    }
    upper = std::min(upper, std::sqrt(corner_upper));
    kept.erase(std::remove_if(kept.begin(), kept.end(),
                              [&](const std::pair<double, std::uint32_t>& entry) {
                                return entry.first > upper + margin;
                              }),
               kept.end());
    if (kept.size() > limit) return false;
    // Nearest first: a query then skips most of the rest by their lower bounds.
    std::sort(kept.begin(), kept.end());
    return true;
  };
  const auto cell_index = [&](std::uint32_t i, std::uint32_t j, std::uint32_t l) {
    return i + std::size_t{g.cells[0]} * (j + std::size_t{g.cells[1]} * l);
  };

  const double half_edge = 0.5 * g.cell_size + tolerance_;
  for (std::uint32_t bz = 0; bz < blocks[2]; ++bz) {
    for (std::uint32_t by = 0; by < blocks[1]; ++by) {
      for (std::uint32_t bx = 0; bx < blocks[0]; ++bx) {
        const Vec3 block_centre = g.origin + Vec3{(bx + 0.5) * block, (by + 0.5) * block,
                                                  (bz + 0.5) * block};
        // The distance at the centre of a block: from the clearance grid, whose cells the
        // blocks inside it are.
        double distance = 0.0;
        if (bx > 0 && by > 0 && bz > 0 && bx <= grid_.cells[0] && by <= grid_.cells[1] &&
            bz <= grid_.cells[2]) {
          distance = grid_.centre_distance[(bx - 1) +
                                           grid_.cells[0] * ((by - 1) + grid_.cells[1] * (bz - 1))];
        } else {
          distance = evaluate_signed_distance(*bvh_, block_centre, INFINITE, tolerance_, nullptr);
        }
        // Outside, where pushed spheres seldom are, a thin band only.
        const double depth = (std::abs(distance) - block_half_diagonal) / block;
        const bool near = depth <= (distance > 0.0 ? CANDIDATE_NEAR_BAND_CELLS
                                                   : CANDIDATE_OUTSIDE_BAND_CELLS);
        if (!near && !(distance > 0.0 && depth <= CANDIDATE_DEEP_BAND_CELLS)) continue;
        // A face nearest to a point p of the block is within d(p) <= distance + half diagonal
        // of p, so within distance + a diagonal of the centre.
        const double reach = std::abs(distance) + 2.0 * block_half_diagonal + margin;
        gathered.clear();
        if (!bvh_->collect_within(block_centre, reach * reach, CANDIDATE_GATHER_LIMIT,
                                  gathered)) {
          continue;
        }
        // By a lower bound of their distance to the block centre: the first faces of a cell then
        // bound the rest, and the scan stops where that bound, less the way to the cell, exceeds
        // the cell's upper bound.
        by_block_distance.clear();
        for (const std::uint32_t f : gathered) {
          by_block_distance.emplace_back(
              std::sqrt(bvh_->distance2_lower_bound(f, block_centre)), f);
        }
        std::sort(by_block_distance.begin(), by_block_distance.end());
        if (!near) {
          // Deeper: one list for the whole block, shared by its cells.
          if (!list_faces(block_centre, block_half_edge, MAX_DEEP_CANDIDATES)) continue;
          const auto first = static_cast<std::uint32_t>(g.triangles.size());
          for (const auto& entry : kept) g.triangles.push_back(entry.second);
          for (std::uint32_t l = bz * k; l < bz * k + k; ++l) {
            for (std::uint32_t j = by * k; j < by * k + k; ++j) {
              for (std::uint32_t i = bx * k; i < bx * k + k; ++i) {
                g.first[cell_index(i, j, l)] = first;
                g.count[cell_index(i, j, l)] = static_cast<std::uint8_t>(kept.size());
              }
            }
          }
          continue;
        }
        for (std::uint32_t l = bz * k; l < bz * k + k; ++l) {
          for (std::uint32_t j = by * k; j < by * k + k; ++j) {
            for (std::uint32_t i = bx * k; i < bx * k + k; ++i) {
              const Vec3 centre = g.origin + Vec3{(i + 0.5) * g.cell_size, (j + 0.5) * g.cell_size,
                                                  (l + 0.5) * g.cell_size};
              if (!list_faces(centre, half_edge, MAX_CANDIDATES)) continue;
              g.first[cell_index(i, j, l)] = static_cast<std::uint32_t>(g.triangles.size());
              g.count[cell_index(i, j, l)] = static_cast<std::uint8_t>(kept.size());
              for (const auto& entry : kept) g.triangles.push_back(entry.second);
            }
          }
        }
      }
    }
  }
  g.triangles.shrink_to_fit();
}

bool TriangleMesh::candidates_of(const Vec3& point, const std::uint32_t*& list,
                                 std::size_t& length) const {
  const CandidateGrid& g = candidates_;
  if (g.count.empty()) return false;
  std::array<std::size_t, 3> index{};
  for (int axis = 0; axis < 3; ++axis) {
    const auto a = static_cast<std::size_t>(axis);
    const double t = (point[axis] - g.origin[axis]) * g.inverse_cell_size;
    if (!(t >= 0.0 && t < static_cast<double>(g.cells[a]))) return false;
    index[a] = static_cast<std::size_t>(t);
  }
  const std::size_t cell = index[0] + g.cells[0] * (index[1] + g.cells[1] * index[2]);
  length = g.count[cell];
  list = g.triangles.data() + g.first[cell];
  return length > 0;
}

bool TriangleMesh::nearest_hit(const Vec3& point, double bound2, TriangleHit& hit) const {
  const std::uint32_t* list = nullptr;
  std::size_t length = 0;
  if (candidates_of(point, list, length)) return bvh_->closest_among(point, list, length, hit);
  return nearest_triangle(*bvh_, point, bound2, hit);
}

bool TriangleMesh::locate_cell(const Vec3& point, std::uint32_t& cell) const {
  std::array<std::uint32_t, 3> index{};
  for (int axis = 0; axis < 3; ++axis) {
    const auto a = static_cast<std::size_t>(axis);
    const double t = (point[axis] - grid_.origin[axis]) * grid_.inverse_cell_size;
    if (!(t >= 0.0 && t < static_cast<double>(grid_.cells[a]))) return false;
    index[a] = static_cast<std::uint32_t>(t);
  }
  cell = index[0] + grid_.cells[0] * (index[1] + grid_.cells[1] * index[2]);
  return true;
}

Vec3 TriangleMesh::cell_centre(std::uint32_t cell) const {
  const std::uint32_t i = cell % grid_.cells[0];
  const std::uint32_t j = (cell / grid_.cells[0]) % grid_.cells[1];
  const std::uint32_t k = cell / grid_.cells[0] / grid_.cells[1];
  return {grid_.origin.x + (i + 0.5) * grid_.cell_size,
          grid_.origin.y + (j + 0.5) * grid_.cell_size,
          grid_.origin.z + (k + 0.5) * grid_.cell_size};
}

double TriangleMesh::volume() const { return volume_; }

core::Aabb TriangleMesh::bounding_box() const { return bounding_box_; }

double TriangleMesh::inradius() const { return inradius_; }

double TriangleMesh::signed_distance(const Vec3& point, Vec3* inward_normal) const {
  const std::uint32_t* list = nullptr;
  std::size_t length = 0;
  if (candidates_of(point, list, length)) {
    TriangleBvh::Hit hit;
    bvh_->closest_among(point, list, length, hit);  // a listed cell: a finite point
    return signed_distance_of_hit(*bvh_, point, hit, tolerance_, inward_normal);
  }
  // The nearest triangle is no farther than the cell centre's wall plus the way to the centre:
  // a bound that lets the search skip far subtrees from the start.
  double bound2 = INFINITE;
  std::uint32_t cell = 0;
  if (locate_cell(point, cell)) {
    const double bound =
        std::abs(grid_.centre_distance[cell]) + norm(point - cell_centre(cell)) + 2.0 * tolerance_;
    bound2 = bound * bound;
  }
  return evaluate_signed_distance(*bvh_, point, bound2, tolerance_, inward_normal);
}

Vec3 TriangleMesh::push_inside(const Vec3& centre, double radius) const {
  // Fast path 1: the grid cell proves the sphere clear of the surface, by its half diagonal or
  // else by the way from the cell centre.
  std::uint32_t cell = 0;
  const bool in_grid = locate_cell(centre, cell);
  double to_cell_centre = INFINITE;
  if (in_grid) {
    const double centre_distance = grid_.centre_distance[cell] - tolerance_;
    if (centre_distance - grid_.half_diagonal >= radius) return centre;
    if (centre_distance - radius > 0.0) {
      to_cell_centre = norm(centre - cell_centre(cell));
      if (centre_distance - to_cell_centre >= radius) return centre;
    }
  }

  // Near the surface, the candidate list of the centre's cell gives the nearest triangle, as in
  // signed_distance. Elsewhere, fast path 2: no triangle within the radius, and the point is
  // inside. The open balls of radius `radius` about the point and of the centre's distance about
  // the cell centre are both free of the surface; where they overlap, the point is on the cell
  // centre's side. (The bounded query reports the same nearest triangle as an unbounded one when
  // there is one within the radius, so this agrees bit for bit with signed_distance.)
  TriangleBvh::Hit hit;
  const std::uint32_t* list = nullptr;
  std::size_t length = 0;
  if (candidates_of(centre, list, length)) {
    bvh_->closest_among(centre, list, length, hit);
  } else if (!bvh_->closest(centre, radius * radius, hit)) {
    if (in_grid) {
      const double centre_distance = grid_.centre_distance[cell];
      if (to_cell_centre == INFINITE) to_cell_centre = norm(centre - cell_centre(cell));
      if (centre_distance > tolerance_ && to_cell_centre + tolerance_ < radius + centre_distance) {
        return centre;
      }
    }
    if (!nearest_triangle(*bvh_, centre, INFINITE, hit)) return centre;  // NaN centre
  }
  if (signed_distance_of_hit(*bvh_, centre, hit, tolerance_, nullptr) >= radius) return centre;
  Vec3 point = centre;
  const auto nearest = [this](const Vec3& p, double bound2, TriangleBvh::Hit& h) {
    return nearest_hit(p, bound2, h);
  };
  if (push_clear(*bvh_, tolerance_, radius, MAX_PUSHES, point, hit, nearest)) return point;
  return fall_back_towards_deepest_point(point, radius);
}

Vec3 TriangleMesh::fall_back_towards_deepest_point(Vec3 point, double radius) const {
  // Pushes that did not converge (a sharp wedge, where they zig-zag towards its apex): bisect
  // the segment to the deepest point for a point clear of the walls.
  Vec3 clear = deepest_point_;
  if (!(signed_distance(clear, nullptr) >= radius)) return clear;  // radius > inradius()
  for (int step = 0; step < 64; ++step) {
    const Vec3 middle = point + (clear - point) * 0.5;
    if (signed_distance(middle, nullptr) >= radius) {
      clear = middle;
    } else {
      point = middle;
    }
  }
  return clear;
}

Vec3 TriangleMesh::sample_interior(core::RandomEngine& engine, double clearance) const {
  if (!(clearance >= 0.0 && clearance <= inradius_)) {
    throw std::invalid_argument(
        fmt::format("TriangleMesh: clearance must be between 0 and the inradius {} (got {})",
                    inradius_, clearance));
  }
  // Rejection sampling over the grid cells that can hold points this far from the wall (a
  // prefix of the cells sorted by their upper bound): uniform over their union, accepting points
  // at least `clearance` inside, hence uniform over those points.
  const auto candidates = static_cast<std::size_t>(
      std::partition_point(grid_.upper_bounds.begin(), grid_.upper_bounds.end(),
                           [&](double bound) { return bound >= clearance; }) -
      grid_.upper_bounds.begin());
  if (candidates == 0) return deepest_point_;
  const double lower_bound_margin = grid_.half_diagonal + tolerance_;
  for (int attempt = 0; attempt < MAX_SAMPLE_ATTEMPTS; ++attempt) {
    const auto pick = std::min(
        candidates - 1,
        static_cast<std::size_t>(core::uniform01(engine) * static_cast<double>(candidates)));
    const std::uint32_t cell = grid_.cells_by_upper_bound[pick];
    const std::uint32_t i = cell % grid_.cells[0];
    const std::uint32_t j = (cell / grid_.cells[0]) % grid_.cells[1];
    const std::uint32_t k = cell / grid_.cells[0] / grid_.cells[1];
    const double x = grid_.origin.x + (i + core::uniform01(engine)) * grid_.cell_size;
    const double y = grid_.origin.y + (j + core::uniform01(engine)) * grid_.cell_size;
    const double z = grid_.origin.z + (k + core::uniform01(engine)) * grid_.cell_size;
    const Vec3 point{x, y, z};
    if (grid_.centre_distance[cell] - lower_bound_margin >= clearance) return point;
    if (signed_distance(point, nullptr) >= clearance) return point;
  }
  return deepest_point_;
}

std::unique_ptr<Container> TriangleMesh::scaled(double factor) const {
  if (!(factor > 0.0) || !std::isfinite(factor)) {
    throw std::invalid_argument(
        fmt::format("TriangleMesh: scale factor must be a finite number > 0 (got {})", factor));
  }
  // Multiplying by 1 changes no vertex, and the build is deterministic: the same mesh.
  if (factor == 1.0) return clone();
  std::vector<Vec3> vertices = vertices_;
  for (Vec3& v : vertices) v *= factor;
  return std::make_unique<TriangleMesh>(std::move(vertices), faces_);
}

std::unique_ptr<Container> TriangleMesh::clone() const {
  return std::make_unique<TriangleMesh>(*this);
}

}  // namespace pebblepack::geometry
