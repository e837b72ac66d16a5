#pragma once
#include <span>
#include <string_view>

namespace shearlab::analysis {

// Values stated in the paper the project reproduces: Ciantia, Previtali & Cakir (2021),
// "Experimental and DEM study of monotonic and cyclic simple shear testing of an angular
// sand", Proc. 20th ICSMGE, Sydney. Table 1 (laboratory) and Table 3 (DEM); CSR is NaN
// for monotonic tests.
struct PaperTestRow {
  std::string_view test_id;
  std::string_view loading;
  double e0;
  double psi0;
  double sigma_z0_kPa;
  double csr;
};

std::span<const PaperTestRow> paper_dem_tests();  // Table 3
std::span<const PaperTestRow> paper_lab_tests();  // Table 1
// The row of that test id in either table, or nullptr.
const PaperTestRow* find_paper_test(std::string_view test_id);

// Paper eq. 1 fits: DEM (sec. 3.2) and laboratory (sec. 2.2), exponent 0.7.
struct PaperCsl {
  double Gamma;
  double gamma;
};
inline constexpr PaperCsl kPaperDemCsl{0.805, -0.0108};
inline constexpr PaperCsl kPaperLabCsl{0.69, -0.0297};

}  // namespace shearlab::analysis
