#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "engine/io/hdf5_file.h"
#include "engine/io/test_record.h"

namespace shearlab::engine {

// Groups are addressed by slash paths in an open file (the engine's one HDF5 layer,
// io::Hdf5File), so that test.h5 and the checkpoint's test_run group share one writer.

// A series group: one 1-D float64 dataset per column plus stress_tensor_kPa (n x 9).
void write_series(io::Hdf5File& file, const std::string& group, const std::vector<SeriesRow>& rows);
std::vector<SeriesRow> read_series(const io::Hdf5File& file, const std::string& group);

// One snapshot group (attributes gamma, cycle, time_s; particles/, contacts/, top_wall/).
void write_snapshot(io::Hdf5File& file, const std::string& group, const Snapshot& snapshot);
Snapshot read_snapshot(const io::Hdf5File& file, const std::string& group);

// "0000", "0001", ...: the group name of the index-th snapshot.
std::string snapshot_name(std::size_t index);

// Writes test.h5 as docs/test-spec.md lays it out: root attributes, /series, /snapshots.
// Written to a temporary name and renamed, so a reader never sees half a file.
void write_test_file(const std::filesystem::path& path, const TestIdentity& identity,
                     const std::vector<SeriesRow>& rows, const std::vector<Snapshot>& snapshots);

}  // namespace shearlab::engine
