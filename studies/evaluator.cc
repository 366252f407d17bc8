#include "studies/evaluator.h"

#include <chrono>
#include <fstream>
#include <sstream>
#include <cmath>
#include <limits>

#include "io/input_file.h"
#include "io/overrides.h"
#include "io/scenario_file.h"
#include "io/yaml_archive.h"
#include "core/actuator/wedge_statics.h"
#include "core/common/error.h"
#include "core/sim/simulate.h"

namespace wedgeshift {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Where(const StudySpec& s, const std::string& key) { return s.file + ": " + key; }

std::string RelativeTo(const std::string& dir, const std::string& file) {
  if (file.empty() || file[0] == '/' || dir.empty()) return file;
  return dir + "/" + file;
}

void AddStatics(const std::string& name, const DualWedgeParams& hw, double mu_factor,
                std::vector<Metric>* out) {
  DualWedgeParams scaled = hw;
  scaled.clutch.mu_s *= mu_factor;
  const WedgeStatics at_peak = ComputeWedgeStatics(scaled);
  const WedgeStatics st = ComputeWedgeStatics(hw);
  const std::string p = "statics." + name + ".";
  const double inf = std::numeric_limits<double>::infinity();
  auto force = [&](const StaticForce& f) { return f.unbounded ? inf : f.per_amp_N_per_A; };
  out->push_back({p + "self_locking_margin_rel", at_peak.self_locking_margin_rel});
  out->push_back({p + "self_locking_margin_m", at_peak.self_locking_margin_m});
  out->push_back({p + "critical_alpha_deg", at_peak.critical_alpha * 180.0 / M_PI});
  const WedgeStaticsAtMu& k = st.kinetic;
  out->push_back({p + "reinforced_N_per_A", k.reinforced_unbounded ? inf : k.reinforced_N_per_A});
  out->push_back({p + "weakened_N_per_A", k.weakened_N_per_A});
  out->push_back({p + "slope_A_slip_positive_N_per_A", force(k.slope_A_slip_positive)});
  out->push_back({p + "slope_A_slip_negative_N_per_A", force(k.slope_A_slip_negative)});
  out->push_back({p + "slope_B_slip_positive_N_per_A", force(k.slope_B_slip_positive)});
  out->push_back({p + "slope_B_slip_negative_N_per_A", force(k.slope_B_slip_negative)});
}

const double* FindMetric(const std::vector<Metric>& m, const std::string& key) {
  for (const Metric& x : m)
    if (x.key == key) return &x.value;
  return nullptr;
}

}  // namespace

const char* StatusName(EvalStatus s) {
  switch (s) {
    case EvalStatus::kOk: return "ok";
    case EvalStatus::kFailed: return "failed";
    case EvalStatus::kInfeasible: return "infeasible";
  }
  return "?";
}

std::vector<Metric> StaticsOutputs(const Scenario& sc, double mu_factor) {
  std::vector<Metric> out;
  if (sc.kind == "bench") AddStatics("bench", sc.bench.actuator, mu_factor, &out);
  else
    for (const WedgeActuatorSlot& s : sc.powertrain.wedge_actuators)
      AddStatics(s.clutch, s.hardware, mu_factor, &out);
  return out;
}

std::vector<double> StudyEvaluator::Outputs(const Scenario& sc, const SimResult& r) const {
  std::vector<double> out(spec_.outputs.size(), kNaN);
  std::vector<Metric> statics;
  bool have_statics = false;
  for (std::size_t i = 0; i < spec_.outputs.size(); ++i) {
    const std::string& name = spec_.outputs[i];
    if (name.rfind("statics.", 0) == 0) {
      if (!have_statics) statics = StaticsOutputs(sc, spec_.statics_mu_factor);
      have_statics = true;
      if (const double* v = FindMetric(statics, name)) out[i] = *v;
    } else if (name.rfind("sum.", 0) == 0) {
      // Sum over every metric under the prefix, e.g. sum.shift.electrical_energy adds
      // shift.electrical_energy.<clutch>_J of each clutch.
      const std::string prefix = name.substr(4) + ".";
      double s = 0;
      bool any = false;
      for (const Metric& m : r.metrics)
        if (m.key.rfind(prefix, 0) == 0) {
          s += m.value;
          any = true;
        }
      if (any) out[i] = s;
    } else if (const double* v = FindMetric(r.metrics, name)) {
      out[i] = *v;
    }
  }
  return out;
}

StudyEvaluator::StudyEvaluator(const StudySpec& spec, bool check_outputs, CalibrationBinder calibration,
                               RunFolderHook run_folder)
    : spec_(spec), run_folder_(std::move(run_folder)) {
  if (spec_.calibration.enabled && !calibration)
    throw InputError(Where(spec_, "calibration") +
                     ": per-point calibration needs the optim/ library, which this program "
                     "does not link; run it with `wedgeshift study` or remove the calibration key");
  for (std::size_t i = 0; i < spec_.scenarios.size(); ++i) {
    const StudyScenario& s = spec_.scenarios[i];
    Scenario sc;
    Overrides o;
    try {
      o = Overrides::Parse(s.sets);
    } catch (const InputError& e) {
      throw InputError(Where(spec_, IndexKey("scenarios", i) + ".set") + ": " + e.what());
    }
    try {
      LoadScenarioFile(RelativeTo(spec_.dir, s.file), &sc, o);
    } catch (const InputError& e) {
      throw InputError(Where(spec_, IndexKey("scenarios", i)) + ": " + e.what());
    }
    scenarios_.push_back(std::move(sc));
  }
  // Every variable path must exist in every scenario: resolve once on a scratch copy.
  EvalContext probe(*this);
  if (spec_.calibration.enabled) {
    calibration_ = calibration(spec_, scenarios_);
    const std::string f = RelativeTo(spec_.dir, spec_.calibration.problem);
    calibration_text_ = ReadInputFile(f, "a calibration problem file (YAML)");
  }
  if (!check_outputs) return;
  for (std::size_t j = 0; j < scenarios_.size(); ++j) {
    const SimulateOutcome r = Simulate(scenarios_[j]);
    std::vector<std::string> names;
    for (const Metric& m : r.result.metrics) names.push_back(m.key);
    for (const Metric& m : StaticsOutputs(scenarios_[j], spec_.statics_mu_factor)) names.push_back(m.key);
    const std::vector<double> v = Outputs(scenarios_[j], r.result);
    for (std::size_t i = 0; i < spec_.outputs.size(); ++i) {
      if (!std::isnan(v[i])) continue;
      throw InputError(Where(spec_, IndexKey("outputs", i)) + ": '" + spec_.outputs[i] +
                       "' is not an output of scenario " + spec_.scenarios[j].label +
                       DidYouMean(spec_.outputs[i], names) +
                       "; outputs are metrics.json names, statics.<clutch>.<name> or sum.<prefix>" +
                       (r.ok() ? "" : " (its base run failed: " + r.error + ")"));
    }
  }
}

std::string StudyEvaluator::CanonicalText() const {
  std::string t;
  for (const Scenario& s : scenarios_) t += ToYaml(s) + "\n---\n";
  if (spec_.calibration.enabled) t += calibration_text_ + "\n---\n";
  return t;
}

EvalContext::EvalContext(const StudyEvaluator& ev) : ev_(ev), scenarios_(ev.scenarios_) {
  const StudySpec& spec = ev.spec_;
  slots_.resize(scenarios_.size());
  for (std::size_t j = 0; j < scenarios_.size(); ++j) {
    for (std::size_t k = 0; k < spec.variables.size(); ++k) {
      const StudyVariable& v = spec.variables[k];
      Slot slot;
      for (std::size_t p = 0; p < v.paths.size(); ++p) {
        const std::string key = IndexKey("variables", k) + "." + IndexKey("paths", p);
        try {
          if (v.integer) {
            slot.counts.push_back(ResolveCount(&scenarios_[j], v.paths[p]));
            slot.base.push_back(*slot.counts.back().value);
          } else {
            slot.refs.push_back(ResolveParameter(&scenarios_[j], v.paths[p]));
            slot.base.push_back(slot.refs.back().GetInKeyUnits());
          }
        } catch (const InputError& e) {
          std::string hint;
          if (!v.integer && std::string(e.what()).find("integer count") != std::string::npos)
            hint = " (for a count give levels and integer: true)";
          throw InputError(Where(spec, key) + ": scenario " + spec.scenarios[j].label + ": " +
                           e.what() + hint);
        }
      }
      slots_[j].push_back(std::move(slot));
    }
  }
}

EvalResult EvalContext::Evaluate(long point, const std::vector<double>& values) {
  const auto start = std::chrono::steady_clock::now();
  const StudySpec& spec = ev_.spec_;
  EvalResult res;
  res.point = point;
  res.outputs.assign(spec.OutputColumns().size(), kNaN);
  auto fail = [&](EvalStatus st, const std::string& why) {
    if (res.status != EvalStatus::kOk) return;  // keep the first reason
    res.status = st;
    res.reason = why;
  };
  const std::size_t n_out = spec.outputs.size();
  for (std::size_t j = 0; j < scenarios_.size(); ++j) {
    const std::string& label = spec.scenarios[j].label;
    bool set_ok = true;
    for (std::size_t k = 0; k < spec.variables.size() && set_ok; ++k) {
      const StudyVariable& v = spec.variables[k];
      Slot& slot = slots_[j][k];
      try {
        if (v.integer) {
          for (CountRef& c : slot.counts) {
            const int n = static_cast<int>(values[k]);
            if (n < c.min || n > c.max)
              throw InputError(v.name + " = " + std::to_string(n) + " is out of range [" +
                               std::to_string(c.min) + ", " + std::to_string(c.max) + "]");
            *c.value = n;
          }
        } else {
          for (std::size_t p = 0; p < slot.refs.size(); ++p)
            slot.refs[p].SetInKeyUnits(v.apply == "factor" ? slot.base[p] * values[k] : values[k]);
        }
      } catch (const InputError& e) {
        fail(EvalStatus::kFailed, label + ": " + e.what());
        set_ok = false;
      }
    }
    if (!set_ok) continue;
    // The calibration changes a copy: the next point of this worker starts again from the
    // base calibration (the result is a function of the point's values alone).
    Scenario calibrated;
    Scenario* run = &scenarios_[j];
    if (spec.calibration.enabled) {
      calibrated = scenarios_[j];
      run = &calibrated;
      const CalibrationOutcome c = ev_.calibration_(spec.calibration, label, run);
      const std::size_t at = scenarios_.size() * n_out + j * StudyCalibration::OutputNames().size();
      for (std::size_t i = 0; i < c.values.size() && i < StudyCalibration::OutputNames().size(); ++i)
        res.outputs[at + i] = c.values[i];
      if (!c.error.empty()) {
        fail(EvalStatus::kFailed, label + ": calibration: " + c.error);
        continue;
      }
      // Infeasible: the outputs are still those of the least-violating calibration.
      if (!c.infeasible.empty()) fail(EvalStatus::kInfeasible, label + ": calibration: " + c.infeasible);
    }
    try {
      const SimulateOutcome r = Simulate(*run);
      if (ev_.run_folder_) ev_.run_folder_(point, label, *run, r);
      const std::vector<double> o = ev_.Outputs(*run, r.result);
      std::copy(o.begin(), o.end(), res.outputs.begin() + j * n_out);
      if (!r.ok()) {
        fail(EvalStatus::kFailed, label + ": " + r.error);
      } else if (const double* c = FindMetric(r.result.metrics, "shift.completed")) {
        if (*c == 0.0) fail(EvalStatus::kInfeasible, label + ": the shift did not complete in its time limit");
      }
    } catch (const std::exception& e) {
      fail(EvalStatus::kFailed, label + ": " + e.what());
    }
  }
  const std::vector<std::string> cols = spec.OutputColumns();
  for (const StudyConstraint& c : spec.constraints) {
    std::size_t i = 0;
    while (cols[i] != c.output) ++i;
    const double v = res.outputs[i];
    if (std::isnan(v)) continue;
    if (c.has_min && !(v >= c.min))
      fail(EvalStatus::kInfeasible, c.output + " = " + FormatRounded(v) + " < min " + FormatNumber(c.min));
    if (c.has_max && !(v <= c.max))
      fail(EvalStatus::kInfeasible, c.output + " = " + FormatRounded(v) + " > max " + FormatNumber(c.max));
  }
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace wedgeshift
