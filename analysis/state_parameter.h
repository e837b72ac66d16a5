#pragma once
#include "analysis/critical_state.h"

namespace shearlab::analysis {

// psi0 = e0 - e_cs(sigma'_z0) (Been & Jefferies' state parameter, paper sec. 2.2).
inline double state_parameter(double e0, double sigma_z0_kPa, const CriticalStateLine& csl) {
  return e0 - csl.e_cs(sigma_z0_kPa);
}

}  // namespace shearlab::analysis
