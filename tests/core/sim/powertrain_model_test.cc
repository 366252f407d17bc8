// The powertrain model assembled from data (MODEL.md §4–5): power balance of the gearbox
// coordinates in every gear and in a 2-DOF shift state with actuators, the gear ratios the
// model shows, the AutoDiff Jacobian against finite differences (bench and powertrain), a
// launch run in 1st, and every model-assembly error a user can meet.
#include "core/sim/powertrain_model.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/clutch/friction.h"
#include "core/common/eigen.h"
#include "core/common/error.h"
#include "core/powertrain/torque_converter.h"
#include "core/powertrain/vehicle.h"
#include "core/sim/bench_model.h"
#include "core/sim/simulate.h"
#include "tests/core/test_support/expect_input_error.h"
#include "tests/core/test_support/six_t40.h"

namespace wedgeshift {
namespace {

using test_support::SixT40;

const std::vector<std::pair<std::string, double>> kRatios = {
    {"1", 4.584}, {"2", 2.965}, {"3", 1.912}, {"4", 1.446},
    {"5", 1.000}, {"6", 0.746}, {"R", -2.937}};

// A small hand-made engine map (speed nodes in rad/s, throttle 0..1) and converter table.
// Test states are chosen away from their nodes so the finite differences see one segment.
EngineParams SmallEngine() {
  EngineParams e;
  e.J_e = 0.137;
  e.speed = {0.0, 200.0, 400.0, 700.0};
  e.throttle = {0.0, 1.0};
  e.torque = {{10.0, -15.0, -25.0, -40.0}, {120.0, 220.0, 240.0, 150.0}};
  return e;
}

TorqueConverterParams SmallConverter() {
  TorqueConverterParams c;
  c.J_t = 0.06;
  c.lambda = {0.0, 0.5, 0.9};
  c.K_factor = {15.0, 16.0, 25.0};
  c.torque_ratio = {2.0, 1.5, 1.0};
  return c;
}

PowertrainConfig BaseConfig(const std::vector<std::string>& locked) {
  PowertrainConfig c;
  c.engine = SmallEngine();
  c.converter = SmallConverter();
  c.gearbox = SixT40();
  c.J_out = 0.05;
  c.locked = locked;
  c.throttle = Profile::Constant(0.5);
  return c;
}

// 2-DOF config of a shift state: C1234 held, a dual-wedge actuator pressing CB26 (in contact,
// F_n > 0) and a filled hydraulic piston on CB1R.
PowertrainConfig ShiftConfig() {
  PowertrainConfig c = BaseConfig({"C1234"});
  WedgeActuatorSlot w;
  w.clutch = "CB26";
  w.orientation = -1;
  w.current = Profile::Constant(1.5);
  // 1.5 × the clearance: S_cp = 1 mm, F_n = k_wp S_cp + c_wp Ṡ_cp ≈ 1300 N.
  w.theta_wb0 = 1.5 * w.hardware.S_wb0 / WedgeLever(w.hardware);
  w.theta_wb_dot0 = 0.2;
  c.wedge_actuators.push_back(w);
  HydraulicActuatorSlot h;
  h.clutch = "CB1R";
  h.pressure = Profile::Constant(10e5);
  h.p0 = 8e5;
  // Pressing at rest on the pack: F_n = k_pack (s − s_fill) = A_p p − F_return.
  h.s0 = h.hardware.s_fill + (h.hardware.A_p * h.p0 - h.hardware.F_return) / h.hardware.k_pack;
  c.hydraulic_actuators.push_back(h);
  c.engine_speed0 = 260.0;
  c.vehicle_speed0 = 20.0 / 3.6;
  c.input_speed0 = 170.0;  // λ ≈ 0.65, away from the converter nodes
  return c;
}

// State layout of PowertrainModel (powertrain_model.h): ω_e | q (d) | φ | ω_v | actuator
// states... The friction-work states are found by probing: the signal
// "<clutch>_friction_work_J" reads its state directly.
struct Layout {
  int d = 1;
  std::vector<int> work;  // per actuated clutch: wedges then pistons (config order)
  int q(int j) const { return 1 + j; }
  int twist() const { return 1 + d; }
  int omega_v() const { return 2 + d; }
};

double Signal(const PowertrainModel& m, const std::vector<double>& row, const std::string& name);

std::vector<std::string> ActuatedClutches(const PowertrainConfig& c) {
  std::vector<std::string> out;
  for (const auto& w : c.wedge_actuators) out.push_back(w.clutch);
  for (const auto& h : c.hydraulic_actuators) out.push_back(h.clutch);
  return out;
}

Layout LayoutOf(const PowertrainModel& m, const PowertrainConfig& c, const std::vector<double>& x) {
  Layout L;
  L.d = m.kinematics().dof();
  const std::vector<double> base = m.Signals(0.3, x.data());
  EXPECT_EQ(Signal(m, base, "shaft_twist_rad"), x[L.twist()]) << "state layout changed";
  for (const std::string& cl : ActuatedClutches(c)) {
    int found = -1;
    for (int i = 0; i < m.size(); ++i) {
      std::vector<double> probe = x;
      probe[i] += 1.0;
      const std::vector<double> row = m.Signals(0.3, probe.data());
      if (Signal(m, row, cl + "_friction_work_J") == Signal(m, base, cl + "_friction_work_J") + 1.0)
        found = i;
    }
    EXPECT_GE(found, 0) << "no friction-work state for " << cl;
    L.work.push_back(found);
  }
  return L;
}

double Signal(const PowertrainModel& m, const std::vector<double>& row, const std::string& name) {
  const std::vector<std::string> names = m.SignalNames();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    ADD_FAILURE() << "no signal " << name;
    return NAN;
  }
  return row[it - names.begin()];
}

// Power balance of the gearbox coordinates, computed from the members' speeds (ω = G q) and
// the model's ẋ, independently of the model's reduced-inertia matrix:
//   d/dt(½ Σ J_m ω_m² + ½ J_t ω_in² + ½ J_out ω_out²) = T_t ω_in − T_v ω_out − Σ T_c·slip.
void ExpectPowerBalance(PowertrainModel& model, const PowertrainConfig& c,
                        const std::vector<double>& x, const std::string& label) {
  const Layout L = LayoutOf(model, c, x);
  std::vector<double> xdot(model.size(), NAN);
  model.Rhs(0.3, x.data(), xdot.data());
  const GearboxKinematics& k = model.kinematics();
  Eigen::VectorXd q(L.d), qdot(L.d);
  for (int j = 0; j < L.d; ++j) {
    q(j) = x[L.q(j)];
    qdot(j) = xdot[L.q(j)];
  }
  const Eigen::VectorXd w = k.member_speed_map() * q, wdot = k.member_speed_map() * qdot;
  const double w_in = k.input_row().dot(q), w_out = k.output_row().dot(q);
  const double wdot_in = k.input_row().dot(qdot), wdot_out = k.output_row().dot(qdot);
  double kinetic_rate = c.converter.J_t * w_in * wdot_in + c.J_out * w_out * wdot_out;
  for (int m = 0; m < w.size(); ++m) kinetic_rate += c.gearbox.members[m].J * w(m) * wdot(m);

  const double T_t = TorqueConverter<double>(c.converter, x[0], w_in).T_t;
  const double T_v = ShaftTorque<double>(c.vehicle, x[L.twist()], w_out - x[L.omega_v()]);
  double dissipation = 0.0;
  for (int w : L.work) dissipation += xdot[w];
  const double P_in = T_t * w_in, P_out = T_v * w_out;
  const double scale = std::abs(P_in) + std::abs(P_out) + std::abs(dissipation);
  EXPECT_GT(std::abs(P_in), 1000.0) << label;  // a non-trivial state
  EXPECT_NEAR(kinetic_rate, P_in - P_out - dissipation, 1e-10 * scale) << label;

  // The friction-work rates are T_c·slip of the clutch signals (slips in rpm); a held
  // (stuck) clutch does no friction work.
  const std::vector<double> row = model.Signals(0.3, x.data());
  const std::vector<std::string> clutches = ActuatedClutches(c);
  for (std::size_t i = 0; i < clutches.size(); ++i) {
    const std::string& cl = clutches[i];
    const double slip = Signal(model, row, cl + "_slip_rpm") * kRpm;
    const double T_c = Signal(model, row, cl + "_clutch_torque_Nm");
    const double work_rate = xdot[L.work[i]];
    if (Signal(model, row, cl + "_held") == 1.0) {
      EXPECT_EQ(work_rate, 0.0) << label << " " << cl;
      EXPECT_NEAR(slip, 0.0, 1e-9) << label << " " << cl;
    } else {
      EXPECT_NEAR(work_rate, T_c * slip, 1e-9 * std::abs(T_c * slip) + 1e-9) << label << " " << cl;
      EXPECT_GT(work_rate, 0.0) << label << " " << cl << ": dissipation >= 0";
    }
  }
}

TEST(PowertrainModel, PowerBalanceInEveryGear) {
  for (const auto& [gear, ratio] : kRatios) {
    PowertrainConfig c = BaseConfig(FindGear(SixT40(), gear).locked);
    c.engine_speed0 = 260.0;
    c.vehicle_speed0 = 5.0;
    PowertrainModel model(c);
    ASSERT_EQ(model.kinematics().dof(), 1) << gear;
    std::vector<double> x = model.InitialState();
    const Layout L = LayoutOf(model, c, x);
    // Gearbox input at λ = 0.65 with the vehicle behind it: a twisted, slipping shaft.
    x[L.q(0)] = 0.65 * x[0];
    x[L.twist()] = 0.004;
    x[L.omega_v()] = 0.9 * x[L.q(0)] / ratio;
    ExpectPowerBalance(model, c, x, "gear " + gear);
  }
}

TEST(PowertrainModel, PowerBalanceWithActuatorsInDof2) {
  PowertrainConfig c = ShiftConfig();
  PowertrainModel model(c);
  ASSERT_EQ(model.kinematics().dof(), 2);
  std::vector<double> x = model.InitialState();
  const Layout L = LayoutOf(model, c, x);
  x[L.twist()] = 0.003;
  // The wedge is in contact with F_n > 0 and the piston is filled: both clutches carry torque.
  const std::vector<double> row = model.Signals(0.3, x.data());
  EXPECT_GT(Signal(model, row, "CB26_F_n_N"), 500.0);
  EXPECT_GT(Signal(model, row, "CB1R_F_n_N"), 1000.0);
  EXPECT_GT(std::abs(Signal(model, row, "CB26_clutch_torque_Nm")), 10.0);
  EXPECT_GT(std::abs(Signal(model, row, "CB1R_clutch_torque_Nm")), 10.0);
  ExpectPowerBalance(model, c, x, "dof 2");

  // Member inertias (the option of MODEL.md §4) enter the kinetic energy the same way.
  PowertrainConfig ci = ShiftConfig();
  for (std::size_t m = 0; m < ci.gearbox.members.size(); ++m)
    ci.gearbox.members[m].J = 0.001 * (m + 1);
  PowertrainModel mi(ci);
  std::vector<double> xi = mi.InitialState();
  xi[LayoutOf(mi, ci, xi).twist()] = 0.003;
  ExpectPowerBalance(mi, ci, xi, "dof 2, member inertias");
}

// The stick/slip option: CB1R stuck (its reaction λ holds the slip at zero), CB26 slipping
// under the wedge. The reaction does no work, so the balance keeps only CB26's dissipation.
PowertrainConfig HeldConfig() {
  PowertrainConfig c = ShiftConfig();
  c.hydraulic_actuators[0].p0 = 12e5;
  c.hydraulic_actuators[0].pressure = Profile::Constant(12e5);
  c.held = {"CB1R"};
  return c;
}

TEST(PowertrainModel, PowerBalanceWithAHeldClutch) {
  PowertrainConfig c = HeldConfig();
  PowertrainModel model(c);
  std::vector<double> x = model.InitialState();
  const Layout L = LayoutOf(model, c, x);
  x[L.twist()] = 0.003;
  const std::vector<double> row = model.Signals(0.3, x.data());
  EXPECT_EQ(Signal(model, row, "CB1R_held"), 1.0);
  EXPECT_EQ(Signal(model, row, "CB26_held"), 0.0);
  EXPECT_GT(std::abs(Signal(model, row, "CB1R_clutch_torque_Nm")), 10.0);
  // Held in 2 DOF with C1234 locked is 1st gear: input / output = 4.584.
  EXPECT_NEAR(Signal(model, row, "input_speed_rpm") / Signal(model, row, "output_speed_rpm"),
              4.584, 1e-3);
  ExpectPowerBalance(model, c, x, "dof 2, CB1R held");
  std::vector<double> xdot(model.size());
  model.Rhs(0.3, x.data(), xdot.data());
  // The held clutch's slip stays constant: s q̇ = 0.
  const Eigen::RowVectorXd s = model.kinematics().clutch_slip_map().row(ClutchIndex(c.gearbox, "CB1R"));
  EXPECT_NEAR(s(0) * xdot[L.q(0)] + s(1) * xdot[L.q(1)], 0.0,
              1e-9 * (std::abs(xdot[L.q(0)]) + std::abs(xdot[L.q(1)])));
}

// A held dual wedge: C1234 locked and CB26 stuck under its wedge (2nd gear), CB1R slipping
// under the filled piston. With θ̇_wb ≠ 0 the block slides on the stuck plate (MODEL.md §3:
// the slip law at ω_w = −θ̇_wb, opposing the motion); at rest within capacity it sticks.
// `clearance` sets F_n (2× the clearance ≈ 2.6 kN, 1.5× ≈ 1.3 kN, 1.02× ≈ 50 N).
PowertrainConfig HeldWedgeConfig(double clearance = 2.0, double rate = 0.2) {
  PowertrainConfig c = ShiftConfig();
  WedgeActuatorSlot& w = c.wedge_actuators[0];
  w.theta_wb0 = clearance * w.hardware.S_wb0 / WedgeLever(w.hardware);
  w.theta_wb_dot0 = rate;
  c.held = {"CB26"};
  return c;
}

// The wedge's own balance while its clutch is held and the block slides, with T_fw computed
// here from the slip law (not read from the model): T_fw = −b μ_k [1 + (μ_s/μ_k − 1)
// e^(−ς|θ̇_wb|)] R_cp F_n, b = sign θ̇_wb, and
//   J θ̈_wb θ̇_wb + W R_wb tan α F_n θ̇_wb = (n K_t I_m + T_fw) θ̇_wb,
// i.e. d/dt(kinetic + spring energy) + c_wp Ṡ_cp² = motor power + the interface's power.
TEST(PowertrainModel, PowerBalanceOfAHeldWedge) {
  for (double rate : {0.2, -0.3}) {
    const PowertrainConfig c = HeldWedgeConfig(2.0, rate);
    PowertrainModel model(c);
    std::vector<double> x = model.InitialState();
    const Layout L = LayoutOf(model, c, x);
    x[L.twist()] = 0.003;
    ExpectPowerBalance(model, c, x, "dof 2, CB26 wedge held");
    const std::vector<double> row = model.Signals(0.3, x.data());
    ASSERT_EQ(Signal(model, row, "CB26_held"), 1.0);
    const int th = 3 + L.d;  // ω_e | q | φ | ω_v | θ_wb, θ̇_wb of the first wedge
    ASSERT_EQ(Signal(model, row, "CB26_theta_wb_rad"), x[th]);
    ASSERT_EQ(Signal(model, row, "CB26_theta_wb_dot_rad_s"), x[th + 1]);

    const WedgeActuatorSlot& w = c.wedge_actuators[0];
    const DualWedgeParams& p = w.hardware;
    const ClutchParams& cl = p.clutch;
    const double lambda = Signal(model, row, "CB26_clutch_torque_Nm");
    const double F = Signal(model, row, "CB26_F_n_N");
    const double I = Signal(model, row, "CB26_current_A");
    const double thd = x[th + 1];
    EXPECT_GT(std::abs(lambda), 10.0);
    const double b = thd > 0 ? 1.0 : -1.0;
    const double T_fw = -b * cl.mu_k *
                        (1.0 + (cl.mu_s / cl.mu_k - 1.0) * std::exp(-cl.varsigma * std::abs(thd))) *
                        cl.R_cp * F;
    EXPECT_NEAR(Signal(model, row, "CB26_T_fw_Nm"), T_fw, 1e-9 * std::abs(T_fw));

    std::vector<double> xdot(model.size());
    model.Rhs(0.3, x.data(), xdot.data());
    const double J = ReflectedInertia(p, true), lever = WedgeLever(p);
    const double stored_rate = J * xdot[th + 1] * thd + lever * F * thd;  // W = +1 (θ_wb > 0)
    const double supplied = (p.n * p.K_t * I + T_fw) * thd;
    EXPECT_NEAR(stored_rate, supplied, 1e-9 * (std::abs(supplied) + std::abs(lever * F * thd)))
        << "rate " << rate;
    // The interface dissipates: T_fw ω_w > 0 with ω_w = −θ̇_wb (the plate is at rest).
    EXPECT_GT(-T_fw * thd, 0.0);
    EXPECT_NEAR(Signal(model, row, "CB26_P_interface_loss_W"), -T_fw * thd, 1e-9 * std::abs(T_fw));
    // The quadrature of the block's friction work integrates the same T_fw θ̇_wb: find the
    // electrical-energy state (its signal reads it) and step to the friction work.
    int e = -1;
    for (int i = 0; i < model.size(); ++i) {
      std::vector<double> probe = x;
      probe[i] += 1.0;
      if (Signal(model, model.Signals(0.3, probe.data()), "CB26_electrical_energy_J") ==
          Signal(model, row, "CB26_electrical_energy_J") + 1.0)
        e = i;
    }
    ASSERT_GE(e, 0);
    EXPECT_NEAR(xdot[e - kEnergyElectrical + kEnergyBlockFriction], T_fw * thd,
                1e-9 * std::abs(T_fw * thd));
  }
}

// 2nd gear held by the CB26 wedge alone (no piston), a throttle step at 0.3 s steps the
// reaction λ. The block is stuck to the stuck plate (MODEL.md §3): θ̇_wb = 0 is a constraint,
// T_fw = W R_wb tan α F_n − n K_t I_m (eq 24 at rest) within μ_s R_cp F_n, and λ does not
// enter the block's balance, so the block does not move, F_n does not creep and nothing rings.
TEST(PowertrainModel, HeldWedgeBlockStaysStuckThroughAStepOfReaction) {
  Scenario sc;
  sc.name = "held_wedge_step";
  sc.kind = "powertrain";
  sc.t_end = 1.0;
  sc.sample_rate = 1000.0;
  sc.powertrain = BaseConfig({"C1234"});
  sc.powertrain.throttle = Profile{{0.0, 0.3, 0.32}, {0.2, 0.2, 0.6}};
  sc.powertrain.engine_speed0 = 250.0;
  sc.powertrain.vehicle_speed0 = 15.0 / 3.6;  // input ≈ 0.6 × engine speed: the engine drives
  WedgeActuatorSlot w;
  w.clutch = "CB26";
  w.orientation = -1;
  w.current = Profile::Constant(3.0);  // Slope A
  sc.powertrain.wedge_actuators.push_back(w);
  sc.powertrain.held = {"CB26"};
  // At rest with a balance of 12.5 N·m at the interface (capacity ≈ 20.7 N·m at 1.4 kN).
  const DualWedgeParams& p = w.hardware;
  sc.powertrain.wedge_actuators[0].theta_wb0 =
      (p.S_wb0 + (p.n * p.K_t * 3.0 + 12.5) / WedgeLever(p) / p.k_wp) / WedgeLever(p);
  const SimulateOutcome r = Simulate(sc);
  ASSERT_TRUE(r.ok()) << r.error;
  const Trajectory& tr = r.result.trajectory;
  const auto t = tr.Series("time_s");
  const auto held = tr.Series("CB26_held");
  const auto rate = tr.Series("CB26_theta_wb_dot_rad_s");
  const auto F = tr.Series("CB26_F_n_N");
  const auto T_fw = tr.Series("CB26_T_fw_Nm");
  const auto lambda = tr.Series("CB26_clutch_torque_Nm");
  const auto I = tr.Series("CB26_current_A");
  double lambda_before = 0.0, lambda_after = 0.0;
  const double lever = WedgeLever(p);
  for (std::size_t i = 0; i < t.size(); ++i) {
    ASSERT_EQ(held[i], 1.0) << "t " << t[i];
    EXPECT_EQ(rate[i], 0.0) << "t " << t[i];
    EXPECT_EQ(F[i], F[0]) << "t " << t[i];
    EXPECT_NEAR(T_fw[i], lever * F[i] - p.n * p.K_t * I[i], 1e-9) << "t " << t[i];
    EXPECT_NEAR(T_fw[i], 12.5, 1e-6) << "t " << t[i];
    EXPECT_LE(std::abs(T_fw[i]), p.clutch.mu_s * p.clutch.R_cp * F[i]);
    if (std::abs(t[i] - 0.29) < 1e-9) lambda_before = lambda[i];
    lambda_after = lambda[i];
  }
  EXPECT_GT(std::abs(lambda_after - lambda_before), 10.0);  // the step of reaction
}

TEST(PowertrainModel, GearRatioSeenByTheModel) {
  for (const auto& [gear, ratio] : kRatios) {
    PowertrainConfig c = BaseConfig(FindGear(SixT40(), gear).locked);
    c.engine_speed0 = 250.0;
    c.vehicle_speed0 = (ratio > 0 ? 30.0 : -10.0) / 3.6;
    PowertrainModel model(c);
    const std::vector<double> x = model.InitialState();
    const std::vector<double> row = model.Signals(0.0, x.data());
    const double in = Signal(model, row, "input_speed_rpm");
    const double out = Signal(model, row, "output_speed_rpm");
    ASSERT_GT(std::abs(out), 1.0) << gear;
    // MODEL.md §5 quotes the ratios to 3 decimals (K fitted to the published 6T40 ratios);
    // the model's kinematics must agree with the static analysis of the gear to round-off.
    EXPECT_NEAR(in / out, ratio, 1e-3) << "gear " << gear;
    EXPECT_NEAR(in / out, AnalyzeGear(c.gearbox, FindGear(c.gearbox, gear)).ratio, 1e-12)
        << "gear " << gear;
    // The vehicle starts with the output (no initial twist).
    EXPECT_NEAR(Signal(model, row, "vehicle_speed_kmh"), c.vehicle_speed0 * 3.6, 1e-9) << gear;
  }
}

// ∂f/∂x by central differences, column-major like OdeSystem::Jacobian: the leading
// n = size() − num_quadratures() block (the quadratures are outside the Newton system; that
// nothing depends on them is checked below).
std::vector<double> FiniteDifferenceJacobian(OdeSystem& sys, double t, std::vector<double> x) {
  const int N = sys.size();
  const int n = N - sys.num_quadratures();
  std::vector<double> J(n * n), fp(N), fm(N), scale(N);
  sys.StateScales(scale.data());
  for (int j = 0; j < N; ++j) {
    const double x0 = x[j];
    // 1e-7 relative (the stiff locked-ish clutch curves on short scales), at least 1e-9 of
    // the state's scale (the jerk filter's rate starts at 0 inside a row of ω_c² a_v ≈ 1e4).
    const double h = 1e-7 * std::max({1e-2, std::abs(x0), 1e-2 * scale[j]});
    x[j] = x0 + h;
    sys.Rhs(t, x.data(), fp.data());
    x[j] = x0 - h;
    sys.Rhs(t, x.data(), fm.data());
    x[j] = x0;
    for (int i = 0; i < N; ++i) {
      const double d = (fp[i] - fm[i]) / (2.0 * h);
      if (j < n && i < n) J[j * n + i] = d;
      // A quadrature state must not feed back into any derivative.
      if (j >= n) EXPECT_EQ(d, 0.0) << "d f[" << i << "] / d quadrature x[" << j << "]";
    }
  }
  return J;
}

// Every entry within a tolerance relative to the largest entry of its row times the state
// scales (rows mix very different magnitudes: the locked-ish clutch is a stiff damper).
void ExpectJacobianMatchesFiniteDifferences(OdeSystem& sys, double t, const std::vector<double>& x,
                                            const std::string& label) {
  const int n = sys.size() - sys.num_quadratures();
  std::vector<double> J(n * n, NAN);
  sys.Jacobian(t, x.data(), J.data());
  const std::vector<double> fd = FiniteDifferenceJacobian(sys, t, x);
  std::vector<double> scale(sys.size());
  sys.StateScales(scale.data());
  int nonzero = 0;
  for (int i = 0; i < n; ++i) {
    double row_max = 0.0;
    for (int j = 0; j < n; ++j) row_max = std::max(row_max, std::abs(J[j * n + i]) * scale[j]);
    for (int j = 0; j < n; ++j) {
      const double a = J[j * n + i], b = fd[j * n + i];
      if (a != 0.0) ++nonzero;
      EXPECT_NEAR(a, b, 1e-5 * std::abs(a) + 1e-7 * row_max / scale[j] + 1e-9)
          << label << ": d f[" << i << "] / d x[" << j << "]";
    }
  }
  EXPECT_GT(nonzero, n) << label;
}

TEST(PowertrainModel, AutoDiffJacobianMatchesFiniteDifferencesDof1) {
  PowertrainConfig c = BaseConfig({"C1234", "CB1R"});
  c.engine_speed0 = 260.0;
  c.vehicle_speed0 = 4.0;
  PowertrainModel model(c);
  std::vector<double> x = model.InitialState();
  const Layout L = LayoutOf(model, c, x);
  x[L.q(0)] = 0.62 * x[0];
  x[L.twist()] = 0.004;
  x[L.omega_v()] = 0.8 * x[L.q(0)] / 4.584;
  ExpectJacobianMatchesFiniteDifferences(model, 0.3, x, "gear 1");
}

// The Jacobian at the initial state of `c` with the shaft wound up (a non-zero output torque).
void ExpectJacobianMatchesFiniteDifferencesWoundUp(const PowertrainConfig& c,
                                                   const std::string& label) {
  PowertrainModel model(c);
  std::vector<double> x = model.InitialState();
  const Layout L = LayoutOf(model, c, x);
  x[L.twist()] = 0.003;
  ExpectJacobianMatchesFiniteDifferences(model, 0.3, x, label);
}

TEST(PowertrainModel, AutoDiffJacobianMatchesFiniteDifferencesDof2WithActuators) {
  ExpectJacobianMatchesFiniteDifferencesWoundUp(ShiftConfig(), "dof 2 + actuators");
}

TEST(PowertrainModel, AutoDiffJacobianMatchesFiniteDifferencesWithAHeldClutch) {
  ExpectJacobianMatchesFiniteDifferencesWoundUp(HeldConfig(), "dof 2, CB1R held");
}

// The held wedge's Jacobian (MODEL.md §3 hybrid): a block sliding on the stuck plate either
// way, one stuck to it at rest (1.6× the clearance at 1.5 A: balance 21 N·m within 23 N·m),
// and a light one sliding slowly. (At θ̇_wb = 0 exactly a slide starts: the slip law's
// one-sided derivative there is the phase's, which a central difference cannot check.)
TEST(PowertrainModel, AutoDiffJacobianMatchesFiniteDifferencesWithAHeldWedge) {
  ExpectJacobianMatchesFiniteDifferencesWoundUp(HeldWedgeConfig(2.0, 0.2), "CB26 wedge held");
  ExpectJacobianMatchesFiniteDifferencesWoundUp(HeldWedgeConfig(1.6, 0.0), "held, stuck");
  ExpectJacobianMatchesFiniteDifferencesWoundUp(HeldWedgeConfig(1.5, -0.1), "held, sliding back");
  ExpectJacobianMatchesFiniteDifferencesWoundUp(HeldWedgeConfig(1.02, 1e-3), "held, light");
}

TEST(BenchModel, AutoDiffJacobianMatchesFiniteDifferences) {
  for (double sign : {+1.0, -1.0}) {
    BenchConfig c;
    c.current = Profile::Constant(sign * 2.0);
    c.plate_speed = Profile::Constant(100.0 * kRpm);
    c.theta_wb0 = sign * 1.4 * c.actuator.S_wb0 / WedgeLever(c.actuator);  // in contact
    c.theta_wb_dot0 = sign * 0.3;
    BenchModel model(c);
    std::vector<double> x = model.InitialState();
    ExpectJacobianMatchesFiniteDifferences(model, 0.2, x, sign > 0 ? "slope A" : "slope B");
  }
}

TEST(PowertrainModel, LaunchInFirstGear) {
  Scenario sc;
  sc.name = "launch";
  sc.kind = "powertrain";
  sc.t_end = 2.0;
  sc.sample_rate = 200.0;
  sc.powertrain = BaseConfig({"C1234", "CB1R"});
  sc.powertrain.throttle = Profile{{0.0, 0.1}, {0.0, 0.5}};
  sc.powertrain.engine_speed0 = 800.0 * kRpm;
  sc.powertrain.vehicle_speed0 = 0.0;
  const SimulateOutcome r = Simulate(sc);
  ASSERT_TRUE(r.ok()) << r.error;
  const SimResult& res = r.result;
  EXPECT_EQ(res.MetricValue("completed"), 1.0);
  EXPECT_EQ(res.MetricValue("gearbox.dof"), 1.0);
  ASSERT_FALSE(res.trajectory.rows.empty());
  EXPECT_NEAR(res.trajectory.rows.back()[0], 2.0, 1e-9);
  EXPECT_EQ(res.trajectory.rows.size(), 401u);

  const double ratio = 4.584;
  EXPECT_GT(res.MetricValue("final.engine_speed_rpm"), 1500.0);
  EXPECT_GT(res.MetricValue("final.vehicle_speed_kmh"), 5.0);
  EXPECT_GT(res.MetricValue("final.vehicle_accel_m_s2"), 0.5);
  EXPECT_NEAR(res.MetricValue("final.input_speed_rpm") / res.MetricValue("final.output_speed_rpm"),
              ratio, 1e-3);
  // Output torque = ratio × turbine torque less what accelerates J_t and J_out:
  // T_v = i T_t − (J_t i² + J_out) ω̇_out, with ω̇_out ≈ ω̇_v at the end (shaft settled).
  const double T_t = res.MetricValue("final.turbine_torque_Nm");
  const double T_v = res.MetricValue("final.output_torque_Nm");
  const double a_v = res.MetricValue("final.vehicle_accel_m_s2");
  const VehicleParams& v = sc.powertrain.vehicle;
  const double wdot_v = a_v * v.i_d / v.R_tr;
  const double J_t = sc.powertrain.converter.J_t, J_out = sc.powertrain.J_out;
  EXPECT_GT(T_t, 50.0);
  EXPECT_NEAR(T_v, ratio * T_t, 0.15 * ratio * T_t);
  EXPECT_NEAR(T_v, ratio * T_t - (J_t * ratio * ratio + J_out) * wdot_v, 0.03 * ratio * T_t);

  EXPECT_GT(res.stats.steps, 0);
  EXPECT_GT(res.stats.rhs_evals, 0);
  EXPECT_GT(res.stats.jac_evals, 0);
  EXPECT_GT(res.stats.nonlinear_iters, 0);
  // The throttle breakpoint at 0.1 s is a kink of a piecewise-linear profile: by default a
  // restart (solver.restart_at_kinks); with it off, a stop that keeps CVODE's history (issue
  // 24: CvodeIntegrator.AKinkAndANoOpRootAreStopsThatKeepTheHistory).
  EXPECT_EQ(res.stats.restarts + res.stats.continued, 1);
  EXPECT_EQ(res.stats.continued, 0);
  EXPECT_GT(res.MetricValue("solver.steps"), 0.0);
}

using test_support::ExpectInputError;

TEST(PowertrainModelErrors, WedgeOrientationZeroNamesTheSlot) {
  // A zero orientation would cut the wedge off its clutch's slip (MODEL.md §2); the slot's key
  // and what is allowed are named (WedgeActuator, core/sim/wedge_actuator.cc).
  PowertrainConfig c = BaseConfig({"C1234"});
  c.wedge_actuators.push_back({});
  c.wedge_actuators[0].clutch = "CB26";
  c.wedge_actuators[0].orientation = 0;
  ExpectInputError([&] { PowertrainModel m(c); },
                   {"powertrain.wedge_actuators[0].orientation", "must be +1 or -1, got 0"});
}

TEST(PowertrainModelErrors, ActuatorOnUnknownClutch) {
  PowertrainConfig c = BaseConfig({"C1234"});
  c.hydraulic_actuators.push_back({});
  c.hydraulic_actuators[0].clutch = "CB1R";
  c.wedge_actuators.push_back({});
  c.wedge_actuators[0].clutch = "CB62";
  ExpectInputError([&] { PowertrainModel m(c); },
                   {"powertrain.wedge_actuators[0].clutch", "unknown clutch 'CB62'",
                    "C1234, CB1R, CB26, C35R, C456"});
  PowertrainConfig h = BaseConfig({"C1234"});
  h.hydraulic_actuators.push_back({});
  h.hydraulic_actuators[0].clutch = "XX";
  ExpectInputError([&] { PowertrainModel m(h); },
                   {"powertrain.hydraulic_actuators[0].clutch", "unknown clutch 'XX'",
                    "C1234, CB1R, CB26, C35R, C456"});
}

TEST(PowertrainModelErrors, ActuatorOnLockedClutch) {
  PowertrainConfig c = BaseConfig({"C1234", "CB1R"});
  c.wedge_actuators.push_back({});
  c.wedge_actuators[0].clutch = "CB1R";
  ExpectInputError([&] { PowertrainModel m(c); },
                   {"powertrain.wedge_actuators[0].clutch", "'CB1R'", "powertrain.locked",
                    "powertrain.held"});
  PowertrainConfig h = BaseConfig({"C1234", "CB1R"});
  h.hydraulic_actuators.push_back({});
  h.hydraulic_actuators[0].clutch = "C1234";
  ExpectInputError([&] { PowertrainModel m(h); },
                   {"powertrain.hydraulic_actuators[0].clutch", "'C1234'", "powertrain.locked",
                    "powertrain.held"});
}

TEST(PowertrainModelErrors, TwoActuatorsOnOneClutch) {
  PowertrainConfig c = BaseConfig({"C1234"});
  c.wedge_actuators.push_back({});
  c.wedge_actuators[0].clutch = "CB26";
  c.hydraulic_actuators.push_back({});
  c.hydraulic_actuators[0].clutch = "CB26";
  ExpectInputError([&] { PowertrainModel m(c); },
                   {"powertrain.hydraulic_actuators[0].clutch", "'CB26'",
                    "already has an actuator"});
  PowertrainConfig w = BaseConfig({"C1234"});
  w.wedge_actuators.resize(2);
  w.wedge_actuators[0].clutch = "CB1R";
  w.wedge_actuators[1].clutch = "CB1R";
  ExpectInputError([&] { PowertrainModel m(w); },
                   {"powertrain.wedge_actuators[1].clutch", "'CB1R'", "already has an actuator"});
}

// The message says which slot holds the clutch and what is allowed (CONVENTIONS: "<key>:
// <what is wrong>; <what is allowed>").
TEST(PowertrainModelErrors, TwoActuatorsOnOneClutchSaysWhatIsAllowed) {
  PowertrainConfig c = BaseConfig({"C1234"});
  c.wedge_actuators.push_back({});
  c.wedge_actuators[0].clutch = "CB26";
  c.hydraulic_actuators.push_back({});
  c.hydraulic_actuators[0].clutch = "CB26";
  ExpectInputError([&] { PowertrainModel m(c); },
                   {"powertrain.hydraulic_actuators[0].clutch", "wedge_actuators[0]", "; ",
                    "one actuator per clutch"});
}

TEST(PowertrainModelErrors, OverConstrainedLockedSet) {
  const PowertrainConfig c = BaseConfig({"C1234", "CB1R", "CB26"});
  ExpectInputError([&] { PowertrainModel m(c); },
                   {"locked {C1234, CB1R, CB26}", "over-constrained", "lock fewer clutches"});
}

TEST(PowertrainModelErrors, UnderConstrainedLockedSet) {
  const PowertrainConfig c = BaseConfig({});
  ExpectInputError([&] { PowertrainModel m(c); },
                   {"locked {}", "under-constrained (DOF 3)", "at most DOF 2",
                    "lock more clutches"});
}

TEST(PowertrainModelErrors, UnknownLockedClutch) {
  const PowertrainConfig c = BaseConfig({"C1234", "CBXX"});
  ExpectInputError([&] { PowertrainModel m(c); },
                   {"unknown clutch 'CBXX'", "C1234, CB1R, CB26, C35R, C456"});
}

// Errors of the locked set name the key the user wrote, powertrain.locked, like the other
// assembly errors.
TEST(PowertrainModelErrors, LockedSetErrorsNameTheKey) {
  for (const std::vector<std::string>& locked :
       {std::vector<std::string>{"C1234", "CB1R", "CB26"}, std::vector<std::string>{},
        std::vector<std::string>{"C1234", "CBXX"}}) {
    const PowertrainConfig c = BaseConfig(locked);
    ExpectInputError([&] { PowertrainModel m(c); }, {"powertrain.locked"});
  }
}

TEST(PowertrainModelErrors, HeldClutchWithoutActuator) {
  PowertrainConfig c = ShiftConfig();
  c.held = {"C35R"};
  ExpectInputError([&] { PowertrainModel m(c); },
                   {"powertrain.held", "'C35R'", "has no actuator", "wedge_actuators",
                    "hydraulic_actuators"});
  PowertrainConfig u = ShiftConfig();
  u.held = {"NOPE"};
  ExpectInputError([&] { PowertrainModel m(u); }, {"unknown clutch 'NOPE'", "C1234, CB1R"});
}

// `held: [NOPE]` names the key, powertrain.held, as the actuator slots do.
TEST(PowertrainModelErrors, UnknownHeldClutchNamesTheKey) {
  PowertrainConfig u = ShiftConfig();
  u.held = {"NOPE"};
  ExpectInputError([&] { PowertrainModel m(u); }, {"powertrain.held", "unknown clutch 'NOPE'"});
}

TEST(PowertrainModelErrors, TooManyHeldClutches) {
  PowertrainConfig c = ShiftConfig();
  c.held = {"CB1R", "CB26"};
  ExpectInputError(
      [&] {
        PowertrainModel m(c);
        m.InitialState();
      },
      {"powertrain.held", "at most 1"});
}

TEST(PowertrainModelErrors, SimulateThrowsBeforeIntegrating) {
  Scenario sc;
  sc.kind = "powertrain";
  sc.powertrain = BaseConfig({"C1234", "CB1R"});
  sc.powertrain.wedge_actuators.push_back({});
  sc.powertrain.wedge_actuators[0].clutch = "CB1R";
  ExpectInputError([&] { Simulate(sc); }, {"powertrain.wedge_actuators[0].clutch"});
}

}  // namespace
}  // namespace wedgeshift
