#pragma once
// One actuator on one clutch of the powertrain: the interface every actuator kind implements
// (issue 7), as each Drake LeafSystem declares its own state, parameters, dynamics, witness
// functions and reset maps. The powertrain model owns the driveline (engine, converter,
// gearbox, shaft, vehicle), the clutches' stick/slip and the shift sequencer; it asks each
// actuator, through this interface only, for
//   - its states: where they sit in the model's state vector and their scales,
//   - its command: from its own profile, or from the commanding shift phase,
//   - its dynamics: the derivatives of its states and the normal force F_n on its clutch,
//   - its root functions and reset maps (mode switches: slope, contact, fill, stop),
//   - what it does at the shift command (the slope rule, a bumpless controller start),
//   - its signals, breakpoints and final metrics.
// So the model has no branch per actuator kind. A new kind is its physics (core/actuator/),
// its config slot (core/sim/scenario.h), one class implementing this interface and one line in
// MakeClutchActuators (core/sim/clutch_actuators.cc).
//
// Every evaluation exists on the three scalars the model runs on: double (the plain run), AD
// (the Jacobian, core/sim/autodiff_system.h) and SensAD (forward sensitivities: derivatives
// with respect to the seeded parameters, core/common/parameter_seed.h). Virtual functions
// cannot be templates, so the interface has one overload per scalar, and an implementation
// writes each once as a template and forwards the overloads to it (the macros at the end).
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/clutch/friction.h"
#include "core/common/autodiff.h"
#include "core/common/parameter_seed.h"
#include "core/shift/shift_calibration.h"
#include "core/sim/model_event.h"
#include "core/sim/signal_row.h"
#include "core/sim/sim_result.h"

namespace wedgeshift {

// What an actuator's command depends on beyond its own states, at time t.
template <typename T>
struct ActuatorCommandContext {
  double t = 0.0;
  T zero{};                                // 0 carrying the evaluation's derivative layout
  int role = 0;                            // +1 on-coming, −1 off-going, 0: the slot's profile
  const ShiftPhase* phase = nullptr;       // the commanding phase when role != 0
  const ShiftCalibration* shift = nullptr; // the shift's calibration (limits, control, gains)
  bool current_control = false;            // shift->control == "current", tested once per run
  ParScalar<T> tau{};                      // phase time t − t_start (SensAD: with dτ/dp)
};

// What the model computed for one actuator in one evaluation, for its signal row.
template <typename T>
struct ActuatorPoint {
  T command{};      // the actuator's command (A for a motor, Pa for a piston)
  T slip{};         // clutch slip in the gearbox frame, rad/s
  T F_n{};          // N
  T T_c{};          // N·m, friction torque, or the reaction λ while held
  bool held = false;
  int work = 0;     // state index of the clutch's friction work
};

// Where an actuator's states sit in the model's state vector. Three groups, so the model can
// keep all dynamic states first, then the controllers' states, then the quadratures (energy
// integrals), whatever the mix of actuators.
struct ActuatorStates {
  int state = 0;       // first dynamic state
  int controller = 0;  // first controller state (e.g. a tracking integral)
  int energy = 0;      // first energy integral (a quadrature)
};

// An actuator's run state outside x (ClutchActuator::SaveRunState), each kind its own.
struct ActuatorRunState {
  virtual ~ActuatorRunState() = default;
};

// The run state of an actuator kind: its fields in S, checked back to S on restore.
template <class S>
struct ActuatorRunStateOf : ActuatorRunState {
  explicit ActuatorRunStateOf(S s) : saved(std::move(s)) {}
  S saved;
  static const S& From(const ActuatorRunState& state, const std::string& clutch) {
    const auto* s = dynamic_cast<const ActuatorRunStateOf<S>*>(&state);
    if (!s) throw std::invalid_argument("actuator on " + clutch + ": a saved run state of another kind");
    return s->saved;
  }
};

class ClutchActuator {
 public:
  virtual ~ClutchActuator() = default;

  // The gearbox clutch it presses, and that clutch's friction data (eq 20–21).
  virtual const std::string& clutch_name() const = 0;
  virtual const ClutchParams& clutch_params() const = 0;

  // --- States ---------------------------------------------------------------------------
  virtual int num_states() const = 0;
  virtual int num_controller_states() const { return 0; }
  virtual int num_energy_states() const { return 0; }
  virtual void Place(const ActuatorStates& at) = 0;
  // Typical magnitudes of its states (error weights), written at their indices.
  virtual void StateScales(double* scale) const = 0;
  // x(t0) of its states (and its initial mode); the same with the seeded parameters' derivatives.
  virtual void InitialState(double* x) = 0;
  virtual void InitialStateAD(SensAD* x) const = 0;
  // Times where its own input profile has a corner; the same with their derivatives.
  virtual void AppendBreakpoints(std::vector<double>* b) const = 0;
  virtual void AppendBreakpointsAD(std::vector<SensAD>* b) const = 0;

  // --- Evaluation (one overload per scalar) ----------------------------------------------
  // The command at c.t; writes the controller states' derivatives at controller_dot.
  virtual double Command(const ActuatorCommandContext<double>& c, const double* x,
                         double* controller_dot) const = 0;
  virtual AD Command(const ActuatorCommandContext<AD>& c, const AD* x, AD* controller_dot) const = 0;
  virtual SensAD Command(const ActuatorCommandContext<SensAD>& c, const SensAD* x,
                         SensAD* controller_dot) const = 0;
  // Writes the derivatives of its dynamic and energy states and returns F_n. held_reaction:
  // the clutch's reaction λ while it is held (a dual wedge's interface with the stuck plate
  // then follows the hybrid of MODEL.md §3), nullptr while it slips.
  virtual double Dynamics(const double* x, const double& command, const double& slip,
                          const double* held_reaction, double* xdot) const = 0;
  virtual AD Dynamics(const AD* x, const AD& command, const AD& slip, const AD* held_reaction,
                      AD* xdot) const = 0;
  virtual SensAD Dynamics(const SensAD* x, const SensAD& command, const SensAD& slip,
                          const SensAD* held_reaction, SensAD* xdot) const = 0;
  // Its signals (unit-suffixed, prefixed with the clutch name).
  virtual void AddSignals(SignalRow<double>* row, const double* x,
                          const ActuatorPoint<double>& pt) const = 0;
  virtual void AddSignals(SignalRow<SensAD>* row, const SensAD* x,
                          const ActuatorPoint<SensAD>& pt) const = 0;

  // --- Events ----------------------------------------------------------------------------
  // Root functions and their crossings take the actuator's command at t (a held dual wedge's
  // block breaks away where its balance, which the motor current enters, reaches capacity).
  virtual int num_roots() const = 0;
  virtual void Roots(const double* x, const double& command, double* g) const = 0;
  virtual void Roots(const SensAD* x, const SensAD& command, SensAD* g) const = 0;
  // Applies the crossings of its roots (dirs: num_roots() entries); true if x changed. With
  // SensAD the new states carry R_x s + R_p (the mode follows the values only).
  virtual bool OnRoots(double t, double* x, const double& command, const int* dirs,
                       std::vector<ModelEvent>* log) = 0;
  virtual bool OnRoots(double t, SensAD* x, const SensAD& command, const int* dirs,
                       std::vector<ModelEvent>* log) = 0;
  // The model's stick/slip of its clutch changed (held: stuck from now on), at state x with
  // the command then. Modes only (values); a dual wedge starts its block's held interface.
  virtual void OnClutchHeld(bool /*held*/, const double* /*x*/, double /*command*/) {}
  // At the shift command, for an actuator with a role in the shift: c is the context of the
  // first command (phase time 0), slip the clutch's slip then. True if x changed.
  virtual bool OnShiftCommand(const ActuatorCommandContext<double>& c, double* x, double slip) = 0;
  virtual bool OnShiftCommand(const ActuatorCommandContext<SensAD>& c, SensAD* x, double slip) = 0;
  // At every (re)start of the integration, with the command's context just after it.
  virtual void OnRestart(const ActuatorCommandContext<double>& /*c*/, const double* /*x*/) {}

  // --- A run saved part-way (core/sim/simulate.h, RunSnapshot) --------------------------
  // Its modes and whatever its switches set (outside x), and putting them back into an
  // actuator of the same kind and slot just set up by InitialState (std::invalid_argument for
  // another kind). nullptr (the default): it cannot be saved, so neither can the run.
  virtual std::shared_ptr<const ActuatorRunState> SaveRunState() const { return nullptr; }
  virtual void RestoreRunState(const ActuatorRunState& /*state*/) {
    throw std::invalid_argument("actuator on " + clutch_name() + " saves no run state");
  }

  // --- Results ---------------------------------------------------------------------------
  // Final metrics ("clutch.<name>.…"); work: the state index of the clutch's friction work.
  virtual void AppendFinalMetrics(const double* x, int work, std::vector<Metric>* m) const = 0;
  // The final metrics that are one state each (their gradients are sensitivity rows).
  virtual void AppendFinalStateMetrics(int work,
                                       std::vector<std::pair<std::string, int>>* m) const = 0;
  // The slope sign the shift commands on it (dual wedge), 0 for an actuator without slopes.
  virtual int commanded_slope() const { return 0; }
};

// An implementation writes each per-scalar function once, as a template:
//   template <typename T> T CommandT(const ActuatorCommandContext<T>&, const T* x, T* u_dot) const;
//   template <typename T> T DynamicsT(const T* x, const T& command, const T& slip,
//                                     const T* held_reaction, T* xdot) const;
//   template <typename T> void AddSignalsT(SignalRow<T>*, const T* x, const ActuatorPoint<T>&) const;
//   template <typename T> void RootsT(const T* x, const T& command, T* g) const;
//   template <typename T> bool OnRootsT(double t, T* x, const T& command, const int* dirs,
//                                       std::vector<ModelEvent>*);
//   template <typename T> bool OnShiftCommandT(const ActuatorCommandContext<T>&, T* x, double slip);
// declares the overloads with WEDGESHIFT_CLUTCH_ACTUATOR_OVERRIDES inside its class, and
// defines them in its .cc (where the templates are defined) with
// WEDGESHIFT_CLUTCH_ACTUATOR_FORWARDS(ClassName): each overload calls the template.
#define WEDGESHIFT_CLUTCH_ACTUATOR_OVERRIDES                                                  \
  double Command(const ActuatorCommandContext<double>& c, const double* x, double* u)         \
      const final;                                                                            \
  AD Command(const ActuatorCommandContext<AD>& c, const AD* x, AD* u) const final;            \
  SensAD Command(const ActuatorCommandContext<SensAD>& c, const SensAD* x, SensAD* u)         \
      const final;                                                                            \
  double Dynamics(const double* x, const double& u, const double& s, const double* h,         \
                  double* xdot) const final;                                                  \
  AD Dynamics(const AD* x, const AD& u, const AD& s, const AD* h, AD* xdot) const final;      \
  SensAD Dynamics(const SensAD* x, const SensAD& u, const SensAD& s, const SensAD* h,         \
                  SensAD* xdot) const final;                                                  \
  void AddSignals(SignalRow<double>* r, const double* x, const ActuatorPoint<double>& pt)     \
      const final;                                                                            \
  void AddSignals(SignalRow<SensAD>* r, const SensAD* x, const ActuatorPoint<SensAD>& pt)     \
      const final;                                                                            \
  void Roots(const double* x, const double& u, double* g) const final;                        \
  void Roots(const SensAD* x, const SensAD& u, SensAD* g) const final;                        \
  bool OnRoots(double t, double* x, const double& u, const int* dirs,                         \
               std::vector<ModelEvent>* log) final;                                           \
  bool OnRoots(double t, SensAD* x, const SensAD& u, const int* dirs,                         \
               std::vector<ModelEvent>* log) final;                                           \
  bool OnShiftCommand(const ActuatorCommandContext<double>& c, double* x, double slip) final; \
  bool OnShiftCommand(const ActuatorCommandContext<SensAD>& c, SensAD* x, double slip) final;

#define WEDGESHIFT_CLUTCH_ACTUATOR_FORWARDS(D)                                                \
  double D::Command(const ActuatorCommandContext<double>& c, const double* x, double* u)      \
      const {                                                                                 \
    return CommandT<double>(c, x, u);                                                         \
  }                                                                                           \
  AD D::Command(const ActuatorCommandContext<AD>& c, const AD* x, AD* u) const {              \
    return CommandT<AD>(c, x, u);                                                             \
  }                                                                                           \
  SensAD D::Command(const ActuatorCommandContext<SensAD>& c, const SensAD* x, SensAD* u)      \
      const {                                                                                 \
    return CommandT<SensAD>(c, x, u);                                                         \
  }                                                                                           \
  double D::Dynamics(const double* x, const double& u, const double& s, const double* h,      \
                     double* xdot) const {                                                    \
    return DynamicsT<double>(x, u, s, h, xdot);                                               \
  }                                                                                           \
  AD D::Dynamics(const AD* x, const AD& u, const AD& s, const AD* h, AD* xdot) const {        \
    return DynamicsT<AD>(x, u, s, h, xdot);                                                   \
  }                                                                                           \
  SensAD D::Dynamics(const SensAD* x, const SensAD& u, const SensAD& s, const SensAD* h,      \
                     SensAD* xdot) const {                                                    \
    return DynamicsT<SensAD>(x, u, s, h, xdot);                                               \
  }                                                                                           \
  void D::AddSignals(SignalRow<double>* r, const double* x, const ActuatorPoint<double>& pt)  \
      const {                                                                                 \
    AddSignalsT<double>(r, x, pt);                                                            \
  }                                                                                           \
  void D::AddSignals(SignalRow<SensAD>* r, const SensAD* x, const ActuatorPoint<SensAD>& pt)  \
      const {                                                                                 \
    AddSignalsT<SensAD>(r, x, pt);                                                            \
  }                                                                                           \
  void D::Roots(const double* x, const double& u, double* g) const {                          \
    RootsT<double>(x, u, g);                                                                  \
  }                                                                                           \
  void D::Roots(const SensAD* x, const SensAD& u, SensAD* g) const {                          \
    RootsT<SensAD>(x, u, g);                                                                  \
  }                                                                                           \
  bool D::OnRoots(double t, double* x, const double& u, const int* dirs,                      \
                  std::vector<ModelEvent>* log) {                                             \
    return OnRootsT<double>(t, x, u, dirs, log);                                              \
  }                                                                                           \
  bool D::OnRoots(double t, SensAD* x, const SensAD& u, const int* dirs,                      \
                  std::vector<ModelEvent>* log) {                                             \
    return OnRootsT<SensAD>(t, x, u, dirs, log);                                              \
  }                                                                                           \
  bool D::OnShiftCommand(const ActuatorCommandContext<double>& c, double* x, double slip) {   \
    return OnShiftCommandT<double>(c, x, slip);                                               \
  }                                                                                           \
  bool D::OnShiftCommand(const ActuatorCommandContext<SensAD>& c, SensAD* x, double slip) {   \
    return OnShiftCommandT<SensAD>(c, x, slip);                                               \
  }

}  // namespace wedgeshift
