#include "runner/result_columns.h"

#include "runner/spec_schema.h"

namespace shearlab::runner {
namespace {

// summary.json scalars: column name, JSON path, SQL type.
struct SummaryScalar {
  const char* name;
  const char* path;
  const char* type;
};

constexpr SummaryScalar kSummary[] = {
    {"spec_hash", "$.spec_hash", "TEXT"},
    {"engine_version", "$.engine_version", "TEXT"},
    {"n_particles", "$.n_particles", "INTEGER"},
    {"steps", "$.steps", "INTEGER"},
    {"wall_time_s", "$.wall_time_s", "REAL"},
    {"threads", "$.threads", "INTEGER"},
    {"e0", "$.e0", "REAL"},
    {"sigma_z0_kPa", "$.sigma_z0_kPa", "REAL"},
    {"csr", "$.csr", "REAL"},
    {"density_scaling", "$.density_scaling", "REAL"},
    {"local_damping", "$.local_damping", "REAL"},
    {"timestep_s", "$.timestep_s", "REAL"},
    {"max_inertial_number", "$.max_inertial_number", "REAL"},
    {"inertial_limit_exceeded", "$.inertial_limit_exceeded", "INTEGER"},
    {"final_gamma", "$.final.gamma", "REAL"},
    {"final_e", "$.final.e", "REAL"},
    {"final_tau_kPa", "$.final.tau_kPa", "REAL"},
    {"final_sigma_z_kPa", "$.final.sigma_z_kPa", "REAL"},
    {"final_stress_ratio", "$.final.stress_ratio", "REAL"},
    {"final_r_u", "$.final.r_u", "REAL"},
    {"peak_stress_ratio", "$.peak.stress_ratio", "REAL"},
    {"peak_gamma", "$.peak.gamma", "REAL"},
    {"critical_reached", "$.critical.reached", "INTEGER"},
    {"critical_stress_ratio", "$.critical.stress_ratio", "REAL"},
    {"critical_e", "$.critical.e", "REAL"},
    {"critical_sigma_z_kPa", "$.critical.sigma_z_kPa", "REAL"},
    {"n_liq_gamma_da_7_5", "$.n_liq.\"gamma_da_7.5\"", "REAL"},
    {"n_liq_gamma_sa_3_75", "$.n_liq.\"gamma_sa_3.75\"", "REAL"},
    {"n_liq_ru_0_95", "$.n_liq.\"ru_0.95\"", "REAL"},
    {"n_liq_failure_line", "$.n_liq.failure_line", "REAL"},
};

}  // namespace

std::vector<db::ResultColumn> result_columns() {
  std::vector<db::ResultColumn> out;
  for (const auto& s : kSummary) out.push_back({s.name, "summary", s.path, s.type});
  for (const auto& f : test_spec_fields()) {
    if (f.path == "test_id" || f.path == "protocol") continue;  // plain columns already
    if (f.type == FieldType::number_array || f.type == FieldType::integer_array) continue;
    std::string name = "spec_" + f.path;
    for (auto& ch : name) {
      if (ch == '.') ch = '_';
    }
    const char* type = f.type == FieldType::integer                                   ? "INTEGER"
                       : (f.type == FieldType::string || f.type == FieldType::choice) ? "TEXT"
                                                                                      : "REAL";
    out.push_back({name, "spec", "$." + f.path, type});
  }
  return out;
}

}  // namespace shearlab::runner
