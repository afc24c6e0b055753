// The files `write_analysis` writes: their names, headers, rows and analysis.json.

#include "pebblepack/io/records/analysis_output.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "pebblepack/geometry/cylinder.h"
#include "temp_dir.h"

namespace pebblepack::io {
namespace {

namespace fs = std::filesystem;
using ::testing::StartsWith;

const char* const PYTHON = "/usr/bin/python3";

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A hand-made analysis of two spheres in a cylinder: every field set to a known value.
struct Fixture {
  analysis::Spheres spheres{{{0.0, 0.0, 1.0}, {3.0, 4.0, 2.0}}, {0.5, 0.25}};
  geometry::Cylinder cylinder{10.0, 20.0};
  ContainerConfig container_config;
  AnalysisConfig config;
  analysis::Analysis a;

  Fixture() {
    container_config.shape = "cylinder";
    a.sphere_count = 2;
    a.mean_diameter = 0.75;
    a.packing_fraction = 0.001;
    a.radial_profile = analysis::Profile{"r", {0.0, 5.0}, {5.0, 10.0}, {0.5, 0.1}, {1.0, 3.0}};
    a.axial_profile = analysis::Profile{"z", {0.0}, {20.0}, {0.6}, {6000.0}};
    a.wall_distance_profile = analysis::Profile{"wall_distance", {0.0}, {5.0}, {0.6}, {5.0}};
    a.coordination.contacts = {1, 1};
    a.coordination.wall_contacts = {1, 0};
    a.coordination.interior = {0, 1};
    a.coordination.interior_count = 1;
    a.coordination.histogram = {0, 1};
    a.coordination.mean = 1.0;
    a.coordination.contact_count = 1;
    a.coordination.wall_contact_count = 1;
    a.pair_correlation = {{0.0, 0.5}, {0.5, 1.0}, {0.0, 2.5}, {0.0, 1.0}, 1, 0.01};
    a.bond_order.q4 = {0.1, 0.2};
    a.bond_order.q6 = {0.3, 0.4};
    a.bond_order.neighbour_count = {1, 1};
    a.bond_order.global_q6 = 0.45;
    a.q6_histogram = analysis::histogram(a.bond_order.q6, a.coordination.interior, 0.0, 1.0, 0.5);
    a.voronoi = analysis::Voronoi{{10.0, 20.0}, {0.05, 0.003}, 30.0, false};
    a.local_packing_fraction_histogram =
        analysis::histogram(a.voronoi->local_packing_fraction, {}, 0.0, 1.0, 0.25);
    a.sections = {{1.0, {{0, 0.0, 0.0, 0.5}}}, {2.0, {{1, 3.0, 4.0, 0.25}}}};
    a.projections = {{0.0, 0.0, 1.0}, {5.0, 0.9272952180016122, 2.0}};
    a.notes = {"a note"};
  }
};

TEST(WriteAnalysis, WritesEveryFileWithItsHeaderAndRows) {
  Fixture f;
  test::TempDir dir;
  const std::vector<fs::path> files = write_analysis(dir.path(), f.spheres, f.a, f.config,
                                                     f.cylinder, f.container_config, {7, 9});
  std::vector<std::string> names;
  for (const fs::path& p : files) names.push_back(p.filename().string());
  EXPECT_EQ(names.front(), "analysis.json");
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{
                       "analysis.json", "coordination_histogram.csv",
                       "local_packing_fraction_histogram.csv", "pair_correlation.csv",
                       "profile_axial.csv", "profile_radial.csv", "profile_wall_distance.csv",
                       "projections.csv", "q6_histogram.csv", "section_1.csv", "section_2.csv",
                       "spheres.csv"}));
  for (const fs::path& p : files) EXPECT_TRUE(fs::exists(p)) << p;
  // Nothing but the files listed (no temporaries left).
  EXPECT_EQ(static_cast<std::size_t>(std::distance(fs::directory_iterator(dir.path()),
                                                   fs::directory_iterator())),
            files.size());

  EXPECT_EQ(read_text(dir / "profile_radial.csv"),
            "lower,upper,centre,packing_fraction,sphere_volume,bin_volume\n"
            "0,5,2.5,0.5,0.5,1\n"
            "5,10,7.5,0.033333333333333333,0.10000000000000001,3\n");
  EXPECT_EQ(read_text(dir / "coordination_histogram.csv"),
            "contacts,spheres,probability\n0,0,0\n1,1,1\n");
  EXPECT_EQ(read_text(dir / "section_2.csv"), "sphere_id,x,y,radius\n9,3,4,0.25\n");
  EXPECT_THAT(read_text(dir / "spheres.csv"),
              StartsWith("id,contacts,wall_contacts,interior,neighbours,q4,q6,cell_volume,"
                         "local_packing_fraction\n7,1,1,0,1,0.10000000000000001,"
                         "0.29999999999999999,10,0.050000000000000003\n"));
  EXPECT_EQ(read_text(dir / "projections.csv"),
            "id,r,theta,z,radius\n7,0,0,1,0.5\n9,5,0.92729521800161219,2,0.25\n");
  // The q6 histogram holds the interior sphere only.
  EXPECT_EQ(read_text(dir / "q6_histogram.csv"),
            "lower,upper,spheres,probability_density\n0,0.5,1,2\n0.5,1,0,0\n");
}

TEST(WriteAnalysis, AnalysisJsonIsValidAndNamesTheFiles) {
  if (!fs::exists(PYTHON)) GTEST_SKIP() << PYTHON << " is absent: JSON not checked";
  Fixture f;
  test::TempDir dir;
  write_analysis(dir.path(), f.spheres, f.a, f.config, f.cylinder, f.container_config);
  const auto script = dir.write("check.py", R"(import json, os, sys
d = json.load(open(sys.argv[1]))
assert d['spheres'] == 2 and d['mean_diameter'] == 0.75 and d['packing_fraction'] == 0.001
assert d['container'] == {'shape': 'cylinder', 'radius': 10.0, 'height': 20.0, 'periodic': [],
                          'volume': d['container']['volume']}
assert d['profiles'] == {'bin_width': 0.0375, 'radial': 'profile_radial.csv',
                         'axial': 'profile_axial.csv',
                         'wall_distance': 'profile_wall_distance.csv'}, d['profiles']
c = d['coordination']
assert c['contact_shell'] == 0.025 and c['mean'] == 1.0 and c['interior_count'] == 1
assert c['histogram'] == 'coordination_histogram.csv'
assert d['pair_correlation']['file'] == 'pair_correlation.csv'
assert d['pair_correlation']['max_distance'] == 1.0 / 0.75
assert d['bond_order']['global_q6'] == 0.45 and d['bond_order']['neighbours'] == 'cutoff'
assert d['voronoi']['exact_walls'] is False and d['voronoi']['total_volume'] == 30.0
assert d['voronoi']['mean_local_packing_fraction'] == 0.003
assert [s['height'] for s in d['sections']] == [1.0, 2.0]
assert [s['file'] for s in d['sections']] == ['section_1.csv', 'section_2.csv']
assert d['projections'] == 'projections.csv' and d['spheres_file'] == 'spheres.csv'
assert d['notes'] == ['a note']
for name in ['profile_radial.csv', 'coordination_histogram.csv', 'spheres.csv']:
    assert os.path.exists(os.path.join(os.path.dirname(sys.argv[1]), name))
)");
  const std::string command = std::string(PYTHON) + " '" + script.string() + "' '" +
                              (dir / "analysis.json").string() + "'";
  EXPECT_EQ(std::system(command.c_str()), 0);
}

}  // namespace
}  // namespace pebblepack::io
