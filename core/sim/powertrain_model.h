#pragma once
// Engine + torque converter + lever-analogy gearbox + compliant shaft + vehicle, with one
// actuator (dual-wedge or hydraulic) per actuated clutch, stick/slip of the actuated clutches
// and an optional clutch-to-clutch shift sequencer (MODEL.md §2–6, paper §4 and Appendix).
//
// State: ω_e | q (gearbox free speeds, 1 or 2) | φ = θ_out − θ_v | ω_v | each actuator's
// dynamic states (dual wedge θ_wb, θ̇_wb; piston p, s) | each actuator's controller states
// (dual wedge: the position-tracking integral ξ) | the jerk filter's a_f, j
// (core/shift/jerk_filter.h) | quadratures: each actuator's energy integrals (dual wedge:
// WedgeEnergy), then each actuated clutch's friction work, then ∫ j² dt. The
// actuators are reached through one interface, core/sim/clutch_actuator.h: no branch per kind.
//
//   J_e ω̇_e = T_e(ω_e, α_th) − T_p                                              (A.1)
//   M q̇ = r_inᵀ T_t − r_outᵀ T_v − Σ_k s_kᵀ T_c,k,  M = Gᵀ J G + J_t r_inᵀ r_in + J_out r_outᵀ r_out
//   φ̇ = ω_out − ω_v,   J_v ω̇_v = T_v − T_L(ω_v),   T_v = k_v φ + c_v (ω_out − ω_v)   (A.29–A.31)
// The torque maps are the transposes of the speed maps (virtual work, MODEL.md §5).
//
// Actuated clutches with the stick_slip law (core/clutch/friction.h) slip with μ(0±) = ±μ_s
// in the phase's direction d, or are held (stuck): then T_c is the constraint reaction
// λ = s M⁻¹ Q / (s M⁻¹ sᵀ) that keeps s q̇ = 0, and the wedge interface carries it as
// MODEL.md §3 says. A slipping clutch sticks when its slip reaches zero (root d·slip) with a
// reaction within its static capacity μ_s N R_cp F_n (the speeds are projected onto zero slip,
// momentum conserved), else its slip reverses (d flips); a held clutch breaks away when |λ|
// reaches the capacity, in the direction d = sign λ, so T_c is continuous there. The hybrid
// model of MODEL.md §3, so a locked gear is exactly locked. With the smooth law (the paper's)
// a clutch never sticks: the held list fixes its initial zero slip only, and the lock time is
// where its slip first falls below lock_slip.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/common/eigen.h"
#include "core/powertrain/gearbox.h"
#include "core/shift/shift_sequencer.h"
#include "core/shift/shift_timeline.h"
#include "core/sim/autodiff_system.h"
#include "core/sim/model.h"
#include "core/sim/clutch_actuators.h"
#include "core/sim/scenario.h"
#include "core/sim/sensitivity_system.h"
#include "core/sim/signal_row.h"
#include "core/sim/sim_result.h"

namespace wedgeshift {

class PowertrainModel final : public SensitivityModel<PowertrainModel> {
 public:
  // Throws InputError for an inconsistent config (unknown clutch, actuator on a rigidly
  // locked clutch, two actuators on one clutch, an over/under-constrained locked set, a shift
  // whose clutches have no actuator).
  explicit PowertrainModel(const PowertrainConfig& config);
  // The same with further actuators of any kind (after the config's own, in this order): an
  // actuator kind that is not in the config format yet plugs in through ClutchActuator alone.
  PowertrainModel(const PowertrainConfig& config, std::vector<NamedActuator> extra);
  // It points into `config` and into itself (units -> profiles, sequencer -> calibration):
  // build a new model instead of copying one.
  PowertrainModel(const PowertrainModel&) = delete;
  PowertrainModel& operator=(const PowertrainModel&) = delete;

  int size() const override { return n_; }
  int num_quadratures() const override { return n_ - first_energy_; }
  template <typename T>
  void Eval(double t, const T* x, T* xdot) const;

  void StateScales(double* scale) const override;
  int num_roots() const override { return n_roots_; }
  // With a shift, the last kMonitorRoots roots mark the extrema the shift metrics read
  // (issue 20 §4, MODEL.md §4: "peaks located exactly (a root of the derivative)"), from the
  // command on: Ṫ_v, whose roots are the output torque's dip and overshoot, and, in the last
  // phase, Ḟ_n of the on-coming clutch (the end phase's peak and its time).
  static constexpr int kMonitorRoots = kShiftMonitorRoots;
  int first_monitor_root() const override { return shift_active_ ? root_monitor_ : n_roots_; }
  void Roots(double t, const double* x, double* g) override;
  bool OnRoots(double t, double* x, const int* dirs) override;
  void OnBreakpoint(double t, const double* x) override;
  bool InputsContinuousInTime() const override { return true; }  // piecewise-linear Profiles

  // Sensitivities (issue 7): the same Eval, roots, reset maps and signals on SensAD scalars.
  void RhsAD(double t, const SensAD* x, SensAD* xdot) override { Eval<SensAD>(t, x, xdot); }
  void RootsAD(double t, const SensAD* x, SensAD* g) override { RootsT<SensAD>(t, x, g); }
  void OnRootsAD(double t, SensAD* x, const int* dirs) override { OnRootsT<SensAD>(t, x, dirs); }
  std::vector<SensAD> BreakpointsAD() const override;
  std::vector<SensAD> InitialStateAD() const override;
  void SetEventTimeGradient(const std::vector<double>& dtau) override { event_dtau_ = dtau; }
  // Signals() on any scalar (same code path: with T = double exactly Signals()), into
  // *values with *xdot as scratch: a caller that asks for many rows (the gradient's sample
  // rows, on SensAD 272 bytes a scalar) keeps both buffers' capacity.
  template <typename T>
  void SignalsT(double t, const T* x, std::vector<T>* values, std::vector<T>* xdot) const;
  // The final metrics that are one state each (friction work, electrical energy per clutch).
  std::vector<std::pair<std::string, int>> FinalStateMetrics() const override;
  // d/dp of the timeline's times (one entry per seeded parameter, empty when the run had no
  // sensitivities or the event did not happen): lock, release, and each phase start.
  const std::vector<double>& lock_time_gradient() const { return lock_grad_; }
  const std::vector<double>& release_time_gradient() const { return release_grad_; }
  const std::vector<std::vector<double>>& phase_start_gradients() const { return start_grad_; }

  // Model (core/sim/model.h); ode(), sensitivity_system() and Signals() from SensitivityModel.
  // The shift command must fall within (0, t_end).
  void CheckRun(double t_end) const override;
  std::vector<double> InitialState() override;
  std::vector<double> Breakpoints() const override;
  std::vector<std::string> SignalNames() const override;
  std::vector<Metric> FinalMetrics(const double* x) const override;
  const std::vector<ModelEvent>& events() const override { return events_; }
  // The shift metrics (core/shift/shift_metrics.h) of a config with a shift, from the rows
  // of command .. command + time_limit + after_lock (core/sim/powertrain_shift_metrics.cc).
  MetricWindow metric_window() const override;
  void AppendWindowMetrics(const Trajectory& window, double t_end, std::vector<Metric>* metrics,
                           std::string* error) const override;
  std::vector<std::string> WindowMetricColumns() const override;
  std::vector<shift_metrics_t::MetricT<SensAD>> WindowMetricsAD(
      const std::vector<std::string>& columns, const std::vector<std::vector<SensAD>>& series,
      const std::vector<const double*>& params, double t_end) const override;
  std::vector<std::string> DefaultGradientMetrics() const override;
  // A run may be saved at the shift command's root, before its switch (Model): nothing of the
  // shift's phases (their durations, profiles, conditions) acts before it.
  bool IsSnapshotRoot(double t, const int* dirs) const override;
  std::shared_ptr<const ModelRunState> SaveRunState() const override;
  void RestoreRunState(const ModelRunState& state) override;
  const GearboxKinematics& kinematics() const { return kin_; }
  ShiftTimeline timeline() const;

 private:
  // One actuated clutch: its actuator (any kind, core/sim/clutch_actuator.h) and the clutch's
  // stick/slip state, which the model owns.
  struct Actuated {
    int clutch = 0;    // gearbox clutch index
    std::unique_ptr<ClutchActuator> unit;
    int work = 0;      // state index of the friction work ∫ T_c slip dt
    int controller = 0;  // its first controller state
    bool held = false;
    // Slip direction d = ±1 of the current slip phase (stick_slip law: μ(0±) = ±μ_s with the
    // sign of the phase; set at the start, at break-away from the reaction's sign, and
    // flipped when the slip passes zero without sticking).
    int dir = 1;
    double a = 1.0;    // s M⁻¹ sᵀ
  };
  // Quantities of one evaluation that roots, events and signals need.
  template <typename T>
  struct AuxT {
    std::vector<T> T_c;   // per actuated clutch, N·m (λ when held)
    std::vector<T> F_n;   // per actuated clutch
    std::vector<T> slip;  // per actuated clutch, rad/s
  };
  using Aux = AuxT<double>;

  // The RHS; it can also fill `aux` and append the signal row (same code path, so plotted
  // signals and integrated dynamics can never disagree).
  struct EvalMemo;
  template <typename T>
  void EvalImpl(double t, const T* x, T* xdot, AuxT<T>* aux, SignalRow<T>* signals,
                EvalMemo* memo = nullptr) const;
  // The phase time t − t_start of the commanding phase; with SensAD its start carries dτ/dp.
  template <typename T>
  ParScalar<T> PhaseTimeT(double t) const;
  // What actuator k's command depends on at t: its role in the shift, the commanding phase
  // and the phase time. zero: 0 in the evaluation's derivative layout.
  template <typename T>
  ActuatorCommandContext<T> CommandContext(int k, double t, const T& zero) const;
  int Role(int actuated) const;  // +1 on-coming, −1 off-going, 0 neither
  template <typename T>
  T Capacity(int k, const T& F_n) const;
  template <typename T>
  void RootsT(double t, const T* x, T* g);
  template <typename T>
  bool OnRootsT(double t, T* x, const int* dirs);
  // The monitor roots (kMonitorRoots) at (t, x) with ẋ and the on-coming F_n there.
  template <typename T>
  void MonitorRootsT(double t, const T* x, const T* xdot, const T& F_n_on, T* g) const;
  // Ṫ_v = k_v (ω_out − ω_v) + c_v (ω̇_out − ω̇_v) (A.29–A.31), from ẋ.
  template <typename T>
  T OutputTorqueRate(const T* xdot) const;
  template <typename T>
  bool TryLock(int k, double t, T* x);
  void OnRestart(double t, const double* x);
  // With a seeded inertia (members' J, J_t, J_out) in the active sensitivity scope: M(p)⁻¹ on
  // SensAD in Mi (d × d), true. Else false (the precomputed Minv_ holds).
  bool ReducedInertiaInverse(SensAD Mi[2][2]) const;
  int HeldCount() const;

  const PowertrainConfig& c_;
  // The maps' pchip knot slopes (issue 24), from the config's tables at construction and again
  // at every run's start (InitialState), so a table changed in the config between runs holds.
  std::vector<std::vector<double>> engine_slopes_;
  ConverterSlopes converter_slopes_;
  void RefreshMapSlopes();
  GearboxKinematics kin_;
  int d_ = 1;
  Eigen::MatrixXd Minv_;        // d × d
  Eigen::RowVectorXd r_in_, r_out_;
  Eigen::MatrixXd S_;           // clutch slip map
  std::vector<Actuated> act_;
  ShiftSequencer seq_;
  int on_ = -1, off_ = -1;      // actuated indices of the shift's clutches
  double lock_time_ = -1.0, release_time_ = -1.0;
  int zero_slip0_ = -1;         // actuated clutch whose zero slip fixed the initial speeds
  int n_ = 0, n_roots_ = 0, root_act_ = 0, root_shift_ = 0, root_monitor_ = 0;
  int first_energy_ = 0;        // energies and friction work from here on (quadratures)
  int ijerk_ = 0;               // jerk filter states a_f, j (core/shift/jerk_filter.h)
  int ijerk2_ = 0;              // quadrature ∫ j² dt
  static constexpr int kOmegaE = 0;
  int iq_ = 1, itwist_ = 0, iv_ = 0;
  std::vector<ModelEvent> events_;
  // Sensitivity runs: dτ/dp of the event being handled (SetEventTimeGradient), and what the
  // timeline keeps of it.
  std::vector<double> event_dtau_;
  std::vector<double> lock_grad_, release_grad_;
  std::vector<std::vector<double>> start_grad_;  // per phase start (phases + 1 entries)
  // Scratch of Roots() (called every step): no allocation per call. Per instance, so models
  // on different threads share nothing.
  std::vector<double> scratch_xdot_;
  mutable std::vector<double> scratch_x2_, scratch_xdot2_;  // the Ḟ_n monitor's x + h f
  // The lean right-hand side (issue 24). What the last plain evaluation (Eval<double>, or the
  // one Roots() ran) found at (t, x): CVODE evaluates its root functions at t_n with the very
  // y_n at which the quadratures have just evaluated the RHS, so a held clutch's reaction λ,
  // F_n and every actuator's command are taken from there instead of running the model again.
  // Keyed on t and the bits of the non-quadrature states (the RHS reads no quadrature);
  // dropped at every mode switch (OnRootsT, OnRestart, InitialState), the only changes of
  // what EvalImpl computes at a given (t, x, p) within a run. Per instance, as the scratch:
  // the const evaluations write it, so one model instance serves one thread at a time (as
  // every caller does: each run builds its own model).
  struct EvalMemo {
    bool valid = false;
    double t = 0.0;
    double x[kMaxStates];
    double T_c[kMaxStates], F_n[kMaxStates], slip[kMaxStates], cmd[kMaxStates];
    double xdot[kMaxStates];  // f(t, x) (the monitor roots read it)
  };
  mutable EvalMemo memo_;
  bool MemoHit(double t, const double* x) const;
  // Constants of the configuration the per-call code would otherwise test as strings
  // (issue 24: no string work per call), fixed at construction as the rest of the structure.
  bool shift_active_ = false;   // seq_.active(): shift.kind != none
  bool current_control_ = false;  // shift.control == current
  // Per phase: its end is a condition (end_when), not only its duration.
  enum class PhaseEnd { kDuration, kOffgoingTorqueZero, kOncomingSlipBelow };
  std::vector<PhaseEnd> phase_end_;
  PhaseEnd CurrentPhaseEnd() const;
  struct RunState;  // SaveRunState's: every member above that a run changes (the .cc)
};

}  // namespace wedgeshift
