#pragma once
// Bit-for-bit comparison of two simulations (determinism, restarts, thread counts).
#include <gtest/gtest.h>

#include <cstring>

#include "engine/simulation.h"

namespace shearlab::engine::test {

inline void expect_identical_states(const Simulation& a, const Simulation& b) {
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  ASSERT_EQ(pa.size(), pb.size());
  const std::size_t bytes = pa.size() * sizeof(Vec3);
  EXPECT_EQ(0, std::memcmp(pa.position.data(), pb.position.data(), bytes));
  EXPECT_EQ(0, std::memcmp(pa.velocity.data(), pb.velocity.data(), bytes));
  EXPECT_EQ(0, std::memcmp(pa.angular_velocity.data(), pb.angular_velocity.data(), bytes));
  EXPECT_EQ(0, std::memcmp(pa.rotation.data(), pb.rotation.data(), bytes));
  EXPECT_EQ(0, std::memcmp(pa.force.data(), pb.force.data(), bytes));
  EXPECT_EQ(0, std::memcmp(pa.torque.data(), pb.torque.data(), bytes));
  const EnergyReport ea = a.energy(), eb = b.energy();
  EXPECT_EQ(ea.kinetic, eb.kinetic);
  EXPECT_EQ(ea.elastic, eb.elastic);
  EXPECT_EQ(ea.ledger.friction_dissipated, eb.ledger.friction_dissipated);
  EXPECT_EQ(ea.ledger.rolling_dissipated, eb.ledger.rolling_dissipated);
  EXPECT_EQ(ea.ledger.dashpot_dissipated, eb.ledger.dashpot_dissipated);
  EXPECT_EQ(ea.ledger.boundary_work, eb.ledger.boundary_work);
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.step_count(), b.step_count());
  for (std::size_t w = 0; w < a.wall_count(); ++w) {
    EXPECT_EQ(a.wall_load(w).force, b.wall_load(w).force);
    EXPECT_EQ(a.wall(w).point, b.wall(w).point);
  }
}

}  // namespace shearlab::engine::test
