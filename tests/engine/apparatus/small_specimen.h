#pragma once
// A test-sized specimen of the simple shear box: 14 x 10 mm (about 300 grains of the
// assumed 1-2 mm grading), sheared fast (I <= 1e-2) so a test takes seconds.
#include "engine/protocols/test_definition.h"

namespace shearlab::test {

inline engine::TestDefinition small_specimen(engine::Protocol protocol, double e0) {
  engine::TestDefinition t;
  t.test_id = "small";
  t.protocol = protocol;
  t.seed = 1;
  t.psd = engine::GradingCurve::uniform_by_mass(1e-3, 2e-3);
  t.sphericity = engine::SphericityDistribution::constant(0.9);
  t.specimen.length = 0.014;
  t.specimen.height = 0.010;
  t.specimen.e0 = e0;
  t.sigma_z0 = 200e3;
  t.shear.inertial_number_max = 1e-2;
  t.numerics.output_points = 60;
  t.numerics.checkpoint_interval_s = 1e9;
  t.source = "small specimen";
  t.spec_hash = "test";
  return t;
}

}  // namespace shearlab::test
