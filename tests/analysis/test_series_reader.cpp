// Reading job folders (summary.json + test.h5 per docs/test-spec.md) into TestRecords.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "analysis/test_record.h"
#include "core/errors.h"
#include "tests/analysis/job_fixture.h"
#include "tests/support/temp_dir.h"

using namespace shearlab::analysis;
using shearlab::test::SyntheticTest;
using shearlab::test::TempDir;

TEST(SeriesReader, job_folder_reads_back_summary_spec_series_and_snapshots) {
  TempDir dir;
  SyntheticTest t{"DEM-SS-U-200", "undrained_monotonic", 0.74, 200, 0, 0, 0.6, 50, true, 48};
  shearlab::test::write_job_dir(dir.path(), t);
  const TestRecord r = load_test_record(dir.path());
  EXPECT_EQ(r.test_id, "DEM-SS-U-200");
  EXPECT_EQ(r.protocol, "undrained_monotonic");
  EXPECT_EQ(r.source, "DEM");
  EXPECT_TRUE(r.is_monotonic());
  EXPECT_DOUBLE_EQ(r.e0(), 0.74);
  EXPECT_DOUBLE_EQ(r.sigma_z0_kPa(), 200);
  EXPECT_TRUE(std::isnan(r.csr()));
  EXPECT_EQ(r.spec["consolidation"]["sigma_z0_kPa"].get<double>(), 200);
  ASSERT_TRUE(r.series);
  EXPECT_EQ(r.series->rows, 50u);
  EXPECT_DOUBLE_EQ((*r.series)["gamma"][49], 0.25);
  EXPECT_DOUBLE_EQ((*r.series)["e"][10], 0.74);  // constant volume
  EXPECT_EQ(r.series->stress_tensor_kPa.size(), 9u * 50u);
  EXPECT_THROW((*r.series)["no_such_column"], shearlab::RuntimeError);
  ASSERT_EQ(r.snapshots.size(), 3u);
  EXPECT_DOUBLE_EQ(r.snapshots[1].gamma, 0.1);
  const Snapshot s = r.load_snapshot(r.snapshots[2]);
  EXPECT_EQ(s.n_particles, 48u);
  EXPECT_EQ(s.position.size(), 3 * 48u);
  EXPECT_EQ(s.top_wall_x_mm.size(), 14u);
  EXPECT_EQ(s.n_contacts, s.sliding.size());
  EXPECT_GT(s.n_contacts, 48u);
}

TEST(SeriesReader, record_from_database_parts_finds_test_h5_among_the_artifacts) {
  TempDir dir;
  SyntheticTest t{
      "DEM-CSS-U-100-012", "undrained_cyclic", 0.75, 100, 0.12, 6.0, 0.6, 40, false, 48};
  shearlab::test::write_job_dir(dir.path(), t);
  std::ifstream in(dir / "summary.json");
  const std::string summary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const TestRecord r =
      make_test_record("DEM-CSS-U-100-012", "undrained_cyclic", R"({"test_id":"x"})", summary,
                       {dir / "test.xmf", dir / "test.h5"});
  EXPECT_TRUE(r.is_cyclic());
  EXPECT_DOUBLE_EQ(r.csr(), 0.12);
  ASSERT_TRUE(r.series);
  EXPECT_EQ(r.series->rows, 40u);
  EXPECT_TRUE(r.snapshots.empty());
}

TEST(SeriesReader, folder_without_summary_is_an_input_error_naming_the_file) {
  TempDir dir;
  try {
    load_test_record(dir.path());
    FAIL();
  } catch (const shearlab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json"), std::string::npos);
  }
}

TEST(SeriesReader, file_that_is_not_hdf5_is_a_runtime_error_naming_it) {
  TempDir dir;
  std::ofstream(dir / "test.h5") << "not hdf5";
  try {
    read_series(dir / "test.h5");
    FAIL();
  } catch (const shearlab::RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("test.h5"), std::string::npos) << e.what();
  }
}
