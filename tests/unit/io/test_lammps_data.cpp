// The LAMMPS/LIGGGHTS data file: read back by an independent parser of the read_data format.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/io/formats/lammps_data.h"

namespace pebblepack::io {
namespace {

struct Atom {
  long id;
  int type;
  double diameter, density, x, y, z;
};

struct DataFile {
  long atoms = -1;
  int types = -1;
  double lo[3] = {}, hi[3] = {};
  std::vector<Atom> rows;
};

/// Parses what read_data needs: the header counts and bounds, then the Atoms section.
DataFile parse(const std::string& text) {
  DataFile d;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // title
  bool atoms = false;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream words(line);
    if (atoms) {
      Atom a{};
      words >> a.id >> a.type >> a.diameter >> a.density >> a.x >> a.y >> a.z;
      EXPECT_FALSE(words.fail()) << line;
      d.rows.push_back(a);
      continue;
    }
    if (line == "Atoms") {
      atoms = true;
      continue;
    }
    double a = 0, b = 0;
    std::string w1, w2;
    words >> a >> w1;
    if (w1 == "atoms") {
      d.atoms = static_cast<long>(a);
    } else if (w1 == "atom") {
      d.types = static_cast<int>(a);
    } else {
      std::istringstream again(line);
      again >> a >> b >> w1 >> w2;
      const int k = w1[0] - 'x';
      EXPECT_TRUE(k >= 0 && k < 3 && w1.substr(1) == "lo" && w2.substr(1) == "hi") << line;
      if (k < 0 || k > 2) continue;
      d.lo[k] = a;
      d.hi[k] = b;
    }
  }
  return d;
}

PackingCsv two_sizes() {
  PackingCsv s;
  s.centres = {{0.001, 0.0, 0.001}, {-0.0042, 0.001, 0.0025}, {0.0, -0.004, 0.0045}};
  s.radii = {0.001, 0.0005, 0.001};
  s.ids = {1, 2, 3};
  return s;
}

TEST(LammpsData, CylinderRoundTripTypesDensityAndBounds) {
  const geometry::Cylinder cylinder(0.005, 0.006);
  DemConfig dem;
  dem.density = 3100.0;
  std::ostringstream out;
  const PackingCsv s = two_sizes();
  write_lammps_data(out, s, cylinder, dem);
  const DataFile d = parse(out.str());
  EXPECT_EQ(d.atoms, 3);
  EXPECT_EQ(d.types, 2);
  ASSERT_EQ(d.rows.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(d.rows[i].id, static_cast<long>(i) + 1);
    EXPECT_EQ(d.rows[i].diameter, 2.0 * s.radii[i]);  // 17 digits: exact
    EXPECT_EQ(d.rows[i].density, 3100.0);
    EXPECT_EQ(d.rows[i].x, s.centres[i].x);
    EXPECT_EQ(d.rows[i].y, s.centres[i].y);
    EXPECT_EQ(d.rows[i].z, s.centres[i].z);
  }
  EXPECT_EQ(d.rows[0].type, 1);  // largest
  EXPECT_EQ(d.rows[1].type, 2);
  EXPECT_EQ(d.rows[2].type, 1);
  // The container's bounding box [-R, R]^2 x [0, H], widened by the largest diameter 2 mm.
  const double expected_lo[3] = {-0.007, -0.007, -0.002};
  const double expected_hi[3] = {0.007, 0.007, 0.008};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(d.lo[k], expected_lo[k], 1e-15) << k;
    EXPECT_NEAR(d.hi[k], expected_hi[k], 1e-15) << k;
  }
}

TEST(LammpsData, BoundsEncloseSpheresBeyondTheContainer) {
  // A packing from elsewhere with a sphere poking out: the box still holds every centre.
  const geometry::Box box({0.01, 0.01, 0.01});
  PackingCsv s;
  s.centres = {{0.005, 0.005, 0.0125}};
  s.radii = {0.0005};
  std::ostringstream out;
  write_lammps_data(out, s, box, DemConfig{});
  const DataFile d = parse(out.str());
  EXPECT_NEAR(d.hi[2], 0.0125 + 0.0005 + 0.001, 1e-15);
  EXPECT_NEAR(d.lo[2], -0.001, 1e-15);
}

TEST(LammpsData, PeriodicAxesAreExactlyThePeriodAndCentresWrapped) {
  const geometry::PeriodicBox box({0.01, 0.02, 0.03});
  PackingCsv s;
  s.centres = {{-0.001, 0.025, 0.015}, {0.0099, 0.0, 0.0}};
  s.radii = {0.001, 0.001};
  std::ostringstream out;
  write_lammps_data(out, s, box, DemConfig{});
  const DataFile d = parse(out.str());
  const double edges[3] = {0.01, 0.02, 0.03};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(d.lo[k], 0.0);
    EXPECT_EQ(d.hi[k], edges[k]);
  }
  ASSERT_EQ(d.rows.size(), 2u);
  EXPECT_NEAR(d.rows[0].x, 0.009, 1e-17);
  EXPECT_NEAR(d.rows[0].y, 0.005, 1e-17);
  EXPECT_EQ(d.rows[1].x, 0.0099);
  for (const Atom& a : d.rows) {
    const double c[3] = {a.x, a.y, a.z};
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(c[k], d.lo[k]);
      EXPECT_LT(c[k], d.hi[k]);
    }
  }
}

TEST(LammpsData, MixedPeriodicCylinder) {
  const geometry::Cylinder cylinder(0.005, 0.01, true);
  const DemBox b = dem_box(cylinder, two_sizes());
  EXPECT_TRUE(b.periodic[2]);
  EXPECT_FALSE(b.periodic[0]);
  EXPECT_EQ(b.bounds.lower.z, 0.0);
  EXPECT_EQ(b.bounds.upper.z, 0.01);
  EXPECT_NEAR(b.bounds.upper.x, 0.007, 1e-15);
}

TEST(LammpsData, RejectsMismatchedSizes) {
  PackingCsv s = two_sizes();
  s.radii.pop_back();
  std::ostringstream out;
  EXPECT_THROW(write_lammps_data(out, s, geometry::Cylinder(0.005, 0.006), DemConfig{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace pebblepack::io
