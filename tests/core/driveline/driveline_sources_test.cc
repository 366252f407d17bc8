// The driveline's sources and loads (issue 25, core/driveline/driveline_sources.h), each
// against its own closed form: an engine at constant throttle holding a map point against an
// equal load, a converter at stall against its K-factor and torque ratio, a vehicle coasting
// down on aerodynamic drag alone and on rolling resistance alone, and the energy balance of
// an engine → converter → gear → vehicle chain.
#include "core/driveline/driveline_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/sim/simulate.h"
#include "tests/core/test_support/expect_input_error.h"
#include "tests/core/test_support/driveline_scenario.h"

namespace wedgeshift {
namespace {

using test_support::ExpectInputError;

Scenario DrivelineScenario(const DrivelineConfig& d, double t_end) {
  return test_support::DrivelineScenario(d, t_end, 100.0);
}

double Last(const SimResult& r, const std::string& col) {
  return r.trajectory.rows.back()[r.trajectory.Column(col)];
}
double First(const SimResult& r, const std::string& col) {
  return r.trajectory.rows.front()[r.trajectory.Column(col)];
}

// A 3 × 2 map (rad/s × fraction), not monotone in speed, so a wrong axis or row order shows.
EngineParams SmallMap() {
  EngineParams e;
  e.J_e = 0.2;
  e.speed = {0.0, 200.0, 400.0};
  e.throttle = {0.0, 1.0};
  e.torque = {{-10.0, -20.0, -30.0}, {150.0, 250.0, 180.0}};
  return e;
}

TorqueConverterParams SmallConverter() {
  TorqueConverterParams c;
  c.J_t = 0.05;
  c.lambda = {0.0, 0.5, 0.9};
  c.K_factor = {15.0, 16.0, 25.0};
  c.torque_ratio = {2.0, 1.5, 1.0};
  return c;
}

DrivelineEngine Engine(const std::string& member, double throttle) {
  DrivelineEngine e;
  e.name = "eng";
  e.member = member;
  e.data = SmallMap();
  e.throttle = Profile::Constant(throttle);
  return e;
}

// At a map point (200 rad/s, full throttle: 250 N·m) against a 250 N·m load the crank holds
// its speed: the map is read at the right point and the member carries J_e.
TEST(DrivelineSources, EngineAtConstantThrottleHoldsItsMapPoint) {
  DrivelineConfig d;
  d.members = {{"crank", 0.0, 200.0, 0.0}};  // J_kgm2 0: J_e comes from the map data
  d.engines = {Engine("crank", 1.0)};
  d.torques = {{"crank", TorqueSignal::Constant(-250.0)}};
  const SimulateOutcome out = Simulate(DrivelineScenario(d, 1.0));
  ASSERT_TRUE(out.ok()) << out.error;
  EXPECT_NEAR(First(out.result, "eng_torque_Nm"), 250.0, 1e-9);
  EXPECT_NEAR(Last(out.result, "crank_w_rad_s"), 200.0, 1e-7);
  // Off the point: ω̇ = (T_e − 250) / J_e at t = 0, with J_e = 0.2 the only inertia.
  d.members[0].w0 = 300.0;
  DrivelineModel m(d);
  std::vector<double> x = m.InitialState(), xdot(x.size());
  m.Rhs(0.0, x.data(), xdot.data());
  const double T_e = EngineTorque(SmallMap(), 300.0, 1.0);
  EXPECT_GT(T_e, 180.0);  // between the map's 250 and 180, monotone cubic
  EXPECT_LT(T_e, 250.0);
  EXPECT_NEAR(xdot[m.omega_index()], (T_e - 250.0) / 0.2, 1e-9);
  // The engine's work is its power integrated: at the held point 250 · 200 · 1 s.
  EXPECT_NEAR(out.result.MetricValue("engine.eng.work_J"), 250.0 * 200.0, 1e-4);
}

// Stall: the turbine held by a brake, the pump at ω_p. T_p = ω_p² / K(0)² on the pump,
// T_t = t(0) T_p on the turbine, which the brake reacts; the pump decelerates at T_p / J.
TEST(DrivelineSources, ConverterAtStallMatchesItsKFactor) {
  DrivelineConfig d;
  d.members = {{"pump", 0.5, 150.0, 0.0}, {"turbine", 0.0, 0.0, 0.0}};
  DrivelineConverter c;
  c.name = "tc";
  c.pump = "pump";
  c.turbine = "turbine";
  c.data = SmallConverter();
  d.converters = {c};
  DrivelineClutch brake;
  brake.name = "hold";
  brake.a = "turbine";
  brake.b = "ground";
  brake.fn = ForceSignal::Constant(1e5);
  d.clutches = {brake};
  DrivelineModel m(d);
  std::vector<double> x = m.InitialState(), xdot(x.size());
  ASSERT_EQ(m.modes()[0], DrivelineModel::kStuck);
  const double T_p = 150.0 * 150.0 / (15.0 * 15.0);  // 100 N·m
  const std::vector<double> sig = m.Signals(0.0, x.data());
  const std::vector<std::string> names = m.SignalNames();
  auto col = [&](const std::string& n) {
    return sig[std::find(names.begin(), names.end(), n) - names.begin()];
  };
  EXPECT_NEAR(col("tc_pump_torque_Nm"), T_p, 1e-9);
  EXPECT_NEAR(col("tc_turbine_torque_Nm"), 2.0 * T_p, 1e-9);
  // The brake's friction-sign torque: the turbine is pushed forward, so T = +t(0) T_p.
  EXPECT_NEAR(m.ClutchTorques(0.0, x.data())[0], 2.0 * T_p, 1e-9);
  m.Rhs(0.0, x.data(), xdot.data());
  EXPECT_NEAR(xdot[m.omega_index() + 0], -T_p / 0.5, 1e-9);
  EXPECT_EQ(xdot[m.omega_index() + 1], 0.0);
  // The loss at stall is all of the pump's power.
  EXPECT_NEAR(xdot[m.component_index(0)], T_p * 150.0, 1e-9);
}

DrivelineVehicle Vehicle(double mu_R, double A_v) {
  DrivelineVehicle v;
  v.name = "car";
  v.output = "out";
  v.member = "wheel";
  v.data.mu_R = mu_R;
  v.data.A_v = A_v;
  return v;
}

// Coast-down with the output geared 1 : 1 to the vehicle member (so the shaft stays unwound
// and J = J_out + J_v exactly): drag alone, J ω̇ = −a ω², a = ½ ρ c_air A_v r³, r = R_tr/i_d,
// gives ω(t) = ω0 / (1 + a ω0 t / J); rolling resistance alone, far above ω_ε, gives
// ω(t) = ω0 − μ_R m_v g r t / J.
TEST(DrivelineSources, VehicleCoastsDownAsTheClosedForm) {
  const VehicleParams p;
  const double r = p.R_tr / p.i_d, J = 0.3 + p.J_v, w0 = 200.0, t_end = 20.0;
  DrivelineConfig d;
  d.members = {{"out", 0.3, w0, 0.0}, {"wheel", 0.0, w0, 0.0}};
  d.gears = {{"lock", "out", "wheel", 1.0}};
  d.vehicles = {Vehicle(0.0, p.A_v)};
  const SimulateOutcome drag = Simulate(DrivelineScenario(d, t_end));
  ASSERT_TRUE(drag.ok()) << drag.error;
  const double a = 0.5 * p.rho * p.c_air * p.A_v * r * r * r;
  const double w_drag = w0 / (1.0 + a * w0 * t_end / J);
  EXPECT_LT(w_drag, 0.95 * w0);  // the case is not trivial
  EXPECT_NEAR(Last(drag.result, "wheel_w_rad_s"), w_drag, 1e-6 * w0);
  EXPECT_NEAR(Last(drag.result, "car_shaft_torque_Nm"), 0.0, 1e-6);
  EXPECT_NEAR(Last(drag.result, "car_speed_kmh"), w_drag * r * 3.6, 1e-6 * w0);
  // Road-load work = ΔKE.
  EXPECT_NEAR(drag.result.MetricValue("vehicle.car.road_load_work_J"),
              0.5 * J * (w_drag * w_drag - w0 * w0), 1e-6 * 0.5 * J * w0 * w0);

  d.vehicles = {Vehicle(p.mu_R, 0.0)};
  const SimulateOutcome roll = Simulate(DrivelineScenario(d, t_end));
  ASSERT_TRUE(roll.ok()) << roll.error;
  const double w_roll = w0 - p.mu_R * p.m_v * p.g * r * t_end / J;
  EXPECT_LT(w_roll, 0.9 * w0);
  EXPECT_GT(w_roll, 100.0 * p.omega_eps);
  EXPECT_NEAR(Last(roll.result, "wheel_w_rad_s"), w_roll, 1e-7 * w0);
  EXPECT_NEAR(Last(roll.result, "car_road_load_Nm"), p.mu_R * p.m_v * p.g * r, 1e-9);
}

// Engine → converter → turbine geared to the output → compliant shaft → vehicle with road
// load, a throttle step: the work of the engine and the road load equals ΔKE + Δ(spring) +
// damping + converter loss; the shaft is the vehicle's k_v, c_v (wound up by the drive).
TEST(DrivelineSources, EngineConverterVehicleEnergyBalanceCloses) {
  DrivelineConfig d;
  d.members = {{"crank", 0.0, 100.0, 0.0}, {"turbine", 0.0, 0.0, 0.0},
               {"out", 0.05, 0.0, 0.0}, {"wheel", 0.0, 0.0, 0.0}};
  DrivelineEngine e = Engine("crank", 0.0);
  e.throttle = Profile{{0.0, 0.2}, {0.2, 0.6}};
  d.engines = {e};
  DrivelineConverter c;
  c.name = "tc";
  c.pump = "crank";
  c.turbine = "turbine";
  c.data = SmallConverter();
  d.converters = {c};
  d.gears = {{"first", "turbine", "out", 4.0}};
  d.vehicles = {Vehicle(0.015, 2.0)};
  const SimulateOutcome out = Simulate(DrivelineScenario(d, 2.0));
  ASSERT_TRUE(out.ok()) << out.error;
  const SimResult& r = out.result;
  const double eng = r.MetricValue("engine.eng.work_J");
  const double road = r.MetricValue("vehicle.car.road_load_work_J");
  const double loss = r.MetricValue("converter.tc.loss_J");
  EXPECT_GT(eng, 1000.0);
  EXPECT_LT(road, 0.0);
  EXPECT_GT(loss, 0.0);
  EXPECT_NEAR(r.MetricValue("driveline.external_work_J"), eng + road, 1e-9 * eng);
  EXPECT_GT(r.MetricValue("driveline.damping_loss_J"), 0.0);
  EXPECT_GT(std::abs(Last(r, "car_shaft_torque_Nm")), 1.0);
  EXPECT_NEAR(r.MetricValue("driveline.energy_balance_residual_J"), 0.0, 1e-6 * eng);
  EXPECT_GT(Last(r, "wheel_w_rad_s"), 0.0);
}

TEST(DrivelineSources, BadReferencesNameTheKey) {
  DrivelineConfig d;
  d.members = {{"a", 1.0, 0.0, 0.0}, {"b", 1.0, 0.0, 0.0}};
  DrivelineEngine e = Engine("nowhere", 0.5);
  d.engines = {e};
  ExpectInputError([&] { d.Validate("driveline"); }, {"driveline.engines[0].member", "nowhere"});
  d.engines.clear();
  DrivelineConverter c;
  c.name = "tc";
  c.pump = "a";
  c.turbine = "a";
  c.data = SmallConverter();
  d.converters = {c};
  ExpectInputError([&] { d.Validate("driveline"); },
                   {"driveline.converters[0].turbine", "same member as pump"});
  d.converters.clear();
  DrivelineVehicle v = Vehicle(0.015, 2.0);
  v.output = "a";
  v.member = "a";
  d.vehicles = {v};
  ExpectInputError([&] { d.Validate("driveline"); },
                   {"driveline.vehicles[0].member", "same member as output"});
  v.member = "b";
  v.name = "a_name";
  d.vehicles = {v};
  DrivelineEngine e2 = Engine("a", 0.5);
  e2.name = "a_name";
  d.engines = {e2};
  ExpectInputError([&] { d.Validate("driveline"); },
                   {"driveline.vehicles[0].name", "used twice"});
}

}  // namespace
}  // namespace wedgeshift
