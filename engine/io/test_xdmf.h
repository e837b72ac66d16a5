#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "engine/io/test_record.h"

namespace shearlab::engine {

// test.xmf: the snapshots of test.h5 (/snapshots/NNNN/particles/{position, radius, velocity,
// rotation, mu_r}) with each snapshot's gamma and cycle. `h5_name` is relative to the sidecar.
void write_xdmf(const std::filesystem::path& path, const std::string& h5_name,
                const std::vector<Snapshot>& snapshots);

}  // namespace shearlab::engine
