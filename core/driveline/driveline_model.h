#pragma once
// The generic driveline as an ODE with modes (issue 25), for the one CVODE adapter
// (core/sim/cvode_integrator.h).
//
// State: every member's angle φ and speed ω (all n of them, whatever the DOF), the
// actuators' dynamic and controller states, with a shift the jerk filter's a_f and j, then the
// quadratures: each clutch's friction work, the work of the external torques, the shafts'
// damping loss, the components' powers, with a shift ∫ j² dt, the actuators' energies. Within a mode the speeds stay on the constraints of the stuck set because
// ω̇ = P τ lies in null(A) (core/driveline/driveline_kinematics.h); at every mode switch they
// are projected back on them (ω ← P M ω: momentum kept, the few ulps of slip a located lock
// leaves are removed, their kinetic energy counted in lock_loss_J).
//
// Clutch modes as MSL's PartialFriction numbers them: −1 backward slip, 0 stuck, +1 forward
// slip, 2 free (F_n ≤ 0). Slip = ω_a − ω_b. Events (CVODE roots, four per clutch):
//   slipping: dir · slip + δ falls to 0 → try to lock (δ = 1e-10 max|ω|; a rise is no lock);
//   stuck:    T − cap or T + cap crosses 0 (cap = static μ · cgeo · F_n) → break away;
//   any:      F_n crosses 0             → free / engaged;
// plus a stop at every breakpoint of the inputs (table knots, steps, a sine's start).
// At an event (and at t = 0) the modes are resolved together: every clutch that is stuck, or
// whose slip has just reached 0, or that engages at zero slip, is a lock candidate; the
// reactions of the whole candidate set are computed (least norm, DrivelineKinematics) and
// while some candidate's |T| exceeds its capacity the one with the largest |T| / cap (one
// whose break-away root fired comes first) is released into the slip direction sign(T), and
// the rest re-solved. Several locks and break-aways may so happen at the same instant. A
// released clutch starts to slip at μ(0) cgeo F_n (MSL: tau0; below the capacity peak · tau0).
// A locked clutch (DrivelineConfig::locked) is a candidate that is never released and has no
// roots. The sources and loads (engines, converters, vehicles: driveline_sources.h) add their
// torques to τ through the powertrain's own functions; their inertias and the vehicles'
// shafts are folded into the model's copy of the config (WithComponentElements).
// With driveline.shift.calibration the powertrain's ShiftSequencer (core/shift/
// shift_sequencer.h) commands the shift's two actuators as in PowertrainModel: their roles in
// the ActuatorCommandContext, its three roots (phase timer, end condition, command kinks)
// after the actuators', OnShiftCommand at the command (the slope rule of paper §4.1, a
// bumpless tracking start), the phases' starts in the timeline.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/driveline/driveline_kinematics.h"
#include "core/driveline/driveline_spec.h"
#include "core/shift/shift_sequencer.h"
#include "core/shift/shift_timeline.h"
#include "core/sim/autodiff_system.h"
#include "core/sim/clutch_actuator.h"
#include "core/sim/model.h"
#include "core/sim/model_event.h"
#include "core/sim/sim_result.h"

namespace wedgeshift {

class DrivelineModel final : public AutoDiffOdeSystem<DrivelineModel>, public Model {
 public:
  static constexpr int kBackward = -1, kStuck = 0, kForward = 1, kFree = 2;

  // Validates the config (throws InputError naming `where`'s keys) and keeps its copy with
  // the components' elements (DrivelineConfig::WithComponentElements).
  explicit DrivelineModel(const DrivelineConfig& config, const std::string& where = "driveline");
  DrivelineModel(const DrivelineModel&) = delete;  // the kinematics cache is per model
  DrivelineModel& operator=(const DrivelineModel&) = delete;

  int size() const override { return q0() + num_quadratures(); }
  int num_quadratures() const override { return nc_ + 2 + num_components() + njq_ + nes_; }
  template <typename T>
  void Eval(double t, const T* x, T* xdot) const;

  void StateScales(double* scale) const override;
  // Four per clutch, the actuators' own, then the shift sequencer's (kShiftRoots) and its
  // monitors (kShiftMonitorRoots, as the powertrain's: the extrema of the output torque and of
  // the end phase's F_n) when driveline.shift has a calibration.
  int num_roots() const override {
    return root_shift_ + (sequenced_ ? kShiftRoots + kShiftMonitorRoots : 0);
  }
  int first_monitor_root() const override {
    return sequenced_ ? root_shift_ + kShiftRoots : num_roots();
  }
  void Roots(double t, const double* x, double* g) override;
  bool OnRoots(double t, double* x, const int* dirs) override;
  // At a breakpoint the state may not change (OdeSystem): modes are resolved without the
  // projection (a clutch that engages there at exactly zero slip locks as it is).
  void OnBreakpoint(double t, const double* x) override;

  // InitialState: x(0) with the initial modes resolved (the speeds projected on the initial
  // stuck set).
  // Model (core/sim/model.h); no parametric sensitivities.
  OdeSystem& ode() override { return *this; }
  std::vector<double> InitialState() override;
  std::vector<double> Breakpoints() const override;
  std::vector<std::string> SignalNames() const override;
  std::vector<double> Signals(double t, const double* x) const override;
  using Model::Signals;
  // Energies and the balance: work of the external torques = ΔKE + Δ(spring energy) +
  // friction work + damping loss + lock loss.
  std::vector<Metric> FinalMetrics(const double* x) const override;
  const std::vector<ModelEvent>& events() const override { return events_; }
  // The shift metrics (DrivelineConfig::shift, core/driveline/driveline_shift.h) over the
  // window [command, command + time_limit + after_lock]; no sensitivities, so no AD form.
  void CheckRun(double t_end) const override;
  MetricWindow metric_window() const override;
  void AppendWindowMetrics(const Trajectory& window, double t_end, std::vector<Metric>* metrics,
                           std::string* error) const override;

  // For tests and signals.
  const std::vector<int>& modes() const { return mode_; }
  int dof() const { return Kin().dof(); }
  // Friction-sign torque of every clutch at (t, x) in the current modes: the reaction while
  // stuck, the friction torque while slipping, 0 while free (N·m).
  std::vector<double> ClutchTorques(double t, const double* x) const;
  double KineticEnergy(const double* x) const;
  double SpringEnergy(const double* x) const;
  double LockLoss() const { return lock_loss_; }
  // What the shift did: the clutch events (DrivelineShiftTimeline) and, with a calibration,
  // the sequencer's phase starts and the on-coming actuator's slope.
  ShiftTimeline timeline() const;

  static constexpr int kPhi = 0;
  int omega_index() const { return n_; }
  // The actuators' states follow the members' (their dynamic states, then their controller
  // states); then the quadratures, the actuators' energy integrals last.
  int actuator_state_index() const { return 2 * n_; }
  // With a shift (driveline.shift), the jerk filter of the shift's vehicle (core/shift/
  // jerk_filter.h, MODEL.md §4, as the powertrain's): its states a_f, j after the
  // controllers' and its ∫ j² dt after the components' quadratures; −1 without.
  int jerk_index() const { return nj_ > 0 ? 2 * n_ + nas_ + ncs_ : -1; }
  int jerk_sq_index() const { return njq_ > 0 ? q0() + nc_ + 2 + num_components() : -1; }
  int q0() const { return 2 * n_ + nas_ + ncs_ + nj_; }
  int friction_work_index(int k) const { return q0() + k; }
  int external_work_index() const { return q0() + nc_; }
  int damping_loss_index() const { return q0() + nc_ + 1; }
  // One quadrature per source/load component (driveline_sources.h), in the order engines,
  // converters, vehicles: the engine's work ∫T_e ω dt, the converter's loss
  // ∫(T_p ω_p − T_t ω_t) dt, the road load's work ∫−T_L ω_v dt.
  int component_index(int j) const { return q0() + nc_ + 2 + j; }
  int num_components() const { return ne_ + ncv_ + nv_; }

 private:
  struct MemberRef {
    int a, b;  // b = −1: ground
  };
  const DrivelineKinematics& Kin() const;
  const DrivelineKinematics& KinFor(std::uint64_t mask) const;
  std::uint64_t StuckMask() const;
  // τ of every member (n) in the current modes; T of every clutch (nc; 0 when stuck or free).
  // Powers of the components (component_index order) when `power` is not null; the
  // actuators' state derivatives into xdot when it is not null.
  template <typename T>
  void Torques(double t, const T* x, T* tau, T* clutch_T, T* power = nullptr,
               T* xdot = nullptr) const;
  // Every actuator's F_n at (t, x) (writing its state derivatives into xdot, size()).
  template <typename T>
  void ActuatorForces(double t, const T* x, T* F_n, T* xdot) const;
  // What actuator a's command depends on at t: its role in the sequenced shift (+1
  // on-coming, −1 off-going, 0 its slot's profile), the commanding phase and the phase time.
  template <typename T>
  ActuatorCommandContext<T> Context(int a, double t, const T* x) const;
  int Role(int a) const;
  // The sequencer's step at an event: its timer or end condition fired (ShiftSequencer::
  // Advance, the actuators' OnShiftCommand at the command). True if x changed.
  bool AdvanceShift(double t, double* x, bool condition);
  double Command(int a, double t, const double* x) const;
  // F_n of clutch k: its signal, or its actuator's force at x.
  double Fn(int k, double t, const double* x) const;
  double Capacity(int k, double t, const double* x) const;
  double Slip(int k, const double* x) const;
  // Mode resolution at an event (see the header comment); projects the speeds when
  // x_out is not null. Returns true if x_out was changed.
  bool Resolve(double t, const double* x, double* x_out, const std::vector<bool>& slip_zero,
               const std::vector<bool>& break_away);
  // Every actuator's OnRestart at a restart time t (an event, a breakpoint, the start).
  void RestartActuators(double t, const double* x);

  const DrivelineConfig config_;  // with the components' elements
  int n_ = 0, nc_ = 0, ne_ = 0, ncv_ = 0, nv_ = 0;
  std::vector<MemberRef> clutch_ref_, shaft_ref_, converter_ref_;
  std::vector<int> engine_member_, vehicle_member_;
  std::vector<int> torque_member_;
  std::vector<bool> locked_;  // per clutch: DrivelineConfig::locked
  // The clutches' actuators (core/sim/clutch_actuator.h), config order; per clutch its index
  // or −1; each actuator's first root.
  std::vector<std::unique_ptr<ClutchActuator>> act_;
  std::vector<int> act_of_, act_root_;
  std::vector<int> act_ctl_;  // each actuator's first controller state
  int nas_ = 0, ncs_ = 0, nes_ = 0, nar_ = 0;
  int nj_ = 0, njq_ = 0;   // the jerk filter's states (2) and quadrature (1), with a shift
  int jerk_vehicle_ = -1;  // the shift's vehicle (index into the vehicles)
  std::vector<int> mode_;
  mutable std::map<std::uint64_t, DrivelineKinematics> kin_;
  std::vector<double> monitor_xdot_, monitor_x2_;  // Roots' scratch (the monitors)
  std::vector<ModelEvent> events_;
  double lock_loss_ = 0.0;
  std::vector<double> x0_;
  // The shift sequencer (driveline.shift.calibration), as the powertrain's (core/sim/
  // powertrain_model.h): it points into config_ (a member: the model is not copied).
  ShiftSequencer seq_;
  bool sequenced_ = false, current_control_ = false;
  int root_shift_ = 0;                      // its first root
  int on_clutch_ = -1, off_clutch_ = -1;    // clutch indices of the shift
  int on_act_ = -1, off_act_ = -1;          // their actuators
  enum class PhaseEnd { kDuration, kOffgoingTorqueZero, kOncomingSlipBelow };
  std::vector<PhaseEnd> phase_end_;         // per phase: its end condition
};

}  // namespace wedgeshift
