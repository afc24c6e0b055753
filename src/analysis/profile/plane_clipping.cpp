#include "plane_clipping.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "profile_bins.h"
#include "profile_math.h"

namespace pebblepack::analysis::profile {

namespace {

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
  const double volume = sum_of_slices(r, cuts.data(), n_cuts, [&](double t, double a) {
    return disc_in_half_planes(a, lines.data(), n_lines, t);
  });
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

}  // namespace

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

}  // namespace pebblepack::analysis::profile
