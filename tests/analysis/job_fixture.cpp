#include "tests/analysis/job_fixture.h"

#include <H5Cpp.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

namespace shearlab::test {

namespace {

using Columns = std::map<std::string, std::vector<double>>;

void write_dataset(H5::Group& g, const std::string& name, const std::vector<double>& v,
                   hsize_t cols = 1) {
  hsize_t dims[2] = {v.size() / cols, cols};
  H5::DataSpace space(cols == 1 ? 1 : 2, dims);
  auto ds = g.createDataSet(name, H5::PredType::NATIVE_DOUBLE, space);
  if (!v.empty()) ds.write(v.data(), H5::PredType::NATIVE_DOUBLE);
}

void write_int_dataset(H5::Group& g, const std::string& name, const std::vector<std::int64_t>& v,
                       hsize_t cols) {
  hsize_t dims[2] = {v.size() / cols, cols};
  H5::DataSpace space(2, dims);
  auto ds = g.createDataSet(name, H5::PredType::NATIVE_INT64, space);
  if (!v.empty()) ds.write(v.data(), H5::PredType::NATIVE_INT64);
}

void string_attribute(H5::H5Object& obj, const std::string& name, const std::string& value) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  auto a = obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  a.write(type, value);
}

void double_attribute(H5::H5Object& obj, const std::string& name, double value) {
  auto a = obj.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR));
  a.write(H5::PredType::NATIVE_DOUBLE, &value);
}

// Monotonic paths approaching the critical state exponentially in gamma.
Columns monotonic(const SyntheticTest& t, const SyntheticCsl& csl) {
  Columns c;
  const bool drained =
      t.protocol == "drained_monotonic" || t.protocol == "periodic_drained_simple_shear";
  const bool periodic = t.protocol.rfind("periodic_", 0) == 0;
  // undrained: e stays e0 and sigma'_z moves to the stress where e0 is critical
  const double sigma_cs =
      drained ? t.sigma_z0_kPa : 100.0 * std::pow((t.e0 - csl.Gamma) / csl.gamma, 1 / 0.7);
  const double e_end = drained ? csl.e_cs(t.sigma_z0_kPa) : t.e0;
  for (int i = 0; i < t.rows; ++i) {
    const double g = t.gamma_max * i / (t.rows - 1);
    const double approach = std::exp(-g / 0.025);
    const double sigma = sigma_cs + (t.sigma_z0_kPa - sigma_cs) * approach;
    // the wobble stands for the rearrangements of a small DEM specimen at critical state
    const double e = e_end + (t.e0 - e_end) * approach +
                     t.e_wobble * std::sin(2 * std::numbers::pi * g / 0.03);
    // a small peak above the critical ratio for these dense states
    const double ratio =
        t.tan_phi * (1 - std::exp(-g / 0.01)) * (1 + 0.15 * g / 0.03 * std::exp(1 - g / 0.03));
    const double tau = ratio * sigma;
    c["gamma"].push_back(g);
    c["cycle"].push_back(0);
    c["e"].push_back(e);
    c["sigma_z_specimen_kPa"].push_back(sigma);
    c["sigma_z_top_kPa"].push_back(sigma);  // the analysis reads the top wall: exactly on the CSL
    // the periodic cell has no plates: the engine writes the cell's stresses for all three
    const double spread = periodic ? 0.0 : 1.0;
    c["sigma_z_bottom_kPa"].push_back(sigma * (1 - 0.02 * g * spread));
    c["tau_specimen_kPa"].push_back(tau);
    c["tau_top_kPa"].push_back(tau * (1 + 0.3 * g * spread));
    c["tau_bottom_kPa"].push_back(tau * (1 - 0.3 * g * spread));
    c["r_u"].push_back(drained ? 0.0 : 1 - sigma / t.sigma_z0_kPa);
    c["coordination"].push_back(4.2 - 0.8 * (1 - approach));
    c["sliding_fraction"].push_back(0.02 + 0.1 * (1 - approach));
  }
  return c;
}

// Stress-controlled cycles: tau = CSR sigma'_z0 sin(2 pi N); the strain amplitude grows
// exponentially so that gamma_DA reaches 7.5 % at N = n_liq; r_u follows (N / n_liq)^1.5.
Columns cyclic(const SyntheticTest& t) {
  Columns c;
  const double n_end = t.n_liq + 1.5;
  const double a0 = 0.002, a_liq = 0.0375;
  const double k = std::log(a_liq / a0) / t.n_liq;
  for (int i = 0; i < t.rows; ++i) {
    const double n = n_end * i / (t.rows - 1);
    const double ru = std::min(0.99, 0.95 * std::pow(n / t.n_liq, 1.5));
    const double sigma = t.sigma_z0_kPa * (1 - ru);
    const double tau = std::min(t.csr * t.sigma_z0_kPa * std::sin(2 * std::numbers::pi * n),
                                0.99 * t.tan_phi * sigma);
    const double gamma = a0 * std::exp(k * n) * std::sin(2 * std::numbers::pi * n);
    c["gamma"].push_back(gamma);
    c["cycle"].push_back(n);
    c["e"].push_back(t.e0);
    for (const char* where : {"top", "bottom", "specimen"}) {
      c[std::string("sigma_z_") + where + "_kPa"].push_back(sigma);
      c[std::string("tau_") + where + "_kPa"].push_back(tau);
    }
    c["r_u"].push_back(ru);
    c["coordination"].push_back(4.2 - 2.5 * ru);
    c["sliding_fraction"].push_back(0.02 + 0.2 * ru);
  }
  return c;
}

void fill_common(Columns& c, const SyntheticTest& t) {
  const size_t n = c["gamma"].size();
  for (size_t i = 0; i < n; ++i) {
    c["time_s"].push_back(0.001 * static_cast<double>(i));
    c["inertial_number"].push_back(2e-5 + 1e-5 * std::sin(static_cast<double>(i)));
    c["rolling_fraction"].push_back(0.05);
    for (const char* e : {"kinetic_J", "elastic_J", "friction_dissipated_J", "rolling_dissipated_J",
                          "damping_J", "boundary_work_J"})
      c[e].push_back(1e-3 * static_cast<double>(i) / static_cast<double>(n));
  }
  (void)t;
}

void write_snapshot(H5::Group& snaps, int index, double gamma, double cycle,
                    const SyntheticTest& t) {
  char name[8];
  std::snprintf(name, sizeof name, "%04d", index);
  H5::Group g = snaps.createGroup(name);
  double_attribute(g, "gamma", gamma);
  double_attribute(g, "cycle", cycle);
  double_attribute(g, "time_s", 0.1 * index);
  // particles on a sheared 70 x 30 mm grid, radii 0.5-1 mm
  std::mt19937 rng(static_cast<unsigned>(17 + index));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int nx = 24, nz = t.particles / nx;
  std::vector<double> pos, rad, vel, rot, mur;
  for (int iz = 0; iz < nz; ++iz)
    for (int ix = 0; ix < nx; ++ix) {
      const double z = 0.030 * (iz + 0.5) / nz;
      pos.insert(pos.end(), {0.070 * (ix + 0.5) / nx + gamma * z, 0.0025 * u(rng), z});
      rad.push_back(0.0005 + 0.0005 * u(rng));
      vel.insert(vel.end(), {0.0, 0.0, 0.0});
      // rotations grow with strain, smaller along the strong diagonal (as the paper observes)
      const double diag = std::abs((ix + 0.5) / nx - (iz + 0.5) / nz);
      rot.insert(rot.end(), {0.0, gamma * (0.2 + 2.0 * diag) * (u(rng) - 0.3), 0.0});
      mur.push_back(0.4);
    }
  H5::Group p = g.createGroup("particles");
  write_dataset(p, "position", pos, 3);
  write_dataset(p, "radius", rad);
  write_dataset(p, "velocity", vel, 3);
  write_dataset(p, "rotation", rot, 3);
  write_dataset(p, "mu_r", mur);
  // contacts with right and upper neighbours, plus one wall contact per bottom particle
  std::vector<std::int64_t> pair;
  std::vector<double> force, branch, sliding;
  auto add = [&](std::int64_t a, std::int64_t b, double f) {
    pair.insert(pair.end(), {a, b});
    force.insert(force.end(), {0.3 * f, 0.0, f});
    branch.insert(branch.end(), {0.001, 0.0, 0.001});
    sliding.push_back(u(rng) < 0.1 ? 1.0 : 0.0);
  };
  for (int iz = 0; iz < nz; ++iz)
    for (int ix = 0; ix < nx; ++ix) {
      const std::int64_t i = iz * nx + ix;
      const double chain =
          1 + 4 * gamma / 0.2 * std::exp(-20 * std::pow((ix + 0.5) / nx - (iz + 0.5) / nz, 2));
      if (ix + 1 < nx) add(i, i + 1, 2.0 * chain * u(rng));
      if (iz + 1 < nz) add(i, i + nx, 5.0 * chain * u(rng));
      if (iz == 0) add(i, -1, 5.0);
    }
  H5::Group c = g.createGroup("contacts");
  write_int_dataset(c, "pair", pair, 2);
  write_dataset(c, "force", force, 3);
  write_dataset(c, "branch", branch, 3);
  write_dataset(c, "sliding", sliding);
  H5::Group w = g.createGroup("top_wall");
  std::vector<double> x, tau, sig;
  for (int b = 0; b < 14; ++b) {
    const double xm = 70.0 * (b + 0.5) / 14;
    x.push_back(xm);
    const double spread = 1 + 5 * gamma * std::sin(2 * std::numbers::pi * xm / 70.0 + 1.0);
    sig.push_back(t.sigma_z0_kPa * spread);
    tau.push_back(t.tan_phi * t.sigma_z0_kPa * std::min(1.0, 10 * gamma) * spread);
  }
  write_dataset(w, "x_mm", x);
  write_dataset(w, "tau_kPa", tau);
  write_dataset(w, "sigma_z_kPa", sig);
}

}  // namespace

double SyntheticCsl::e_cs(double sigma_kPa) const {
  return Gamma + gamma * std::pow(sigma_kPa / 100.0, 0.7);
}

void write_job_dir(const std::filesystem::path& dir, const SyntheticTest& t,
                   const SyntheticCsl& csl) {
  std::filesystem::create_directories(dir);
  const bool is_cyclic = t.protocol == "undrained_cyclic";
  Columns c = is_cyclic ? cyclic(t) : monotonic(t, csl);
  fill_common(c, t);
  const size_t rows = c["gamma"].size();
  std::vector<double> stress(9 * rows, 0.0);
  for (size_t i = 0; i < rows; ++i) {
    stress[9 * i + 2] = stress[9 * i + 6] = c["tau_specimen_kPa"][i];
    stress[9 * i + 8] = c["sigma_z_specimen_kPa"][i];
    stress[9 * i + 0] = stress[9 * i + 4] = 0.5 * c["sigma_z_specimen_kPa"][i];
  }

  nlohmann::json spec = {
      {"spec_version", 1},          {"test_id", t.test_id},
      {"protocol", t.protocol},     {"seed", 1},
      {"specimen", {{"e0", t.e0}}}, {"consolidation", {{"sigma_z0_kPa", t.sigma_z0_kPa}}}};
  if (is_cyclic) spec["shear"] = {{"csr", t.csr}, {"n_cycles_max", 50}};
  const std::string engine_version = "synthetic-test-fixture";
  {
    H5::H5File f((dir / "test.h5").string(), H5F_ACC_TRUNC);
    H5::Group root = f.openGroup("/");
    string_attribute(root, "test_id", t.test_id);
    string_attribute(root, "protocol", t.protocol);
    string_attribute(root, "engine_version", engine_version);
    string_attribute(root, "spec", spec.dump());
    H5::Group s = f.createGroup("series");
    for (const auto& [name, v] : c) write_dataset(s, name, v);
    write_dataset(s, "stress_tensor_kPa", stress, 9);
    H5::Group snaps = f.createGroup("snapshots");
    if (t.snapshots) {
      const double marks[3] = {0.0, 0.1, 0.2};
      for (int k = 0; k < 3; ++k)
        write_snapshot(snaps, k, is_cyclic ? 0.0 : marks[k], is_cyclic ? marks[k] * 10 : 0.0, t);
    }
  }

  const size_t last = rows - 1;
  double max_i = 0;
  for (double v : c["inertial_number"]) max_i = std::max(max_i, v);
  double peak_ratio = 0, peak_gamma = 0;
  for (size_t i = 0; i < rows; ++i) {
    const double r = std::abs(c["tau_top_kPa"][i]) / c["sigma_z_top_kPa"][i];
    if (r > peak_ratio) peak_ratio = r, peak_gamma = c["gamma"][i];
  }
  nlohmann::json summary = {
      {"test_id", t.test_id},
      {"protocol", t.protocol},
      {"spec_hash", "sha256-of-" + t.test_id},
      {"engine_version", engine_version},
      {"n_particles", t.particles},
      {"steps", 100000},
      {"wall_time_s", 12.5},
      {"threads", 1},
      {"e0", t.e0},
      {"sigma_z0_kPa", t.sigma_z0_kPa},
      {"csr", is_cyclic ? nlohmann::json(t.csr) : nlohmann::json(nullptr)},
      {"density_scaling", 1},
      {"local_damping", 0.7},
      {"timestep_s", 1e-7},
      {"max_inertial_number", max_i},
      {"inertial_limit_exceeded", false},
      {"final",
       {{"gamma", c["gamma"][last]},
        {"e", c["e"][last]},
        {"tau_kPa", c["tau_top_kPa"][last]},
        {"sigma_z_kPa", c["sigma_z_top_kPa"][last]},
        {"stress_ratio", c["tau_top_kPa"][last] / c["sigma_z_top_kPa"][last]},
        {"r_u", c["r_u"][last]}}},
      {"peak", {{"stress_ratio", peak_ratio}, {"gamma", peak_gamma}}},
      {"critical",
       {{"reached", false}, {"stress_ratio", nullptr}, {"e", nullptr}, {"sigma_z_kPa", nullptr}}},
      {"n_liq",
       {{"gamma_da_7.5", nullptr},
        {"gamma_sa_3.75", nullptr},
        {"ru_0.95", nullptr},
        {"failure_line", nullptr}}}};
  std::ofstream(dir / "summary.json") << summary.dump(2) << '\n';
}

std::vector<std::filesystem::path> write_paper_like_campaign(const std::filesystem::path& root) {
  std::vector<std::filesystem::path> dirs;
  auto add = [&](const SyntheticTest& t) {
    dirs.push_back(root / t.test_id);
    write_job_dir(dirs.back(), t);
  };
  for (double s : {100.0, 200.0}) {
    const std::string p = s == 100.0 ? "100" : "200";
    const double e0 = s == 100.0 ? 0.75 : 0.74;
    add({"DEM-SS-D-" + p, "drained_monotonic", e0, s, 0, 0, 0.6, 300, false, 240});
    add({"DEM-SS-U-" + p, "undrained_monotonic", e0, s, 0, 0, 0.6, 300, s == 200.0, 240});
  }
  // CSR = a N^-b with a = 0.22 (100 kPa) and 0.25 (200 kPa), b = 0.34
  for (double s : {100.0, 200.0}) {
    const double a = s == 100.0 ? 0.22 : 0.25;
    const std::string p = s == 100.0 ? "100" : "200";
    for (const auto& [csr, tag] :
         std::vector<std::pair<double, std::string>>{{0.10, "01"}, {0.12, "012"}, {0.14, "014"}}) {
      SyntheticTest t{"DEM-CSS-U-" + p + "-" + tag,
                      "undrained_cyclic",
                      s == 100.0 ? 0.75 : 0.74,
                      s,
                      csr,
                      std::pow(csr / a, -1 / 0.34),
                      0.6,
                      400,
                      p == "200" && tag == "012",
                      240};
      add(t);
    }
  }
  return dirs;
}

}  // namespace shearlab::test
