#include "engine/protocols/simple_shear_test.h"

#include "core/errors.h"
#include "core/format.h"
#include "engine/io/output_folder.h"
#include "engine/protocols/test_run.h"

namespace shearlab::engine {

const char* protocol_name(Protocol p) {
  switch (p) {
    case Protocol::drained_monotonic:
      return "drained_monotonic";
    case Protocol::undrained_monotonic:
      return "undrained_monotonic";
    case Protocol::undrained_cyclic:
      return "undrained_cyclic";
    case Protocol::periodic_simple_shear:
      return "periodic_simple_shear";
    case Protocol::periodic_drained_simple_shear:
      return "periodic_drained_simple_shear";
  }
  return "?";
}

void validate_test_definition(const TestDefinition& t) {
  const std::string& src = t.source;
  validate_grading_curve(t.psd, src, "psd");
  validate_sphericity(t.sphericity, src, "sphericity");
  // The periodic cell must hold twice the neighbour cutoff, d_max + skin with the skin up
  // to 0.2 d_max: 2.4 d_max (2.0 and 2.1 passed here and failed at the start of the run).
  if (!(t.specimen.thickness_dmax >= 2.4))
    throw InputError(src, "specimen.thickness_dmax",
                     "must be at least 2.4 (d_max): the periodic thickness holds twice d_max plus the "
                     "neighbour skin");
  // No random packing of spheres of this kind of grading gets much denser than
  // random close packing (solid fraction about 0.64-0.66, e about 0.52-0.56).
  if (!(t.specimen.e0 >= 0.5 && t.specimen.e0 < 2.0))
    throw InputError(src, "specimen.e0",
                     "must be in [0.5, 2): spheres do not pack denser than e = 0.5 (random close packing), got " +
                         format_number(t.specimen.e0));
  if (!(t.sigma_z0 > 0)) throw InputError(src, "consolidation.sigma_z0_kPa", "must be > 0");
  if (t.protocol == Protocol::undrained_cyclic && !(t.shear.csr > 0))
    throw InputError(src, "shear.csr", "must be > 0 for a cyclic test");
  if (t.material.plate_roughness == PlateRoughness::glued_grains &&
      (t.protocol == Protocol::periodic_simple_shear || t.protocol == Protocol::periodic_drained_simple_shear))
    throw InputError(src, "material.plate_roughness",
                     "glued_grains needs the box's plates; a periodic protocol has none (allowed: flat)");
  if (t.specimen.height < 4 * t.psd.d_max() || t.specimen.length < 4 * t.psd.d_max())
    throw InputError(src, "specimen", "length and height must be at least 4 d_max");
}

TestSummary run_simple_shear_test(const TestDefinition& test, const RunOptions& options) {
  validate_test_definition(test);
  std::filesystem::create_directories(options.out_dir);
  io::check_output_folder(options.out_dir, io::RunKind::test,
                          {"test.h5", "test.xmf", "checkpoint.h5", "progress.json", "summary.json"},
                          {test.source});
  detail::TestRun run(test, options);
  return run.run();
}

}  // namespace shearlab::engine
