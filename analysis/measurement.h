#pragma once

namespace shearlab::analysis {

// The stresses the analysis works with are those on the top wall: where the laboratory
// apparatus measures them, so DEM and lab are read the same way (paper sec. 3.1). The
// top/bottom/specimen comparison is Fig. 10's subject.
inline constexpr const char* kTauColumn = "tau_top_kPa";
inline constexpr const char* kSigmaColumn = "sigma_z_top_kPa";

}  // namespace shearlab::analysis
