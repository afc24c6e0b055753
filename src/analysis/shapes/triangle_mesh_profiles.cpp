// The triangle mesh in the packing-factor profiles: the axial cross-section in closed form; the
// wall distance takes the general path (profile/plane_clipping.h).

#include <array>
#include <vector>

#include "shape_profiles.h"

namespace pebblepack::analysis::profile {

namespace {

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

}  // namespace

VolumeBelow volume_below(const geometry::TriangleMesh& mesh, double /*z0*/) {
  return [&mesh](double z) { return mesh_volume_below(mesh, z); };
}

}  // namespace pebblepack::analysis::profile
