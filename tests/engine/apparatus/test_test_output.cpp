#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "engine/io/test_output.h"
#include "engine/io/test_xdmf.h"
#include "tests/support/temp_dir.h"

using namespace shearlab;
using namespace shearlab::engine;

namespace {

// Read back with the HDF5 C++ API, not the writer's own layer: what any reader sees.
std::string string_attribute(const H5::H5Object& o, const std::string& name) {
  auto a = o.openAttribute(name);
  std::string v;
  a.read(a.getStrType(), v);
  return v;
}
Snapshot two_particle_snapshot() {
  Snapshot s;
  s.gamma = 0.1;
  s.cycle = 0;
  s.time_s = 2.5;
  s.position = {0, 0, 0, 1e-3, 0, 0};
  s.radius = {5e-4, 6e-4};
  s.velocity = {1, 2, 3, 4, 5, 6};
  s.rotation = {0, 0.1, 0, 0, -0.1, 0};
  s.mu_r = {0.5, 0.3};
  s.pair = {0, 1};
  s.force = {1, 0, 0};
  s.branch = {1e-3, 0, 0};
  s.sliding = {1};
  s.wall_x_mm = {0, 35};
  s.wall_tau_kPa = {10, 20};
  s.wall_sigma_z_kPa = {200, 210};
  return s;
}
}  // namespace

TEST(TestOutput, test_file_has_the_documented_layout_and_reads_back) {
  test::TempDir dir;
  std::vector<SeriesRow> rows(3);
  for (int i = 0; i < 3; ++i) {
    rows[i].gamma = 0.01 * i;
    rows[i].tau_specimen_kPa = 5.0 * i;
    rows[i].stress_tensor_kPa[8] = 200 + i;
  }
  const auto path = dir / "test.h5";
  write_test_file(path, {"T-1", "drained_monotonic", "0.1.0", "Release", "{\"a\":1}"}, rows,
                  {two_particle_snapshot()});
  H5::H5File file(path.string(), H5F_ACC_RDONLY);
  EXPECT_EQ(string_attribute(file, "test_id"), "T-1");
  EXPECT_EQ(string_attribute(file, "spec"), "{\"a\":1}");
  auto series = file.openGroup("series");
  for (const char* name : series_column_names) EXPECT_TRUE(series.nameExists(name)) << name;
  const io::Hdf5File ours(path.string(), io::Hdf5File::Mode::read);
  const auto back = read_series(ours, "/series");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[2].gamma, 0.02);
  EXPECT_EQ(back[2].stress_tensor_kPa[8], 202);
  auto snap = file.openGroup("snapshots/0000");
  const auto s = read_snapshot(ours, "/snapshots/0000");
  EXPECT_EQ(s.gamma, 0.1);
  EXPECT_EQ(s.position, two_particle_snapshot().position);
  EXPECT_EQ(s.pair, (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(s.sliding, (std::vector<std::int8_t>{1}));
  auto dims = snap.openDataSet("particles/position").getSpace();
  hsize_t d[2];
  dims.getSimpleExtentDims(d);
  EXPECT_EQ(d[0], 2u);
  EXPECT_EQ(d[1], 3u);
  EXPECT_FALSE(std::filesystem::exists(dir / "test.h5.partial"));
}

TEST(TestOutput, xdmf_sidecar_points_at_each_snapshot_and_attribute) {
  test::TempDir dir;
  write_xdmf(dir / "test.xmf", "test.h5", {two_particle_snapshot(), two_particle_snapshot()});
  std::ifstream in(dir / "test.xmf");
  std::stringstream text;
  text << in.rdbuf();
  const auto xml = text.str();
  EXPECT_NE(xml.find("test.h5:/snapshots/0001/particles/position"), std::string::npos);
  EXPECT_NE(xml.find("Name=\"mu_r\""), std::string::npos);
  EXPECT_NE(xml.find("Dimensions=\"2 3\""), std::string::npos);
  EXPECT_NE(xml.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_NE(xml.find("</Xdmf>"), std::string::npos);
}
