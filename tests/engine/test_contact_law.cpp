// The contact law as a pure function: normal, shear and rolling parts.
#include <gtest/gtest.h>

#include "engine/contact/law.h"
#include "engine/contact/model.h"

using namespace shearlab::engine;

TEST(ContactLaw, normal_force_is_kn_times_overlap_without_dashpot) {
  contact::Params p;
  p.kn = 1e5;
  contact::Kinematics k;
  k.normal = Vec3::UnitX();
  k.overlap = 1e-6;
  k.dt = 1e-7;
  const contact::Outcome o = contact::evaluate(p, k, {});
  EXPECT_DOUBLE_EQ(o.normal_force, 0.1);
  EXPECT_DOUBLE_EQ(o.force.x(), 0.1);
}
