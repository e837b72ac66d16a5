#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace shearlab::analysis {

// Reading test.h5 as docs/test-spec.md lays it out. Reading only: the engine writes it.

// The root attributes.
struct TestFileHeader {
  std::string test_id, protocol, engine_version, spec_json;
};

// /series/: one column per quantity, all of `rows` length; stress_tensor_kPa is rows x 9.
struct Series {
  std::filesystem::path file;
  size_t rows = 0;
  std::map<std::string, std::vector<double>> columns;
  std::vector<double> stress_tensor_kPa;

  bool has(const std::string& name) const { return columns.count(name) != 0; }
  // Throws RuntimeError naming the file and dataset when the column is missing.
  std::span<const double> operator[](const std::string& name) const;
};

struct SnapshotInfo {
  std::string name;  // the group name under /snapshots, e.g. "0002"
  double gamma = 0, cycle = 0, time_s = 0;
};

// One /snapshots/NNNN group. Optional datasets that are absent stay empty.
struct Snapshot {
  SnapshotInfo info;
  size_t n_particles = 0, n_contacts = 0;
  std::vector<double> position;    // n x 3, m
  std::vector<double> radius;      // n, m
  std::vector<double> rotation;    // n x 3, rad
  std::vector<std::int64_t> pair;  // m x 2 particle indices (outside [0, n): a wall)
  std::vector<double> force;       // m x 3, N
  std::vector<double> branch;      // m x 3, m
  std::vector<double> sliding;     // m, 0 or 1
  std::vector<double> top_wall_x_mm, top_wall_tau_kPa, top_wall_sigma_z_kPa;
};

// All throw RuntimeError (with the file and the object) when the file cannot be read.
TestFileHeader read_test_header(const std::filesystem::path& h5);
Series read_series(const std::filesystem::path& h5);
std::vector<SnapshotInfo> list_snapshots(const std::filesystem::path& h5);  // by name order
Snapshot read_snapshot(const std::filesystem::path& h5, const SnapshotInfo& which);

}  // namespace shearlab::analysis
