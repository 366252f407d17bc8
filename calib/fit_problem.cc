#include "calib/fit_problem.h"

#include <cmath>
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "calib/yaml_util.h"
#include "io/input_file.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

namespace {

std::string ExistingFile(const YAML::Node& n, const std::string& key, const std::string& where,
                         const std::string& problem_file) {
  const std::string name = ReadText(n, key, where);
  const std::string path = RelativeTo(problem_file, name);
  // stat() through InputFileProblem: the reason (no such file, a directory, a name the OS
  // refuses) rather than a bare "no such file"; the reader checks its own size limit after.
  if (const std::string why = InputFileProblem(path, "an input file", kMaxLogFileBytes);
      !why.empty())
    throw InputError(KeyWhere(where, key) + ": " + why + ": '" + path + "' (names are relative "
                     "to " + problem_file + ")");
  return path;
}

YAML::Node List(const YAML::Node& n, const std::string& key, const std::string& where,
                bool required) {
  const YAML::Node v = n[key];
  if (!v) {
    if (required) throw InputError(KeyWhere(where, key) + ": missing; expected a list");
    return YAML::Node(YAML::NodeType::Sequence);
  }
  if (!v.IsSequence() || (required && v.size() == 0))
    throw InputError(KeyWhere(where, key) + ": expected a non-empty list");
  return v;
}

std::string Item(const std::string& where, const std::string& key, std::size_t i) {
  return KeyWhere(where, key + "[" + std::to_string(i) + "]");
}

// logs: one entry per log file (its mapping, name, time origin, window, set:).
void ReadLogs(const YAML::Node& doc, const std::string& path, FitProblem* out) {
  FitProblem& p = *out;
  const YAML::Node logs = List(doc, "logs", path, true);
  for (std::size_t i = 0; i < logs.size(); ++i) {
    const std::string w = Item(path, "logs", i);
    const YAML::Node& n = logs[i];
    if (!n.IsMap()) throw InputError(w + ": expected {file: ..., mapping: ...}");
    CheckKeys(n, w, {"file", "mapping", "name", "t0_s", "window_s", "set"});
    FitLogSpec l;
    l.file = ExistingFile(n, "file", w, path);
    l.mapping = ExistingFile(n, "mapping", w, path);
    l.name = ReadTextOr(n, "name", w, std::filesystem::path(l.file).stem().string());
    for (const FitLogSpec& o : p.logs)
      if (o.name == l.name)
        throw InputError(KeyWhere(w, "name") + ": '" + l.name + "' is used by two logs; give "
                         "each a distinct name");
    l.t0 = ReadNumberOr(n, "t0_s", w, -1e6, 1e6, 0.0);
    if (n["window_s"]) {
      const YAML::Node& win = n["window_s"];
      if (!win.IsSequence() || win.size() != 2)
        throw InputError(KeyWhere(w, "window_s") + ": expected [start, end] in s (model time)");
      try {
        l.window0 = win[0].as<double>();
        l.window1 = win[1].as<double>();
      } catch (const YAML::Exception&) {
        throw InputError(KeyWhere(w, "window_s") + ": expected two numbers [start, end] in s");
      }
      if (!(l.window0 >= 0.0) || !(l.window1 > l.window0))
        throw InputError(KeyWhere(w, "window_s") + ": need 0 <= start < end, got [" +
                         FormatNumber(l.window0) + ", " + FormatNumber(l.window1) + "]");
    }
    if (n["set"]) {
      if (!n["set"].IsMap())
        throw InputError(KeyWhere(w, "set") + ": expected a map of dotted keys to values");
      for (const auto& kv : n["set"]) {
        YAML::Emitter e;
        e << YAML::Flow << kv.second;
        l.set.push_back({kv.first.as<std::string>(), e.c_str()});
      }
    }
    p.logs.push_back(l);
  }
}

// drive: the logged signals fed into the model as profiles.
void ReadDrives(const YAML::Node& doc, const std::string& path, FitProblem* out) {
  FitProblem& p = *out;
  const YAML::Node drive = List(doc, "drive", path, false);
  for (std::size_t i = 0; i < drive.size(); ++i) {
    const std::string w = Item(path, "drive", i);
    const YAML::Node& n = drive[i];
    if (!n.IsMap()) throw InputError(w + ": expected {signal: ..., profile: ...}");
    CheckKeys(n, w, {"signal", "profile", "tolerance", "max_knots", "median_samples"});
    FitDriveSpec d;
    d.signal = ReadText(n, "signal", w);
    d.profile = ReadText(n, "profile", w);
    if (n["tolerance"] && n["tolerance"].IsScalar() && n["tolerance"].Scalar() == "auto")
      d.tolerance = -1.0;  // from the signal's own scatter (calib/resample.h: DriveKnots)
    else
      d.tolerance = ReadNumberOr(n, "tolerance", w, 0.0, 1e9, 0.0);
    d.max_knots = ReadIntOr(n, "max_knots", w, 0, 100000, d.max_knots);
    d.median_samples = ReadIntOr(n, "median_samples", w, 1, 101, 1);
    if (d.median_samples % 2 == 0)
      throw InputError(KeyWhere(w, "median_samples") + ": must be odd (1, 3, 5, ...)");
    p.drive.push_back(d);
  }
}

// fit: the logged signals compared with the model's, each with its σ or weight.
void ReadFitSignals(const YAML::Node& doc, const std::string& path, FitProblem* out) {
  FitProblem& p = *out;
  const YAML::Node fit = List(doc, "fit", path, true);
  for (std::size_t i = 0; i < fit.size(); ++i) {
    const std::string w = Item(path, "fit", i);
    const YAML::Node& n = fit[i];
    if (!n.IsMap()) throw InputError(w + ": expected {signal: ..., sigma: ...}");
    CheckKeys(n, w, {"signal", "sigma", "weight"});
    FitSignalSpec s;
    s.signal = ReadText(n, "signal", w);
    if (n["sigma"] && n["weight"])
      throw InputError(w + ": give sigma or weight, not both (weight = 1/sigma)");
    if (n["sigma"]) {
      s.sigma = ReadNumber(n, "sigma", w, 1e-12, 1e12);
      s.weight = 1.0 / s.sigma;
    } else if (n["weight"]) {
      s.weight = ReadNumber(n, "weight", w, 1e-12, 1e12);
      s.sigma = 1.0 / s.weight;
    } else {
      throw InputError(w + ": sigma: missing; give the signal's noise σ (in its unit) or a weight");
    }
    for (const FitDriveSpec& d : p.drive)
      if (d.signal == s.signal)
        throw InputError(KeyWhere(w, "signal") + ": '" + s.signal +
                         "' also drives the model (drive:); a signal cannot do both");
    p.fit.push_back(s);
  }
}

// parameters: the free parameters (bounds, initial value, scale, per_log, offsets).
void ReadParameters(const YAML::Node& doc, const std::string& path, FitProblem* out) {
  FitProblem& p = *out;
  const YAML::Node params = List(doc, "parameters", path, true);
  for (std::size_t i = 0; i < params.size(); ++i) {
    const std::string w = Item(path, "parameters", i);
    const YAML::Node& n = params[i];
    if (!n.IsMap()) throw InputError(w + ": expected {name: ..., initial: ..., lower: ..., upper: ...}");
    CheckKeys(n, w, {"name", "initial", "lower", "upper", "scale", "per_log"});
    FitParameterSpec f;
    f.name = ReadText(n, "name", w);
    f.lower = ReadNumber(n, "lower", w, -1e15, 1e15);
    f.upper = ReadNumber(n, "upper", w, -1e15, 1e15);
    f.initial = ReadNumber(n, "initial", w, -1e15, 1e15);
    f.scale = ReadNumberOr(n, "scale", w, 0.0, 1e15, 0.0);
    f.per_log = ReadFlagOr(n, "per_log", w, false);
    if (!(f.lower < f.upper))
      throw InputError(KeyWhere(w, "upper") + ": " + FormatNumber(f.upper) +
                       " must be above lower " + FormatNumber(f.lower));
    if (f.initial < f.lower || f.initial > f.upper)
      throw InputError(KeyWhere(w, "initial") + ": " + FormatNumber(f.initial) +
                       " is outside [lower, upper] = " + RangeText(f.lower, f.upper, ""));
    for (const FitParameterSpec& o : p.parameters)
      if (o.name == f.name)
        throw InputError(KeyWhere(w, "name") + ": '" + f.name + "' is listed twice");
    if (f.is_offset()) {
      bool fitted = false;
      for (const FitSignalSpec& s : p.fit) fitted = fitted || s.signal == f.offset_signal();
      if (!fitted) {
        std::vector<std::string> listed;
        for (const FitSignalSpec& s : p.fit) listed.push_back(s.signal);
        throw InputError(KeyWhere(w, "name") + ": '" + f.name + "': the offset of signal '" +
                         f.offset_signal() + "', which fit: does not list" +
                         DidYouMean(f.offset_signal(), listed) +
                         (listed.empty() ? std::string("; fit: is empty")
                                         : "; fit: lists " + JoinList(listed)) +
                         " (an offset needs its signal in fit:)");
      }
    }
    if (f.scale == 0.0)
      f.scale = f.initial != 0.0 ? std::abs(f.initial) : 0.1 * (f.upper - f.lower);
    p.parameters.push_back(f);
  }
}

// loss: the robust loss and its scale in σ.
void ReadLoss(const YAML::Node& doc, const std::string& path, FitProblem* out) {
  FitProblem& p = *out;
  if (doc["loss"]) {
    const YAML::Node& n = doc["loss"];
    const std::string w = KeyWhere(path, "loss");
    if (!n.IsMap()) throw InputError(w + ": expected {kind: huber, scale: 3}");
    CheckKeys(n, w, {"kind", "scale"});
    p.loss.kind = ReadTextOr(n, "kind", w, "squared");
    if (p.loss.kind != "squared" && p.loss.kind != "huber" && p.loss.kind != "cauchy" &&
        p.loss.kind != "soft_l1")
      throw InputError(KeyWhere(w, "kind") + ": '" + p.loss.kind +
                       "' is not a loss; allowed: squared, huber, cauchy, soft_l1");
    p.loss.scale = ReadNumberOr(n, "scale", w, 1e-6, 1e6, p.loss.scale);
  }
}

// solver: Ceres' budget and tolerances, threads, multistart, Jacobians, continuation.
void ReadSolver(const YAML::Node& doc, const std::string& path, FitProblem* out) {
  FitProblem& p = *out;
  if (doc["solver"]) {
    const YAML::Node& n = doc["solver"];
    const std::string w = KeyWhere(path, "solver");
    if (!n.IsMap()) throw InputError(w + ": expected a map of solver options");
    CheckKeys(n, w, {"max_iterations", "function_tolerance", "parameter_tolerance",
                     "gradient_tolerance", "threads", "fd_step", "progress", "multistart",
                     "screen_iterations", "jacobian", "jacobian_rtol", "unseen_fraction",
                     "continuation", "continuation_windows", "basin_s2"});
    FitSolverSpec& s = p.solver;
    s.max_iterations = ReadIntOr(n, "max_iterations", w, 0, 10000, s.max_iterations);
    s.function_tolerance = ReadNumberOr(n, "function_tolerance", w, 0.0, 1.0, s.function_tolerance);
    s.parameter_tolerance = ReadNumberOr(n, "parameter_tolerance", w, 0.0, 1.0, s.parameter_tolerance);
    s.gradient_tolerance = ReadNumberOr(n, "gradient_tolerance", w, 0.0, 1.0, s.gradient_tolerance);
    s.threads = ReadIntOr(n, "threads", w, 0, 1024, s.threads);
    s.fd_step = ReadNumberOr(n, "fd_step", w, 1e-8, 0.1, s.fd_step);
    s.progress = ReadFlagOr(n, "progress", w, s.progress);
    s.multistart = ReadIntOr(n, "multistart", w, 1, 1000, s.multistart);
    s.screen_iterations = ReadIntOr(n, "screen_iterations", w, 1, 10000, s.screen_iterations);
    s.jacobian = ReadTextOr(n, "jacobian", w, s.jacobian);
    if (s.jacobian != "exact" && s.jacobian != "central")
      throw InputError(KeyWhere(w, "jacobian") + ": '" + s.jacobian +
                       "' is not a Jacobian source; allowed: exact, central");
    s.jacobian_rtol = ReadNumberOr(n, "jacobian_rtol", w, 1e-13, 1e-4, s.jacobian_rtol);
    s.unseen_fraction = ReadNumberOr(n, "unseen_fraction", w, 0.0, 0.1, s.unseen_fraction);
    s.continuation = ReadTextOr(n, "continuation", w, s.continuation);
    if (s.continuation != "auto" && s.continuation != "on" && s.continuation != "off")
      throw InputError(KeyWhere(w, "continuation") + ": '" + s.continuation +
                       "' is not allowed; allowed: auto, on, off");
    if (n["continuation_windows"]) {
      const std::string cw = KeyWhere(w, "continuation_windows");
      const YAML::Node& c = n["continuation_windows"];
      if (!c.IsSequence() || c.size() == 0)
        throw InputError(cw + ": expected a non-empty list of window fractions in (0, 1), "
                         "increasing (the whole window is always the last stage)");
      s.continuation_windows.clear();
      for (std::size_t i = 0; i < c.size(); ++i) {
        double f = 0.0;
        try {
          f = c[i].as<double>();
        } catch (const YAML::Exception&) {
          throw InputError(cw + "[" + std::to_string(i) + "]: expected a number in (0, 1)");
        }
        if (!(f > 0.0 && f < 1.0) || (!s.continuation_windows.empty() && !(f > s.continuation_windows.back())))
          throw InputError(cw + "[" + std::to_string(i) + "]: " + FormatNumber(f) +
                           ": fractions must lie in (0, 1) and increase");
        s.continuation_windows.push_back(f);
      }
    }
    s.basin_s2 = ReadNumberOr(n, "basin_s2", w, 1.0, 1e6, s.basin_s2);
  }
}

}  // namespace

FitProblem LoadFitProblem(const std::string& path) {
  const YAML::Node doc = LoadYamlDoc(path);
  if (!doc.IsMap()) throw InputError(path + ": expected a map (a fit problem)");
  CheckKeys(doc, path, {"name", "scenario", "sample_rate_Hz", "rtol", "logs", "drive", "fit",
                        "parameters", "loss", "solver", "correlation_warning"});
  FitProblem p;
  p.file = path;
  p.name = ReadTextOr(doc, "name", path, std::filesystem::path(path).stem().string());
  p.scenario_ref = ReadText(doc, "scenario", path);
  p.scenario = ExistingFile(doc, "scenario", path, path);
  p.sample_rate = ReadNumberOr(doc, "sample_rate_Hz", path, 1.0, 1e5, p.sample_rate);
  p.rtol = ReadNumberOr(doc, "rtol", path, 1e-12, 1e-2, 0.0);
  p.correlation_warning = ReadNumberOr(doc, "correlation_warning", path, 0.5, 1.0, 0.95);
  ReadLogs(doc, path, &p);
  ReadDrives(doc, path, &p);
  ReadFitSignals(doc, path, &p);
  ReadParameters(doc, path, &p);
  ReadLoss(doc, path, &p);
  ReadSolver(doc, path, &p);
  return p;
}

}  // namespace wedgeshift
