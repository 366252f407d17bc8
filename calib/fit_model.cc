#include "calib/fit_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/overrides.h"
#include "io/scenario_file.h"
#include "core/common/parameter_path.h"
#include "calib/resample.h"
#include "core/common/config_check.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "core/sim/model_factory.h"
#include "core/sim/simulate.h"

namespace wedgeshift {

namespace {

std::string Key(const FitProblem& p, const std::string& list, std::size_t i,
                const std::string& key) {
  return p.file + ": " + list + "[" + std::to_string(i) + "]." + key;
}

// Log i's scenario (the base with its set:, run length and sample rate of the problem) and its
// mapped log, checked against the model's signals and the log's window.
PreparedLog LoadLog(const FitProblem& p, std::size_t i, const std::vector<std::string>& wanted,
                    std::vector<std::string>* warnings) {
  const FitLogSpec& spec = p.logs[i];
  PreparedLog L;
  L.name = spec.name;
  Overrides ov;
  for (const auto& kv : spec.set) ov.Set(kv.first, kv.second);
  try {
    LoadScenarioFile(p.scenario, &L.scenario, ov);
  } catch (const InputError& e) {
    throw InputError(p.file + ": logs[" + std::to_string(i) + "] (scenario " + p.scenario_ref +
                     "): " + e.what());
  }
  Scenario& sc = L.scenario;
  const std::vector<std::string> signals = MakeModel(sc)->SignalNames();
  for (std::size_t s = 0; s < p.fit.size(); ++s) {
    bool known = false;
    for (const std::string& n : signals) known = known || n == p.fit[s].signal;
    if (!known)
      throw InputError(Key(p, "fit", s, "signal") + ": the " + sc.kind + " model has no signal '" +
                       p.fit[s].signal + "'" + DidYouMean(p.fit[s].signal, signals) +
                       "; signals: " + JoinList(signals));
  }
  const LogMapping mapping = LoadLogMapping(spec.mapping);
  L.log = LoadMappedLog(spec.file, mapping, wanted);
  for (const std::string& w : L.log.warnings) warnings->push_back(w);
  const double t_last = L.log.time.back() - spec.t0;
  const double t1 = spec.window1 > 0 ? spec.window1 : t_last;
  if (t1 > t_last + 1e-9)
    throw InputError(Key(p, "logs", i, "window_s") + ": ends at " + FormatNumber(t1) +
                     " s but " + spec.file + " ends at " + FormatRounded(t_last) + " s");
  if (L.log.time.front() - spec.t0 > spec.window0 + 1e-9)
    throw InputError(Key(p, "logs", i, "window_s") + ": starts at " +
                     FormatNumber(spec.window0) + " s but " + spec.file + " starts at " +
                     FormatRounded(L.log.time.front() - spec.t0) + " s (model time)");
  sc.t_end = t1;
  sc.sample_rate = p.sample_rate;
  if (p.rtol > 0) sc.solver.rtol = p.rtol;
  L.n_samples = int(std::floor(t1 * p.sample_rate + 1e-9)) + 1;
  return L;
}

// Drive d of a log: its samples' profile (median filter, Douglas–Peucker knots, least-squares
// knot values) set into the log's scenario, and the knot values' covariance.
void FitDriveProfile(const FitProblem& p, std::size_t d, const FitLogSpec& spec,
                     const std::vector<double>& tm, PreparedLog* log,
                     std::vector<std::string>* warnings) {
  PreparedLog& L = *log;
  Scenario& sc = L.scenario;
  const FitDriveSpec& ds = p.drive[d];
  ProfileRef ref;
  try {
    ref = ResolveProfile(&sc, ds.profile);
  } catch (const InputError& e) {
    throw InputError(Key(p, "drive", d, "profile") + ": " + e.what());
  }
  if (UnitOfKey(ds.signal) != UnitOfKey(ref.value_key))
    throw InputError(Key(p, "drive", d, "signal") + ": '" + ds.signal + "' is in " +
                     UnitOfKey(ds.signal) + " but profile " + ds.profile + " takes " +
                     ref.value_key + " (" + UnitOfKey(ref.value_key) +
                     "); map a signal in that unit");
  const LogSignal& s = L.log.Signal(ds.signal);
  if (s.missing == s.value.size())
    throw InputError(spec.file + ": column '" + s.column + "' (" + ds.signal +
                     ", drives " + ds.profile + "): every cell is missing; a driving "
                     "signal needs data");
  const std::vector<double> v = MedianFilter(s.value, ds.median_samples);
  double tol_used = 0.0;
  const std::vector<std::size_t> keep = DriveKnots(tm, v, ds.tolerance, ds.max_knots, &tol_used);
  if (ds.max_knots > 0 && tol_used > ds.tolerance && ds.tolerance >= 0.0 && keep.size() > 2)
    warnings->push_back(spec.file + ": " + ds.signal + " (drives " + ds.profile + "): " +
                        "tolerance " + FormatRounded(ds.tolerance) + " gives more than " +
                        std::to_string(ds.max_knots) + " knots (drive max_knots); used " +
                        FormatRounded(tol_used) + " (" + std::to_string(keep.size()) +
                        " knots); `tolerance: auto` takes it from the signal's scatter");
  std::vector<double> kt;
  for (std::size_t k : keep) kt.push_back(tm[k]);
  // DP keeps noisy samples as knots; refit the knot values to all samples.
  const std::vector<double> kv = FitPolylineValues(tm, v, kt);
  Profile prof;
  for (std::size_t k = 0; k < kt.size(); ++k) {
    prof.time.push_back(kt[k]);
    prof.value.push_back(kv[k] * ref.to_si);
  }
  DriveProfileFit df;
  df.drive = int(d);
  df.knot_value = prof.value;
  df.covariance = PolylineValueCovariance(tm, s.value, kt, kv);
  const double k2 = ref.to_si * ref.to_si * (ds.median_samples > 1 ? 1.5707963267948966 : 1.0);
  for (double& c : df.covariance) c *= k2;
  L.drives.push_back(std::move(df));
  if (prof.time.size() == 1) prof = Profile::Constant(prof.value[0]);
  *ref.value = prof;
  L.drive_knots.push_back(int(prof.time.size()));
}

// Log i's residual blocks: each fitted signal resampled onto the model's sample times inside
// the window; a dead signal or one without samples there is left out with a warning.
void AddLogBlocks(const FitProblem& p, std::size_t i, const PreparedLog& L, PreparedFit* fit) {
  const FitLogSpec& spec = p.logs[i];
  std::vector<double> tq(L.n_samples);
  for (int k = 0; k < L.n_samples; ++k) tq[k] = k / p.sample_rate + spec.t0;
  for (std::size_t s = 0; s < p.fit.size(); ++s) {
    const LogSignal& ls = L.log.Signal(p.fit[s].signal);
    if (ls.dead) {
      fit->warnings.push_back(ls.dead_note + "; left out of the fit");
      continue;
    }
    FitBlock b;
    b.log = int(i);
    b.signal = int(s);
    b.weight = p.fit[s].weight;
    const std::vector<double> m = ResampleLinear(L.log.time, ls.value, tq);
    for (int k = 0; k < L.n_samples; ++k) {
      const double t = k / p.sample_rate;
      if (t + 1e-12 < spec.window0 || std::isnan(m[k])) continue;
      b.rows.push_back(k);
      b.time.push_back(t);
      b.measured.push_back(m[k]);
    }
    if (b.rows.empty()) {
      fit->warnings.push_back(spec.file + ": " + p.fit[s].signal +
                              ": no samples inside the window; left out of the fit");
      continue;
    }
    fit->blocks.push_back(std::move(b));
  }
}

// One variable per shared parameter, one per log for per-log ones; each log's model variables.
void AddVariables(PreparedFit* out) {
  PreparedFit& fit = *out;
  const FitProblem& p = fit.problem;
  for (std::size_t j = 0; j < p.parameters.size(); ++j) {
    const FitParameterSpec& f = p.parameters[j];
    if (!f.is_offset()) {
      ParameterRef ref;
      try {
        ref = ResolveParameter(&fit.logs[0].scenario, f.name);
      } catch (const InputError& e) {
        throw InputError(Key(p, "parameters", j, "name") + ": " + e.what());
      }
      if (f.lower < ref.min || f.upper > ref.max)
        throw InputError(Key(p, "parameters", j, f.lower < ref.min ? "lower" : "upper") + ": " +
                         FormatNumber(f.lower < ref.min ? f.lower : f.upper) +
                         " is outside the range of " + f.name + ", " +
                         RangeText(ref.min, ref.max, ref.unit));
    }
    const int n_copies = f.per_log ? int(fit.logs.size()) : 1;
    for (int c = 0; c < n_copies; ++c) {
      FitVariable v;
      v.param = int(j);
      v.log = f.per_log ? c : -1;
      v.label = f.per_log ? f.name + "@" + fit.logs[c].name : f.name;
      v.scale = f.scale;
      v.lower = f.lower;
      v.upper = f.upper;
      v.initial = f.initial;
      fit.vars.push_back(v);
    }
  }
  for (std::size_t i = 0; i < fit.logs.size(); ++i)
    for (std::size_t v = 0; v < fit.vars.size(); ++v) {
      const FitVariable& var = fit.vars[v];
      if (p.parameters[var.param].is_offset()) continue;
      if (var.log == -1 || var.log == int(i)) fit.logs[i].model_vars.push_back(int(v));
    }
}

// The model's order rules between fitted variables of one scope (both shared, or one log's).
void AddOrderRules(PreparedFit* out) {
  PreparedFit& fit = *out;
  const FitProblem& p = fit.problem;
  // Only μ_k ≤ μ_s of one clutch orders two parameters (core/clutch/friction.cc); the other
  // cross-field rules (T_c_m < K_t I_max, core/actuator/dual_wedge.cc) are products, left to
  // CheckConfig as invalid points.
  const std::pair<const char*, const char*> kOrders[] = {{"mu_k", "mu_s"}};
  for (std::size_t a = 0; a < fit.vars.size(); ++a)
    for (std::size_t b = 0; b < fit.vars.size(); ++b) {
      const std::string& na = p.parameters[fit.vars[a].param].name;
      const std::string& nb = p.parameters[fit.vars[b].param].name;
      const std::size_t da = na.find_last_of('.'), db = nb.find_last_of('.');
      if (da == std::string::npos || db == std::string::npos || fit.vars[a].log != fit.vars[b].log ||
          na.substr(0, da) != nb.substr(0, db))
        continue;
      for (const auto& o : kOrders)
        if (na.substr(da + 1) == o.first && nb.substr(db + 1) == o.second)
          fit.order_rules.push_back({int(a), int(b)});
    }
}

// Each block's sensor offset variable (offset.<signal>, shared or of its log).
void AssignOffsets(PreparedFit* out) {
  PreparedFit& fit = *out;
  const FitProblem& p = fit.problem;
  for (FitBlock& b : fit.blocks)
    for (std::size_t v = 0; v < fit.vars.size(); ++v) {
      const FitVariable& var = fit.vars[v];
      const FitParameterSpec& f = p.parameters[var.param];
      if (f.is_offset() && f.offset_signal() == p.fit[b.signal].signal &&
          (var.log == -1 || var.log == b.log))
        b.offset_var = int(v);
    }
}

}  // namespace

std::size_t PreparedFit::residual_count() const {
  std::size_t n = 0;
  for (const FitBlock& b : blocks) n += b.rows.size();
  return n;
}

PreparedFit PrepareFit(const FitProblem& problem) {
  PreparedFit fit;
  fit.problem = problem;
  const FitProblem& p = fit.problem;
  std::vector<std::string> wanted;
  for (const FitDriveSpec& d : p.drive) wanted.push_back(d.signal);
  for (const FitSignalSpec& s : p.fit) wanted.push_back(s.signal);
  for (std::size_t i = 0; i < p.logs.size(); ++i) {
    PreparedLog L = LoadLog(p, i, wanted, &fit.warnings);
    std::vector<double> tm(L.log.time.size());
    for (std::size_t r = 0; r < tm.size(); ++r) tm[r] = L.log.time[r] - p.logs[i].t0;
    for (std::size_t d = 0; d < p.drive.size(); ++d)
      FitDriveProfile(p, d, p.logs[i], tm, &L, &fit.warnings);
    AddLogBlocks(p, i, L, &fit);
    fit.logs.push_back(std::move(L));
  }
  AddVariables(&fit);
  if (fit.blocks.empty())
    throw InputError(p.file + ": fit: no log has data for any fitted signal");
  AddOrderRules(&fit);
  fit.held.assign(fit.vars.size(), 0);
  AssignOffsets(&fit);
  return fit;
}

Scenario LogScenarioAt(const PreparedFit& fit, int log, const std::vector<double>& x,
                       const DriveKnotChange& change) {
  const PreparedLog& L = fit.logs[log];
  const FitProblem& p = fit.problem;
  Scenario sc = L.scenario;
  const std::vector<double> xt = TiedValues(fit, x);
  for (int v : L.model_vars)
    ResolveParameter(&sc, p.parameters[fit.vars[v].param].name).SetInKeyUnits(xt[v]);
  if (change.drive >= 0) {
    const DriveProfileFit& df = L.drives[change.drive];
    ResolveProfile(&sc, p.drive[df.drive].profile).value->value.at(change.knot) = change.value;
  }
  if (!L.model_vars.empty()) CheckConfig(&sc, L.name + ": the fit's parameter values");
  return sc;
}

std::vector<double> TiedValues(const PreparedFit& fit, const std::vector<double>& x) {
  std::vector<double> xt = x;
  for (const FitOrderRule& r : fit.order_rules) {
    if (r.lower < 0 || r.upper < 0 || xt[r.lower] <= xt[r.upper]) continue;
    const bool held_upper = r.upper < int(fit.held.size()) && fit.held[r.upper];
    const bool held_lower = r.lower < int(fit.held.size()) && fit.held[r.lower];
    if (held_upper && !held_lower) xt[r.upper] = xt[r.lower];
    else if (held_lower && !held_upper) xt[r.lower] = xt[r.upper];
  }
  return xt;
}

PreparedFit WindowedFit(const PreparedFit& fit, double fraction) {
  PreparedFit w = fit;
  if (fraction >= 1.0) return w;
  const double rate = fit.problem.sample_rate;
  for (std::size_t l = 0; l < w.logs.size(); ++l) {
    PreparedLog& L = w.logs[l];
    const double w0 = fit.problem.logs[l].window0;
    const double t1 = w0 + fraction * (L.scenario.t_end - w0);
    L.scenario.t_end = t1;
    L.n_samples = std::min(L.n_samples, int(std::floor(t1 * rate + 1e-9)) + 1);
  }
  std::vector<FitBlock> kept;
  for (FitBlock& b : w.blocks) {
    const int n = w.logs[b.log].n_samples;
    std::size_t m = 0;
    while (m < b.rows.size() && b.rows[m] < n) ++m;
    if (m == 0) continue;
    b.rows.resize(m);
    b.time.resize(m);
    b.measured.resize(m);
    kept.push_back(std::move(b));
  }
  w.blocks = std::move(kept);
  return w;
}

std::vector<int> SampleRows(const Trajectory& tr, double sample_rate, int n_samples) {
  std::vector<int> rows(std::max(0, n_samples), -1);
  int last = -1;
  for (std::size_t r = 0; r < tr.rows.size(); ++r) {
    const double t = tr.rows[r][0];
    const int k = int(std::lround(t * sample_rate));
    if (k <= last || k >= n_samples || std::abs(t - k / sample_rate) > 1e-7) continue;
    last = k;
    rows[k] = int(r);
  }
  return rows;
}

void TightenTolerances(Scenario* sc, double rtol) {
  if (rtol > 0 && rtol < sc->solver.rtol) {
    sc->solver.atol *= rtol / sc->solver.rtol;
    sc->solver.rtol = rtol;
  }
}

bool PredictLog(const PreparedFit& fit, int log, const std::vector<double>& x,
                std::vector<std::vector<double>>* out, std::string* error,
                const DriveKnotChange& change, double rtol) {
  const PreparedLog& L = fit.logs[log];
  const FitProblem& p = fit.problem;
  SimulateOutcome r;
  try {
    Scenario sc = LogScenarioAt(fit, log, x, change);
    TightenTolerances(&sc, rtol);
    r = Simulate(sc);
  } catch (const std::exception& e) {
    *error = L.name + ": " + e.what();
    return false;
  }
  const Trajectory& tr = r.result.trajectory;
  out->assign(p.fit.size(),
              std::vector<double>(L.n_samples, std::numeric_limits<double>::quiet_NaN()));
  std::vector<int> cols;
  for (const FitSignalSpec& s : p.fit) cols.push_back(tr.Column(s.signal));
  const std::vector<int> rows = SampleRows(tr, p.sample_rate, L.n_samples);
  for (int k = 0; k < L.n_samples; ++k) {
    if (rows[k] < 0) continue;
    const std::vector<double>& row = tr.rows[rows[k]];
    for (std::size_t s = 0; s < cols.size(); ++s) (*out)[s][k] = row[cols[s]];
  }
  if (!r.ok()) {
    *error = L.name + ": " + r.error;
    return false;
  }
  return true;
}

}  // namespace wedgeshift
