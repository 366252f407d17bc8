// A driveline clutch pressed by a hydraulic piston (DrivelineConfig::hydraulic_actuators: the
// powertrain's HydraulicActuator through the ClutchActuator interface) against the closed form:
// a brake on a spinning disc, the piston filled and at its commanded pressure P from the
// start, just past contact (δ0 = s0 − s_fill). Then (core/actuator/hydraulic.h, pressing,
// k_return = 0): c_fill δ̇ = A_p P − F_return − k_pack δ, so
//   δ(t) = δ∞ + (δ0 − δ∞) e^(−t/T),  T = c_fill / k_pack,  δ∞ = (A_p P − F_return) / k_pack,
// F_n = k_pack δ, and with μ_s = μ_k (a constant μ) the disc slows as
//   J ω̇ = −μ N R_cp F_n  ⇒  ω(t) = ω0 − (μ N R_cp k_pack / J) [δ∞ t + (δ0 − δ∞) T (1 − e^(−t/T))]
// until it stops, where the brake locks.
#include "core/driveline/driveline_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/common/field.h"
#include "core/sim/simulate.h"
#include "tests/core/test_support/expect_input_error.h"
#include "tests/core/test_support/driveline_scenario.h"

namespace wedgeshift {
namespace {

using test_support::ExpectInputError;

constexpr double kP = 5e5, kDelta0 = 1e-5, kW0 = 50.0, kJ = 1.0;

DrivelineConfig HydraulicBrake() {
  DrivelineConfig d;
  d.members = {{"disc", kJ, kW0, 0.0}};
  DrivelineClutch c;
  c.name = "B";
  c.a = "disc";
  c.b = "ground";
  d.clutches = {c};
  HydraulicActuatorSlot h;
  h.clutch = "B";
  h.hardware.clutch.mu_s = 0.12;
  h.hardware.clutch.mu_k = 0.12;
  h.pressure = Profile::Constant(kP);
  h.p0 = kP;
  h.s0 = h.hardware.s_fill + kDelta0;
  d.hydraulic_actuators = {h};
  return d;
}

TEST(HydraulicClutch, BrakeSlowsTheDiscAsTheClosedForm) {
  const DrivelineConfig d = HydraulicBrake();
  const HydraulicParams& hp = d.hydraulic_actuators[0].hardware;
  const double T = hp.c_fill / hp.k_pack;
  const double d_inf = (hp.A_p * kP - hp.F_return) / hp.k_pack;
  const double g = 0.12 * hp.clutch.N * hp.clutch.R_cp * hp.k_pack / kJ;
  auto omega = [&](double t) {
    return kW0 - g * (d_inf * t + (kDelta0 - d_inf) * T * (1.0 - std::exp(-t / T)));
  };
  auto fn = [&](double t) { return hp.k_pack * (d_inf + (kDelta0 - d_inf) * std::exp(-t / T)); };
  // The stop: ω(t) = 0 by bisection (ω falls monotonically).
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) (omega(0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
  const double t_stop = 0.5 * (lo + hi);
  ASSERT_GT(t_stop, 0.1);
  ASSERT_LT(t_stop, 0.5);

  const SimulateOutcome out = Simulate(
      test_support::DrivelineScenario(d, 0.6, 100.0, 1e-10, 1e-12, "hydraulic_brake"));
  ASSERT_TRUE(out.ok()) << out.error;
  const SimResult& r = out.result;
  const int w = r.trajectory.Column("disc_w_rad_s");
  const int f = r.trajectory.Column("B_fn_N");
  const int p = r.trajectory.Column("B_pressure_bar");
  for (const auto& row : r.trajectory.rows) {
    EXPECT_NEAR(row[f], fn(row[0]), 1e-6 * hp.k_pack * d_inf) << row[0];
    EXPECT_NEAR(row[p], kP / kBar, 1e-9);
    if (row[0] < t_stop) EXPECT_NEAR(row[w], omega(row[0]), 1e-6 * kW0) << row[0];
    else EXPECT_NEAR(row[w], 0.0, 1e-9) << row[0];
  }
  bool locked = false;
  for (const ModelEvent& e : r.events)
    if (e.actuator == "B" && e.what == "lock") {
      locked = true;
      EXPECT_NEAR(e.time_s, t_stop, 1e-7);
    }
  EXPECT_TRUE(locked);
  EXPECT_NEAR(r.MetricValue("clutch.B.lock_time_s"), t_stop, 1e-7);
  // All the kinetic energy went into the brake.
  EXPECT_NEAR(r.MetricValue("clutch.B.friction_work_J"), 0.5 * kJ * kW0 * kW0,
              1e-6 * 0.5 * kJ * kW0 * kW0);
}

TEST(HydraulicClutch, ErrorsNameTheKey) {
  DrivelineConfig d = HydraulicBrake();
  d.hydraulic_actuators[0].clutch = "nope";
  ExpectInputError([&] { d.Validate("driveline"); },
                   {"driveline.hydraulic_actuators[0].clutch", "unknown clutch"});
  d = HydraulicBrake();
  d.clutches[0].fn = ForceSignal::Constant(10.0);
  ExpectInputError([&] { d.Validate("driveline"); },
                   {"driveline.clutches[0].fn", "hydraulic_actuators[0].hardware", "leave it out"});
  d = HydraulicBrake();
  d.clutches[0].cgeo = 0.5;
  ExpectInputError([&] { d.Validate("driveline"); },
                   {"driveline.clutches[0].friction", "leave it out"});
  d = HydraulicBrake();
  d.hydraulic_actuators.push_back(d.hydraulic_actuators[0]);
  ExpectInputError([&] { d.Validate("driveline"); },
                   {"driveline.hydraulic_actuators[1].clutch", "second actuator"});
  d = HydraulicBrake();
  d.locked = {"B"};
  ExpectInputError([&] { d.Validate("driveline"); },
                   {"driveline.hydraulic_actuators[0].clutch", "is locked"});
  d = HydraulicBrake();
  d.hydraulic_actuators[0].hardware.clutch.friction_law = "smooth";
  ExpectInputError([&] { d.Validate("driveline"); },
                   {"hardware.clutch.friction_law", "stick_slip"});
}

}  // namespace
}  // namespace wedgeshift
