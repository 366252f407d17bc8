#include "design/design_model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "io/input_file.h"
#include "io/scenario_file.h"
#include "core/actuator/wedge_statics.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "optim/shift_problem.h"
#include "optim/nlopt_solver.h"
#include "optim/solver.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A shift that failed (did not complete in some case, or could not be simulated): a large
// finite violation, so that solvers see it as infeasible and the record stays comparable.
constexpr double kFailedViolation = 1e3;

std::string Relative(const std::string& file, const std::string& name) {
  if (name.empty() || name[0] == '/') return name;
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  return (dir / name).lexically_normal().string();
}

const double* FindMetric(const std::vector<Metric>& m, const std::string& key) {
  for (const Metric& x : m)
    if (x.key == key) return &x.value;
  return nullptr;
}

double SumPrefix(const std::vector<Metric>& m, const std::string& prefix) {
  double s = 0;
  for (const Metric& x : m)
    if (x.key.rfind(prefix, 0) == 0) s += x.value;
  return s;
}

std::string CaseName(const FrictionCase& c) {
  if (c.s() == c.k()) return "mu x" + FormatNumber(c.s());
  return "mu_s x" + FormatNumber(c.s()) + " mu_k x" + FormatNumber(c.k());
}

// One calibration serving every friction case: f = the cases' objectives aggregated, g = every
// case's constraints (each must hold). A case that cannot be evaluated makes the point fail.
class RobustShiftProblem : public NlpProblem {
 public:
  RobustShiftProblem(std::vector<std::unique_ptr<ShiftProblem>> cases, std::vector<std::string> names,
                     std::string aggregation, double k)
      : cases_(std::move(cases)), names_(std::move(names)), agg_(std::move(aggregation)), k_(k) {}
  std::size_t num_variables() const override { return cases_[0]->num_variables(); }
  std::vector<std::string> variable_names() const override { return cases_[0]->variable_names(); }
  std::vector<std::string> constraint_names() const override {
    std::vector<std::string> out;
    for (std::size_t c = 0; c < cases_.size(); ++c)
      for (const std::string& n : cases_[c]->constraint_names()) out.push_back(n + " @ " + names_[c]);
    return out;
  }
  std::vector<double> lower() const override { return cases_[0]->lower(); }
  std::vector<double> upper() const override { return cases_[0]->upper(); }
  std::vector<double> initial() const override { return cases_[0]->initial(); }
  std::vector<double> scale() const override { return cases_[0]->scale(); }
  std::vector<PointValue> EvaluateMany(const std::vector<std::vector<double>>& xs) override {
    std::vector<PointValue> out(xs.size());
    std::vector<std::vector<PointValue>> per(cases_.size());
    for (std::size_t c = 0; c < cases_.size(); ++c) per[c] = cases_[c]->EvaluateMany(xs);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      PointValue& v = out[i];
      v.ok = true;
      std::vector<double> f;
      for (std::size_t c = 0; c < cases_.size() && v.ok; ++c) {
        const PointValue& pc = per[c][i];
        if (!pc.ok) {
          v.ok = false;
          v.reason = names_[c] + ": " + pc.reason;
          break;
        }
        f.push_back(pc.f);
        v.g.insert(v.g.end(), pc.g.begin(), pc.g.end());
      }
      if (v.ok) v.f = AggregateCases(f, agg_, k_);
      else v.g.clear();
    }
    return out;
  }
  ShiftProblem& at(std::size_t c) { return *cases_[c]; }

 private:
  std::vector<std::unique_ptr<ShiftProblem>> cases_;
  std::vector<std::string> names_;
  std::string agg_;
  double k_;
};

}  // namespace

double AggregateCases(const std::vector<double>& v, const std::string& aggregation, double k) {
  if (v.empty()) return kNaN;
  if (aggregation == "worst") return *std::max_element(v.begin(), v.end());
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double var = 0;
  for (double x : v) var += (x - mean) * (x - mean);
  var /= static_cast<double>(v.size());
  return mean + k * std::sqrt(var);
}

struct ActuatorDesignModel::Shift {
  DesignShift spec;
  std::string problem_file;
  ProblemFile pf;
  Scenario base;
  // Per design variable, the wedge-actuator indices it is set on.
  std::vector<std::vector<std::size_t>> actuators;
  std::vector<bool> held_at_end;  // per wedge actuator, in the nominal base run
  OptimOptions options;
};

ActuatorDesignModel::ActuatorDesignModel(const DesignProblemFile& problem, const std::string& file)
    : pf_(problem), file_(file), cases_(problem.friction.Cases()) {
  for (std::size_t t = 0; t < pf_.shifts.size(); ++t) {
    const DesignShift& ds = pf_.shifts[t];
    const std::string key = file_ + ": " + IndexKey("shifts", t);
    auto s = std::make_unique<Shift>();
    s->spec = ds;
    s->problem_file = Relative(file_, ds.problem);
    if (const std::string why =
            InputFileProblem(s->problem_file, "an optimiser problem file", kMaxConfigFileBytes);
        !why.empty())
      throw InputError(key + ".problem: '" + s->problem_file + "': " + why);
    try {
      s->pf = LoadProblemFile(s->problem_file);
    } catch (const InputError& e) {
      throw InputError(key + ".problem: " + e.what());
    }
    if (!s->pf.operating_points.empty())
      throw InputError(key + ".problem: " + s->problem_file +
                       ": operating_points: not allowed here (one shift = one operating point; "
                       "list each as its own shift)");
    const std::string scen = ds.scenario.empty()
                                 ? Relative(s->problem_file, s->pf.scenario)
                                 : Relative(file_, ds.scenario);
    try {
      LoadScenarioFile(scen, &s->base);
    } catch (const InputError& e) {
      throw InputError(key + (ds.scenario.empty() ? ".problem" : ".scenario") + ": " + e.what());
    }
    if (s->base.kind != "powertrain" || s->base.powertrain.wedge_actuators.empty())
      throw InputError(key + ": scenario " + scen +
                       " has no dual-wedge actuator (a powertrain scenario with wedge_actuators "
                       "is needed)");
    // Every design variable on every (selected) wedge actuator, inside the key's own range.
    for (std::size_t i = 0; i < pf_.variables.size(); ++i) {
      const DesignVariable& v = pf_.variables[i];
      const std::string vkey = file_ + ": " + IndexKey("variables", i);
      std::vector<std::size_t> idx;
      const auto& slots = s->base.powertrain.wedge_actuators;
      for (std::size_t k = 0; k < slots.size(); ++k) {
        if (!v.clutches.empty() &&
            std::find(v.clutches.begin(), v.clutches.end(), slots[k].clutch) == v.clutches.end())
          continue;
        const std::string path = IndexKey("powertrain.wedge_actuators", k) + ".hardware." + v.parameter;
        double lo = 0, hi = 0;
        try {
          if (v.integer) {
            const CountRef c = ResolveCount(&s->base, path);
            lo = c.min;
            hi = c.max;
          } else {
            const ParameterRef r = ResolveParameter(&s->base, path);
            lo = r.min;
            hi = r.max;
          }
        } catch (const InputError& e) {
          std::string hint;
          if (!v.integer && std::string(e.what()).find("integer") != std::string::npos)
            hint = " (a count: give integer: true)";
          throw InputError(vkey + ".parameter: shift " + ds.name + ": " + e.what() + hint);
        }
        if (v.lower < lo || v.upper > hi)
          throw InputError(vkey + (v.lower < lo ? ".lower" : ".upper") + ": [" +
                           FormatNumber(v.lower) + ", " + FormatNumber(v.upper) +
                           "] leaves the range of " + v.parameter + ", [" + FormatNumber(lo) +
                           ", " + FormatNumber(hi) + "]");
        idx.push_back(k);
      }
      if (idx.empty())
        throw InputError(vkey + ".clutches: no wedge actuator of shift " + ds.name +
                         " presses one of these clutches");
      s->actuators.push_back(idx);
    }
    // The calibration problem on this scenario: variables and metrics exist.
    try {
      ShiftProblem p(s->pf, s->problem_file, s->base, ds.name, 1);
      p.CheckMetricNames();
    } catch (const InputError& e) {
      throw InputError(key + ": " + e.what());
    }
    const SimulateOutcome nominal = Simulate(s->base, SimulateOptions{false, nullptr});
    for (const WedgeActuatorSlot& slot : s->base.powertrain.wedge_actuators) {
      const double* h = FindMetric(nominal.result.metrics, "final." + slot.clutch + "_held");
      s->held_at_end.push_back(h != nullptr && *h > 0.5);
    }
    // The shift's own solver section, with the design's inner solver, budget and one start.
    OptimOptions& o = s->options;
    o = OptimOptionsOf(s->pf.solver);
    o.solver = pf_.solver.inner;
    o.max_evaluations = static_cast<std::size_t>(ds.max_evaluations > 0 ? ds.max_evaluations
                                                                        : pf_.solver.inner_evaluations);
    o.starts = 1;
    CheckSolverNameAt(file_ + ": solver.inner", o.solver, /*allow_auto=*/false);
    shifts_.push_back(std::move(s));
  }
  const std::vector<double> paper = paper_design();
  for (std::size_t i = 0; i < paper.size(); ++i)
    if (!(paper[i] >= pf_.variables[i].lower && paper[i] <= pf_.variables[i].upper))
      throw InputError(file_ + ": " + IndexKey("variables", i) + ": the paper design's " +
                       pf_.variables[i].parameter + " = " + FormatNumber(paper[i]) +
                       " is outside [lower, upper]; widen the bounds (the paper design is scored "
                       "beside the optimum)");
}

ActuatorDesignModel::~ActuatorDesignModel() = default;

std::vector<DesignVariableInfo> ActuatorDesignModel::variables() const {
  std::vector<DesignVariableInfo> out;
  for (const DesignVariable& v : pf_.variables) out.push_back({v.parameter, v.lower, v.upper, v.integer});
  return out;
}

std::vector<std::string> ActuatorDesignModel::task_names() const {
  std::vector<std::string> out;
  for (const auto& s : shifts_) out.push_back(s->spec.name);
  return out;
}

std::vector<std::string> ActuatorDesignModel::calibration_names(std::size_t task) const {
  std::vector<std::string> out;
  for (const FreeVariable& v : shifts_[task]->pf.variables) out.push_back(v.parameter);
  return out;
}

std::vector<double> ActuatorDesignModel::initial_calibration(std::size_t task) const {
  const Shift& s = *shifts_[task];
  ShiftProblem p(s.pf, s.problem_file, s.base, s.spec.name, 1);
  return p.initial();
}

std::vector<double> ActuatorDesignModel::paper_design() const {
  // α and n from `paper:`, every other variable at the first shift's scenario value.
  std::vector<double> x;
  const Shift& s = *shifts_[0];
  for (std::size_t i = 0; i < pf_.variables.size(); ++i) {
    const DesignVariable& v = pf_.variables[i];
    if (v.parameter == "alpha_deg") x.push_back(pf_.paper.alpha_deg);
    else if (v.parameter == "n") x.push_back(pf_.paper.n);
    else {
      Scenario sc = s.base;
      const std::string path =
          IndexKey("powertrain.wedge_actuators", s.actuators[i][0]) + ".hardware." + v.parameter;
      x.push_back(v.integer ? static_cast<double>(*ResolveCount(&sc, path).value)
                            : ResolveParameter(&sc, path).GetInKeyUnits());
    }
  }
  return x;
}

void ActuatorDesignModel::ApplyDesign(Scenario* sc, const std::vector<double>& design) const {
  // Only called with shifts_[t]'s scenario copies; resolve per call (cheap next to a run).
  for (std::size_t i = 0; i < pf_.variables.size(); ++i) {
    const DesignVariable& v = pf_.variables[i];
    for (std::size_t k = 0; k < sc->powertrain.wedge_actuators.size(); ++k) {
      const auto& slot = sc->powertrain.wedge_actuators[k];
      if (!v.clutches.empty() &&
          std::find(v.clutches.begin(), v.clutches.end(), slot.clutch) == v.clutches.end())
        continue;
      const std::string path = IndexKey("powertrain.wedge_actuators", k) + ".hardware." + v.parameter;
      if (v.integer) {
        const CountRef c = ResolveCount(sc, path);
        *c.value = static_cast<int>(std::lround(design[i]));
      } else {
        ResolveParameter(sc, path).SetInKeyUnits(design[i]);
      }
    }
  }
}

std::vector<std::string> ActuatorDesignModel::DesignSets(std::size_t task,
                                                         const std::vector<double>& design) const {
  std::vector<std::string> out;
  const Shift& s = *shifts_[task];
  for (std::size_t i = 0; i < pf_.variables.size(); ++i)
    for (std::size_t k : s.actuators[i])
      out.push_back(IndexKey("powertrain.wedge_actuators", k) + ".hardware." +
                    pf_.variables[i].parameter + "=" +
                    (pf_.variables[i].integer ? std::to_string(std::lround(design[i]))
                                              : FormatNumber(design[i])));
  return out;
}

Scenario ActuatorDesignModel::ShiftScenario(std::size_t task, const std::vector<double>& design,
                                            const std::vector<double>& calibration,
                                            double mu_s_factor, double mu_k_factor) const {
  const Shift& s = *shifts_[task];
  Scenario sc = s.base;
  ApplyDesign(&sc, design);
  for (WedgeActuatorSlot& slot : sc.powertrain.wedge_actuators) {
    slot.hardware.clutch.mu_s *= mu_s_factor;
    slot.hardware.clutch.mu_k *= mu_k_factor;
  }
  for (std::size_t i = 0; i < calibration.size(); ++i)
    ResolveParameter(&sc, s.pf.variables[i].parameter).SetInKeyUnits(calibration[i]);
  return sc;
}

TaskOutcome ActuatorDesignModel::EvaluateTask(std::size_t task, const std::vector<double>& design,
                                              const std::vector<double>& warm) const {
  const Shift& s = *shifts_[task];
  TaskOutcome out;
  try {
    Scenario sc = s.base;
    ApplyDesign(&sc, design);
    double i_max = std::numeric_limits<double>::infinity();
    for (const WedgeActuatorSlot& slot : sc.powertrain.wedge_actuators)
      i_max = std::min(i_max, slot.hardware.I_max);
    out.current_limit_A = i_max;
    // The calibration problem at this design: warm start, the current limit of this hardware.
    ProblemFile pf = s.pf;
    for (std::size_t i = 0; i < pf.variables.size() && i < warm.size(); ++i)
      pf.variables[i].initial = std::clamp(warm[i], pf.variables[i].lower, pf.variables[i].upper);
    if (pf_.constraints.peak_current)
      for (MetricConstraint& c : pf.constraints)
        if (c.metric == "shift.peak_current_A") c.max = i_max;
    std::vector<std::unique_ptr<ShiftProblem>> cases;
    std::vector<std::string> names;
    std::vector<Scenario> case_scenarios;
    for (const FrictionCase& fc : cases_) {
      Scenario c = sc;
      for (WedgeActuatorSlot& slot : c.powertrain.wedge_actuators) {
        slot.hardware.clutch.mu_s *= fc.s();
        slot.hardware.clutch.mu_k *= fc.k();
      }
      cases.push_back(std::make_unique<ShiftProblem>(pf, s.problem_file, c,
                                                     s.spec.name + " " + CaseName(fc), 1));
      names.push_back(CaseName(fc));
      case_scenarios.push_back(std::move(c));
    }
    RobustShiftProblem robust(std::move(cases), names, pf_.friction.aggregation,
                              pf_.friction.k_sigma);
    const OptimResult r = Optimise(&robust, s.options);
    out.inner_evaluations = r.evaluations;
    out.calibration = r.x.empty() ? r.x0 : r.x;
    if (!r.value.ok) {
      out.reason = "no calibration evaluates in every friction case: " + r.value.reason;
      out.calibration_violation = kFailedViolation;
      return out;
    }
    out.calibration_objective = r.value.f;
    out.calibration_violation = 0;
    for (double g : r.value.g) out.calibration_violation = std::max(out.calibration_violation, g);
    // The calibration's runs, one per case: the design metrics and the holding check.
    std::vector<double> times, energies;
    out.peak_current_A = 0;
    out.hold_violation = -1;
    for (std::size_t c = 0; c < cases_.size(); ++c) {
      const ShiftProblem::Detail d = robust.at(c).DetailAt(out.calibration, 0);
      const double* t = FindMetric(d.metrics, "shift.shift_time_s");
      if (!d.error.empty() || t == nullptr) {
        out.reason = names[c] + ": " + (d.error.empty() ? "the shift did not complete" : d.error);
        out.calibration_violation = kFailedViolation;
        return out;
      }
      times.push_back(*t);
      out.case_shift_time_s.push_back(*t);
      energies.push_back(SumPrefix(d.metrics, "shift.electrical_energy."));
      if (const double* p = FindMetric(d.metrics, "shift.peak_current_A"))
        out.peak_current_A = std::max(out.peak_current_A, *p);
      // Each wedge brake that holds the new gear (held at the end of the nominal base run)
      // must still hold it, and its reaction must stay within what the actuator reaches on the
      // rule slope at I_max, reinforced, at the case's kinetic μ (MODEL.md §1):
      // |T| <= N μ_k R_cp F_n,reinforced/A · I_max.
      const Scenario& cs = case_scenarios[c];
      for (std::size_t k = 0; k < cs.powertrain.wedge_actuators.size(); ++k) {
        if (!s.held_at_end[k]) continue;
        const WedgeActuatorSlot& slot = cs.powertrain.wedge_actuators[k];
        const double* held = FindMetric(d.metrics, "final." + slot.clutch + "_held");
        const double* torque = FindMetric(d.metrics, "final." + slot.clutch + "_clutch_torque_Nm");
        if (held == nullptr || *held < 0.5) {
          out.hold_violation = std::max(out.hold_violation, 1.0);
          continue;
        }
        const DualWedgeParams& hw = slot.hardware;
        const WedgeStaticsAtMu st = ComputeWedgeStaticsAtMu(hw, hw.clutch.mu_k);
        if (st.reinforced_unbounded || torque == nullptr) continue;
        const double capacity =
            hw.clutch.N * hw.clutch.mu_k * hw.clutch.R_cp * st.reinforced_N_per_A * hw.I_max;
        out.hold_violation = std::max(out.hold_violation, std::fabs(*torque) / capacity - 1.0);
      }
    }
    out.shift_time_s = AggregateCases(times, pf_.friction.aggregation, pf_.friction.k_sigma);
    out.electrical_energy_J = AggregateCases(energies, pf_.friction.aggregation, pf_.friction.k_sigma);
    out.ok = true;
  } catch (const std::exception& e) {
    out.ok = false;
    out.reason = e.what();
    out.calibration_violation = kFailedViolation;
  }
  return out;
}

DesignStaticsValue ActuatorDesignModel::Statics(const std::vector<double>& design) const {
  DesignStaticsValue v;
  v.self_locking_margin_rel = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < shifts_.size(); ++t) {
    Scenario sc = shifts_[t]->base;
    ApplyDesign(&sc, design);
    for (const WedgeActuatorSlot& slot : sc.powertrain.wedge_actuators) {
      DualWedgeParams hw = slot.hardware;
      hw.clutch.mu_s *= pf_.constraints.self_locking_mu_factor;
      v.self_locking_margin_rel =
          std::min(v.self_locking_margin_rel, ComputeWedgeStatics(hw).self_locking_margin_rel);
    }
  }
  return v;
}

}  // namespace wedgeshift
