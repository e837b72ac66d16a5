#pragma once
#include <H5Cpp.h>

#include <filesystem>
#include <vector>

#include "engine/io/test_record.h"

namespace shearlab::engine {

// The /series group: one 1-D float64 dataset per column plus stress_tensor_kPa (n x 9).
void write_series(H5::Group& group, const std::vector<SeriesRow>& rows);
std::vector<SeriesRow> read_series(const H5::Group& group);

// One /snapshots/NNNN group (attributes gamma, cycle, time_s; particles/, contacts/, top_wall/).
void write_snapshot(H5::Group& group, const Snapshot& snapshot);
Snapshot read_snapshot(const H5::Group& group);

// "0000", "0001", ...: the group name of the index-th snapshot.
std::string snapshot_name(std::size_t index);

// Writes test.h5 as docs/test-spec.md lays it out: root attributes, /series, /snapshots.
// Written to a temporary name and renamed, so a reader never sees half a file.
void write_test_file(const std::filesystem::path& path, const TestIdentity& identity,
                     const std::vector<SeriesRow>& rows, const std::vector<Snapshot>& snapshots);

// Small typed helpers shared with the checkpoint code.
namespace h5 {
void write_doubles(H5::Group& g, const std::string& name, const std::vector<double>& v,
                   std::size_t columns = 1);
std::vector<double> read_doubles(const H5::Group& g, const std::string& name);
void write_int64s(H5::Group& g, const std::string& name, const std::vector<std::int64_t>& v,
                  std::size_t columns = 1);
std::vector<std::int64_t> read_int64s(const H5::Group& g, const std::string& name);
void write_attribute(H5::H5Object& o, const std::string& name, double value);
void write_attribute(H5::H5Object& o, const std::string& name, const std::string& value);
double read_double_attribute(const H5::H5Object& o, const std::string& name);
std::string read_string_attribute(const H5::H5Object& o, const std::string& name);
}  // namespace h5

}  // namespace shearlab::engine
