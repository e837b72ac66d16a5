#pragma once
// Test fixture: writes synthetic job output folders (summary.json + test.h5) laid out
// exactly as docs/test-spec.md says the engine writes them, with histories whose
// answers are known (critical states on a given CSL, a power-law CSR-N curve).
#include <filesystem>
#include <string>
#include <vector>

namespace shearlab::test {

struct SyntheticCsl {
  double Gamma = 0.805, gamma = -0.0108;  // the paper's DEM line, eq. 1
  double e_cs(double sigma_kPa) const;
};

struct SyntheticTest {
  std::string test_id;
  std::string protocol;  // drained_monotonic | undrained_monotonic | undrained_cyclic |
                         // periodic_drained_simple_shear (as drained) | periodic_simple_shear
  double e0 = 0.75;
  double sigma_z0_kPa = 200;
  double csr = 0;        // cyclic only
  double n_liq = 0;      // cyclic only: cycle at which gamma_DA reaches 7.5 %
  double tan_phi = 0.6;  // critical stress ratio of the monotonic paths
  int rows = 400;
  bool snapshots = false;  // write three snapshots with particles and contacts
  int particles = 240;
  double gamma_max = 0.25;  // monotonic only
  double e_wobble = 0;      // monotonic: amplitude of a wobble in e of period 0.03 in gamma
};

// Writes DIR/summary.json and DIR/test.h5 for one synthetic test.
void write_job_dir(const std::filesystem::path& dir, const SyntheticTest& t,
                   const SyntheticCsl& csl = {});

// A small campaign in the paper's image: 4 monotonic tests (drained and undrained at 100
// and 200 kPa, the undrained 200 kPa one with snapshots) and 6 cyclic ones (CSR 0.10,
// 0.12, 0.14 at both stresses) whose N_liq follow CSR = a N^-b. Returns the folders.
std::vector<std::filesystem::path> write_paper_like_campaign(const std::filesystem::path& root);

}  // namespace shearlab::test
