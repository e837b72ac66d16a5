#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/apparatus/grading_curve.h"
#include "engine/apparatus/sphericity.h"
#include "engine/contact/mixing.h"
#include "engine/measure/liquefaction.h"

namespace shearlab::engine {

// A test spec (docs/test-spec.md) as the engine receives it: typed, in SI units, checked
// at the edge. The JSON text travels along only to be stored with the results.
enum class Protocol {
  drained_monotonic,
  undrained_monotonic,
  undrained_cyclic,
  periodic_simple_shear,         // constant volume, Lees-Edwards, no walls
  periodic_drained_simple_shear  // constant sigma_zz (cell height servo), Lees-Edwards, no walls
};
const char* protocol_name(Protocol p);

// The surface of the box's top and bottom plates: flat (the paper's: a plane with
// top_bottom_wall_friction) or roughened with one layer of glued grains of size d50
// (engine/apparatus/plate_grains.h; docs/apparatus.md, Critical state).
enum class PlateRoughness { flat, glued_grains };

struct MaterialDefinition {
  double friction = 0.575;  // interparticle mu (Table 2)
  double e_star = 4e8;      // [Pa]
  double kratio = 2.0;
  double particle_density = 2650;  // [kg/m^3], Gs 2.65
  RollingMixing rolling_mixing = RollingMixing::mean;
  std::optional<double> rolling_friction;  // nullopt: per particle from sphericity (paper eq. 3)
  double side_wall_friction = 0.15;
  double top_bottom_wall_friction = 1.0;
  PlateRoughness plate_roughness = PlateRoughness::flat;
  double normal_damping_ratio = 0.0;
  double shear_damping_ratio = 0.0;
};

struct SpecimenDefinition {
  double length = 0.070, height = 0.030;  // [m], x and z
  double thickness_dmax = 2.5;            // periodic y thickness in d_max
  double e0 = 0.75;                       // target void ratio
  // Friction while the radii grow. nullopt: automatic (the radii grow under a stress
  // servo and the friction is lowered until the box holds e0, docs/apparatus.md); a
  // number: that friction, radii grown on a fixed schedule.
  std::optional<double> generation_friction;
};

struct ShearDefinition {
  double gamma_max = 0.25;
  double csr = 0.0;  // cyclic only
  int n_cycles_max = 50;
  double inertial_number_max = 1e-4;
  std::optional<double> strain_rate;  // [1/s], nullopt: automatic
  std::optional<double> period;       // [s], nullopt: automatic
};

struct NumericsDefinition {
  double timestep_safety = 0.2;
  double local_damping = 0.7;
  double density_scaling = 1.0;
  int output_points = 400;
  std::vector<double> snapshot_gammas = {0.0, 0.1, 0.2};
  std::vector<int> snapshot_cycles = {0, 1, 5};
  double checkpoint_interval_s = 60;
};

struct TestDefinition {
  std::string test_id;
  Protocol protocol = Protocol::drained_monotonic;
  std::uint64_t seed = 1;
  MaterialDefinition material;
  GradingCurve psd;
  bool psd_is_assumed_default = false;  // the uniform 1-2 mm ASSUMPTION, recorded with results
  SphericityDistribution sphericity;
  SpecimenDefinition specimen;
  double sigma_z0 = 200e3;  // [Pa]
  ShearDefinition shear;
  LiquefactionCriterion stop = LiquefactionCriterion::gamma_da_7_5;
  double failure_line_tan_phi = 0.6;  // ASSUMPTION (LiquefactionThresholds)
  NumericsDefinition numerics;
  // Identity, stored with the results.
  std::string source;     // where the spec came from (errors name it)
  std::string spec_json;  // canonical text of the resolved spec
  std::string spec_hash;
  std::string engine_version, build;  // of the binary running it, stored in test.h5
};

// Checks what only the engine can judge (relations between fields); throws InputError
// naming the field: thickness under 2 d_max, a void ratio no packing of these spheres
// reaches, non-positive stresses, CSR <= 0 for a cyclic test.
void validate_test_definition(const TestDefinition& t);

}  // namespace shearlab::engine
