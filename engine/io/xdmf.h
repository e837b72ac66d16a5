#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "engine/io/test_record.h"

namespace shearlab::engine {

// Writes an XDMF 3 sidecar (test.xmf) next to test.h5 so ParaView opens the particle
// snapshots as a time series of point clouds with their attributes (radius, velocity,
// rotation, mu_r). `h5_name` is the HDF5 file name relative to the sidecar.
void write_xdmf(const std::filesystem::path& path, const std::string& h5_name,
                const std::vector<Snapshot>& snapshots);

}  // namespace shearlab::engine
