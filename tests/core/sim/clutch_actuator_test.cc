// The ClutchActuator interface (core/sim/clutch_actuator.h) is complete: an actuator kind the
// code base has never seen, written in this file alone, plugs into the powertrain model and
// runs with its dynamics, roots, events, signals, Jacobian and forward sensitivities, all
// checked against closed forms. The kind: a first-order force actuator,
//   τ Ḟ = F_cmd − F,  F(0) = F_0,  F_n = F,
// so F(t) = F_cmd + (F_0 − F_cmd) e^{−t/τ}, ∂F/∂τ = (F_0 − F_cmd) (t/τ²) e^{−t/τ}, and it
// reports the event "half force" when F crosses (F_0 + F_cmd)/2, at t_h = τ ln 2 (dt_h/dτ = ln 2).
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/clutch/friction.h"
#include "core/common/parameter_seed.h"
#include "core/sim/clutch_actuator.h"
#include "core/sim/cvode_integrator.h"
#include "core/sim/powertrain_model.h"
#include "core/sim/sensitivity_integrator.h"
#include "tests/core/test_support/six_t40.h"

namespace wedgeshift {
namespace {

class FirstOrderForceActuator final : public ClutchActuator {
 public:
  FirstOrderForceActuator(std::string clutch, double tau, double F_cmd, double F0)
      : clutch_(std::move(clutch)), tau_(tau), F_cmd_(F_cmd), F0_(F0) {}

  const std::string& clutch_name() const override { return clutch_; }
  const ClutchParams& clutch_params() const override { return params_; }
  int num_states() const override { return 1; }
  void Place(const ActuatorStates& at) override { state_ = at.state; }
  void StateScales(double* s) const override { s[state_] = 1000.0; }
  void InitialState(double* x) override { x[state_] = F0_; }
  void InitialStateAD(SensAD* x) const override { x[state_] = Par<SensAD>(F0_); }
  void AppendBreakpoints(std::vector<double>*) const override {}
  void AppendBreakpointsAD(std::vector<SensAD>*) const override {}
  int num_roots() const override { return 1; }
  void AppendFinalMetrics(const double* x, int work, std::vector<Metric>* m) const override {
    m->push_back({"clutch." + clutch_ + ".friction_work_J", x[work]});
    m->push_back({"clutch." + clutch_ + ".force_N", x[state_]});
  }
  void AppendFinalStateMetrics(int work,
                               std::vector<std::pair<std::string, int>>* m) const override {
    m->push_back({"clutch." + clutch_ + ".friction_work_J", work});
  }
  int state() const { return state_; }
  const double& tau() const { return tau_; }
  double half() const { return 0.5 * (F0_ + F_cmd_); }

  WEDGESHIFT_CLUTCH_ACTUATOR_OVERRIDES

 private:
  template <typename T>
  T CommandT(const ActuatorCommandContext<T>& c, const T*, T*) const {
    return c.zero + F_cmd_;
  }
  template <typename T>
  T DynamicsT(const T* x, const T& F_cmd, const T&, const T*, T* xdot) const {
    xdot[state_] = (F_cmd - x[state_]) / Par<T>(tau_);
    return x[state_];
  }
  template <typename T>
  void AddSignalsT(SignalRow<T>* r, const T* x, const ActuatorPoint<T>& pt) const {
    r->Add(clutch_, "_F_n_N", x[state_]);
    r->Add(clutch_, "_clutch_torque_Nm", pt.T_c);
    r->Add(clutch_, "_friction_work_J", x[pt.work]);
    r->Add(clutch_, "_held", T(pt.held ? 1.0 : 0.0));
  }
  template <typename T>
  void RootsT(const T* x, const T& /*command*/, T* g) const {
    g[0] = x[state_] - half();
  }
  template <typename T>
  bool OnRootsT(double t, T* x, const T& /*command*/, const int* dirs,
                std::vector<ModelEvent>* log) {
    if (dirs[0] != 0 && log) log->push_back({t, clutch_, "half force", ValueOf(x[state_])});
    return false;
  }
  template <typename T>
  bool OnShiftCommandT(const ActuatorCommandContext<T>&, T*, double) {
    return false;
  }

  std::string clutch_;
  ClutchParams params_;
  double tau_, F_cmd_, F0_;
  int state_ = 0;
};
WEDGESHIFT_CLUTCH_ACTUATOR_FORWARDS(FirstOrderForceActuator)

constexpr double kTau = 0.05, kFcmd = 3000.0, kF0 = 200.0;

// Engine, converter and gearbox with C1234 locked (2 DOF) and the new actuator on CB26.
PowertrainConfig Config() {
  PowertrainConfig c;
  c.engine.J_e = 0.137;
  c.engine.speed = {0.0, 200.0, 400.0, 700.0};
  c.engine.throttle = {0.0, 1.0};
  c.engine.torque = {{10.0, -15.0, -25.0, -40.0}, {120.0, 220.0, 240.0, 150.0}};
  c.converter.J_t = 0.06;
  c.converter.lambda = {0.0, 0.5, 0.9};
  c.converter.K_factor = {15.0, 16.0, 25.0};
  c.converter.torque_ratio = {2.0, 1.5, 1.0};
  c.gearbox = test_support::SixT40();
  c.J_out = 0.05;
  c.locked = {"C1234"};
  c.throttle = Profile::Constant(0.3);
  c.engine_speed0 = 260.0;
  c.vehicle_speed0 = 20.0 / 3.6;
  c.input_speed0 = 170.0;
  return c;
}

struct Built {
  PowertrainConfig config = Config();
  FirstOrderForceActuator* unit = nullptr;
  std::unique_ptr<PowertrainModel> model;
  Built() {
    auto a = std::make_unique<FirstOrderForceActuator>("CB26", kTau, kFcmd, kF0);
    unit = a.get();
    std::vector<NamedActuator> extra;
    extra.push_back({"first_order[0]", std::move(a)});
    model = std::make_unique<PowertrainModel>(config, std::move(extra));
  }
};

int Column(const PowertrainModel& m, const std::string& name) {
  const std::vector<std::string> names = m.SignalNames();
  const auto it = std::find(names.begin(), names.end(), name);
  EXPECT_NE(it, names.end()) << name;
  return static_cast<int>(it - names.begin());
}

SolverOptions Tight() {
  SolverOptions o;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  return o;
}

TEST(ClutchActuatorInterface, NewKindRunsInThePowertrainAgainstItsClosedForm) {
  Built b;
  PowertrainModel& m = *b.model;
  const int iF = Column(m, "CB26_F_n_N"), iT = Column(m, "CB26_clutch_torque_Nm");
  const int iS = Column(m, "CB26_slip_rpm"), iH = Column(m, "CB26_held");
  std::vector<double> x = m.InitialState();
  EXPECT_EQ(x[b.unit->state()], kF0);
  int slipping = 0, held = 0;
  Integrate(m, 0.0, 0.3, x, Tight(), 0.01, m.Breakpoints(), [&](double t, const double* xs) {
    const std::vector<double> row = m.Signals(t, xs);
    const double F = kFcmd + (kF0 - kFcmd) * std::exp(-t / kTau);
    EXPECT_NEAR(row[iF], F, 1e-6 * kFcmd) << "t = " << t;
    const ClutchParams& cl = b.unit->clutch_params();
    if (row[iH] == 0.0) {
      // Slipping: the model turns the actuator's F_n into the clutch torque of eq 20.
      const double T_c = ClutchTorque(cl, row[iS] * kRpm, row[iF], row[iS] >= 0.0 ? 1 : -1);
      EXPECT_NEAR(row[iT], T_c, 1e-9 * std::abs(T_c) + 1e-9) << "t = " << t;
      ++slipping;
    } else {
      // Held (the model's stick/slip on the new kind's F_n): no slip, and the reaction λ
      // within the static capacity μ_s N R_cp F_n.
      EXPECT_NEAR(row[iS], 0.0, 1e-6) << "t = " << t;
      EXPECT_LE(std::abs(row[iT]), cl.mu_s * cl.N * cl.R_cp * row[iF]) << "t = " << t;
      ++held;
    }
  });
  EXPECT_GE(slipping, 1);  // at t = 0
  EXPECT_GE(held, 25);     // F_n grows to 3 kN: CB26 sticks within 10 ms and stays held
  EXPECT_TRUE(std::any_of(m.events().begin(), m.events().end(), [](const ModelEvent& e) {
    return e.actuator == "CB26" && e.what == "sticks";
  }));
  // Its root located the half-force crossing, and the model logged its event.
  const auto& ev = m.events();
  const auto it = std::find_if(ev.begin(), ev.end(),
                               [](const ModelEvent& e) { return e.what == "half force"; });
  ASSERT_NE(it, ev.end());
  EXPECT_NEAR(it->time_s, kTau * std::log(2.0), 1e-7);
  EXPECT_EQ(it->actuator, "CB26");
  // Its final metrics are in the model's.
  bool found = false;
  for (const Metric& mt : m.FinalMetrics(x.data()))
    if (mt.key == "clutch.CB26.force_N") found = std::abs(mt.value - x[b.unit->state()]) < 1e-12;
  EXPECT_TRUE(found);
}

TEST(ClutchActuatorInterface, NewKindHasTheModelsJacobian) {
  Built b;
  PowertrainModel& m = *b.model;
  std::vector<double> x = m.InitialState();
  const int n = m.size() - m.num_quadratures();
  std::vector<double> J(n * n), f0(m.size()), f1(m.size());
  m.Jacobian(0.1, x.data(), J.data());
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    std::vector<double> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    m.Rhs(0.1, xp.data(), f1.data());
    m.Rhs(0.1, xm.data(), f0.data());
    for (int i = 0; i < n; ++i) {
      const double fd = (f1[i] - f0[i]) / (2 * h);
      EXPECT_NEAR(J[i + j * n], fd, 1e-5 * std::max(1.0, std::abs(fd))) << i << "," << j;
    }
  }
  // The actuator's own entry: ∂Ḟ/∂F = −1/τ.
  const int s = b.unit->state();
  EXPECT_DOUBLE_EQ(J[s + s * n], -1.0 / kTau);
}

TEST(ClutchActuatorInterface, NewKindCarriesForwardSensitivitiesAndEventTimeGradients) {
  Built b;
  PowertrainModel& m = *b.model;
  std::vector<double> x = m.InitialState(), S;
  std::vector<char> read(1, 0);
  std::vector<double> dth;  // d t_half / dτ
  const double t_end = 0.2;
  IntegrateSensitivities(
      m, {&b.unit->tau()}, {kTau}, 0.0, t_end, x, S, Tight(), 0.05,
      [](double, const double*, const std::function<const double*()>&) {},
      [&](double, const int* dirs, const std::vector<double>& dtau, const double*, const double*) {
        const int r = 0;  // the actuator's root is the model's first (actuator roots first)
        if (dirs[r] != 0) dth = dtau;
      },
      &read);
  EXPECT_EQ(read[0], 1) << "τ was never read through Par";
  const double dF = (kF0 - kFcmd) * (t_end / (kTau * kTau)) * std::exp(-t_end / kTau);
  EXPECT_NEAR(S[b.unit->state()], dF, 1e-5 * std::abs(dF));
  ASSERT_EQ(dth.size(), 1u);
  EXPECT_NEAR(dth[0], std::log(2.0), 1e-5);
}

}  // namespace
}  // namespace wedgeshift
