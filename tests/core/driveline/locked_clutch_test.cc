// Locked clutches of a driveline (DrivelineConfig::locked, as the powertrain's `locked`):
// always stuck whatever the load, their reaction reported, never an event; and the errors.
#include "core/driveline/driveline_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/sim/simulate.h"
#include "tests/core/test_support/expect_input_error.h"
#include "tests/core/test_support/driveline_scenario.h"

namespace wedgeshift {
namespace {

using test_support::ExpectInputError;

// A ring gear held by a locked brake, the sun driven by a ramp torque, the carrier an inertia:
// ω_C = ω_S / (1 + K), the brake carries K · T_sun (T_S : T_R = 1 : K, MODEL.md §5) with
// T_sun the torque the sun passes on. With J on the carrier only: J ω̇_C = (1 + K) τ, and
// the ring's reaction is K τ; 1e6 N·m by the end, no capacity to break.
TEST(LockedClutch, HoldsAPlanetarySetsRingAtAnyLoad) {
  DrivelineConfig d;
  d.members = {{"sun", 0.0, 0.0, 0.0}, {"ring", 0.0, 0.0, 0.0}, {"carrier", 2.0, 0.0, 0.0}};
  d.planetary_sets = {{"P", 2.5, "sun", "ring", "carrier"}};
  DrivelineClutch brake;
  brake.name = "B";
  brake.a = "ring";
  brake.b = "ground";
  d.clutches = {brake};
  d.locked = {"B"};
  TorqueSignal ramp;
  ramp.table = Profile{{0.0, 1.0}, {0.0, 4e5}};
  d.torques = {{"sun", ramp}};
  const SimulateOutcome out =
      Simulate(test_support::DrivelineScenario(d, 1.0, 10.0, 1e-10, 1e-12, "locked"));
  ASSERT_TRUE(out.ok()) << out.error;
  EXPECT_TRUE(out.result.events.empty());
  const SimResult& r = out.result;
  const auto& last = r.trajectory.rows.back();
  EXPECT_EQ(last[r.trajectory.Column("B_mode")], DrivelineModel::kStuck);
  EXPECT_EQ(last[r.trajectory.Column("ring_w_rad_s")], 0.0);
  // ω_C(1) = (1 + K) ∫τ / J = 3.5 · 2e5 / 2; the sun turns 3.5 times faster.
  EXPECT_NEAR(last[r.trajectory.Column("carrier_w_rad_s")], 3.5e5, 1e-6 * 3.5e5);
  EXPECT_NEAR(last[r.trajectory.Column("sun_w_rad_s")], 3.5 * 3.5e5, 1e-6 * 3.5 * 3.5e5);
  // The reaction magnitude K τ = 2.5 · 4e5 (its sign: the friction-sign torque on the ring).
  EXPECT_NEAR(std::abs(last[r.trajectory.Column("B_torque_Nm")]), 1e6, 1e-6 * 1e6);
}

TEST(LockedClutch, ErrorsNameTheKey) {
  DrivelineConfig d;
  d.members = {{"a", 1.0, 0.0, 0.0}};
  DrivelineClutch c;
  c.name = "B";
  c.a = "a";
  c.b = "ground";
  d.clutches = {c};
  d.locked = {"nope"};
  ExpectInputError([&] { d.Validate("driveline"); }, {"driveline.locked[0]", "unknown clutch"});
  d.locked = {"B", "B"};
  ExpectInputError([&] { d.Validate("driveline"); }, {"driveline.locked[1]", "listed twice"});
  d.locked = {"B"};
  d.clutches[0].fn = ForceSignal::Constant(100.0);
  ExpectInputError([&] { d.Validate("driveline"); },
                   {"driveline.clutches[0].fn", "no fn for a locked clutch"});
  // A locked brake on the only member leaves no motion.
  d.clutches[0].fn = ForceSignal::Constant(0.0);
  ExpectInputError([&] { d.Validate("driveline"); }, {"driveline.gears", "0 degrees of freedom"});
}

}  // namespace
}  // namespace wedgeshift
