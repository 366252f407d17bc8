#include "studies/study_spec.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "io/input_file.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {
namespace {

// Messages read "<file>: <key path>: <problem>".
struct Ctx {
  const std::string* file;
  std::string key;
  Ctx Sub(const std::string& k) const { return Ctx{file, JoinKey(key, k)}; }
  Ctx At(std::size_t i) const { return Ctx{file, IndexKey(key, i)}; }
  [[noreturn]] void Fail(const std::string& problem) const {
    throw InputError(*file + (key.empty() ? "" : ": " + key) + ": " + problem);
  }
};

void CheckKeys(const YAML::Node& n, const Ctx& c, const std::vector<std::string>& allowed) {
  if (!n.IsMap()) c.Fail("must be a mapping with keys " + JoinList(allowed));
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const std::string& a : allowed) ok = ok || a == k;
    if (!ok)
      c.Sub(k).Fail("unknown key" + DidYouMean(k, allowed) + "; allowed: " + JoinList(allowed));
  }
}

YAML::Node Required(const YAML::Node& n, const Ctx& c, const std::string& key) {
  const YAML::Node v = n[key];
  if (!v) c.Sub(key).Fail("missing (required)");
  return v;
}

std::string Str(const YAML::Node& n, const Ctx& c) {
  if (!n.IsScalar()) c.Fail("must be a single word or text");
  return n.as<std::string>();
}

double Num(const YAML::Node& n, const Ctx& c) {
  if (!n.IsScalar()) c.Fail("must be a number");
  const std::string s = n.as<std::string>();
  std::istringstream in(s);
  double v = 0;
  in >> v;
  if (in.fail() || !in.eof() || !std::isfinite(v)) c.Fail("'" + s + "' is not a number");
  return v;
}

long Int(const YAML::Node& n, const Ctx& c, long lo, long hi) {
  const double v = Num(n, c);
  if (v != std::floor(v) || v < lo || v > hi)
    c.Fail(FormatNumber(v) + " is not an integer in [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "]");
  return static_cast<long>(v);
}

bool Bool(const YAML::Node& n, const Ctx& c) {
  const std::string s = Str(n, c);
  if (s == "true") return true;
  if (s == "false") return false;
  c.Fail("'" + s + "' is not true or false");
}

std::string OneOf(const YAML::Node& n, const Ctx& c, const std::vector<std::string>& allowed) {
  const std::string s = Str(n, c);
  for (const std::string& a : allowed)
    if (a == s) return s;
  c.Fail("'" + s + "' is not allowed" + DidYouMean(s, allowed) + "; allowed: " + JoinList(allowed));
}

std::vector<std::string> StrList(const YAML::Node& n, const Ctx& c) {
  std::vector<std::string> out;
  if (n.IsScalar()) return {Str(n, c)};
  if (!n.IsSequence() || n.size() == 0) c.Fail("must be a non-empty list");
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(Str(n[i], c.At(i)));
  return out;
}

bool IsIdentifier(const std::string& s) {
  if (s.empty()) return false;
  for (char ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' || ch == '[' ||
          ch == ']'))
      return false;
  return true;
}

StudyScenario ReadScenario(const YAML::Node& n, const Ctx& c) {
  StudyScenario s;
  if (n.IsScalar()) {
    s.file = Str(n, c);
  } else {
    CheckKeys(n, c, {"label", "file", "set"});
    s.file = Str(Required(n, c, "file"), c.Sub("file"));
    if (n["label"]) s.label = Str(n["label"], c.Sub("label"));
    if (const YAML::Node set = n["set"]) {
      if (!set.IsMap()) c.Sub("set").Fail("must be a mapping of parameter path: value");
      for (const auto& kv : set) {
        const std::string k = kv.first.as<std::string>();
        YAML::Emitter e;
        e << YAML::Flow << kv.second;
        s.sets.push_back(k + "=" + e.c_str());
      }
    }
  }
  if (s.label.empty()) {
    std::string base = s.file.substr(s.file.find_last_of('/') + 1);
    s.label = base.substr(0, base.find('.'));
  }
  if (!IsIdentifier(s.label) || s.label.find('.') != std::string::npos)
    c.Sub("label").Fail("'" + s.label + "' must be letters, digits and _ only");
  return s;
}

StudyVariable ReadVariable(const YAML::Node& n, const Ctx& c) {
  StudyVariable v;
  CheckKeys(n, c, {"name", "path", "paths", "apply", "range", "levels", "distribution", "integer"});
  v.name = Str(Required(n, c, "name"), c.Sub("name"));
  if (!IsIdentifier(v.name)) c.Sub("name").Fail("'" + v.name + "' must be letters, digits and _");
  if (n["path"] && n["paths"]) c.Sub("paths").Fail("give path or paths, not both");
  if (n["path"]) v.paths = {Str(n["path"], c.Sub("path"))};
  else v.paths = StrList(Required(n, c, "paths"), c.Sub("paths"));
  for (std::size_t i = 0; i < v.paths.size(); ++i) {
    try {
      SplitParameterPath(v.paths[i]);
    } catch (const InputError& e) {
      c.Sub("paths").At(i).Fail(e.what());
    }
  }
  if (n["apply"]) v.apply = OneOf(n["apply"], c.Sub("apply"), {"value", "factor"});
  if (n["integer"]) v.integer = Bool(n["integer"], c.Sub("integer"));
  const int count = (n["range"] ? 1 : 0) + (n["levels"] ? 1 : 0) + (n["distribution"] ? 1 : 0);
  if (count != 1) c.Fail("give exactly one of range, levels, distribution");
  if (const YAML::Node r = n["range"]) {
    const Ctx rc = c.Sub("range");
    CheckKeys(r, rc, {"min", "max", "scale"});
    v.kind = "range";
    v.min = Num(Required(r, rc, "min"), rc.Sub("min"));
    v.max = Num(Required(r, rc, "max"), rc.Sub("max"));
    if (r["scale"]) v.scale = OneOf(r["scale"], rc.Sub("scale"), {"linear", "log"});
    if (!(v.max > v.min)) rc.Sub("max").Fail(FormatNumber(v.max) + " must exceed min " + FormatNumber(v.min));
    if (v.scale == "log" && v.min <= 0) rc.Sub("min").Fail("must be > 0 for scale: log");
  }
  if (const YAML::Node l = n["levels"]) {
    const Ctx lc = c.Sub("levels");
    v.kind = "levels";
    if (!l.IsSequence() || l.size() == 0) lc.Fail("must be a non-empty list of numbers");
    for (std::size_t i = 0; i < l.size(); ++i) v.levels.push_back(Num(l[i], lc.At(i)));
    for (std::size_t i = 0; i < v.levels.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (v.levels[i] == v.levels[j]) lc.At(i).Fail(FormatNumber(v.levels[i]) + " repeats levels[" + std::to_string(j) + "]");
    if (v.integer)
      for (std::size_t i = 0; i < v.levels.size(); ++i)
        if (v.levels[i] != std::floor(v.levels[i])) lc.At(i).Fail("must be an integer (integer: true)");
  } else if (v.integer) {
    c.Sub("integer").Fail("integer: true needs levels");
  }
  if (const YAML::Node d = n["distribution"]) {
    const Ctx dc = c.Sub("distribution");
    CheckKeys(d, dc, {"kind", "min", "max", "mean", "sd"});
    v.kind = "distribution";
    v.distribution = OneOf(Required(d, dc, "kind"), dc.Sub("kind"), {"uniform", "normal", "truncated_normal"});
    if (v.distribution == "uniform") {
      for (const char* k : {"mean", "sd"})
        if (d[k]) dc.Sub(k).Fail("not used by kind: uniform (give min and max)");
      v.min = Num(Required(d, dc, "min"), dc.Sub("min"));
      v.max = Num(Required(d, dc, "max"), dc.Sub("max"));
    } else {
      v.mean = Num(Required(d, dc, "mean"), dc.Sub("mean"));
      v.sd = Num(Required(d, dc, "sd"), dc.Sub("sd"));
      if (!(v.sd > 0)) dc.Sub("sd").Fail("must be > 0");
      if (v.distribution == "normal") {
        for (const char* k : {"min", "max"})
          if (d[k]) dc.Sub(k).Fail("not used by kind: normal (use truncated_normal)");
      } else {
        v.min = Num(Required(d, dc, "min"), dc.Sub("min"));
        v.max = Num(Required(d, dc, "max"), dc.Sub("max"));
      }
    }
    if (v.distribution != "normal" && !(v.max > v.min))
      dc.Sub("max").Fail(FormatNumber(v.max) + " must exceed min " + FormatNumber(v.min));
  }
  return v;
}

// The design's size before it is built (issue 21 §3): a grid's product of levels or a
// sampler's point count far beyond what a study can evaluate is refused here, naming the keys,
// instead of a bad_alloc (or a minute of silence) in BuildDesign.
void CheckDesignSize(const StudySpec& spec, const Ctx& c) {
  const StudySampler& s = spec.sampler;
  const SamplerKind& kind = *FindSamplerKind(s.kind);  // ReadSampler checked the name
  std::string how = "sampler.points = " + std::to_string(s.points);
  const double points = kind.size(s, SamplerGridOf(spec), &how);
  if (points > static_cast<double>(kMaxStudyPoints))
    c.Fail("the design has " + FormatRounded(points) + " points (" + how +
           "), above the limit of " + std::to_string(kMaxStudyPoints) +
           " points a study may hold; use fewer levels or points");
  if (kind.check) {
    const std::pair<std::string, std::string> bad = kind.check(s);
    if (!bad.first.empty()) c.Sub(bad.first).Fail(bad.second);
  }
}

// The options every kind may read, in the registry's order (the first error is the first
// option's); an option the kind does not read is an error naming the kinds that do.
StudySampler ReadSampler(const YAML::Node& n, const Ctx& c) {
  StudySampler s;
  std::vector<std::string> keys = {"kind"};
  for (const SamplerOption& o : SamplerOptions()) keys.push_back(o.key);
  CheckKeys(n, c, keys);
  s.kind = OneOf(Required(n, c, "kind"), c.Sub("kind"), SamplerKindNames());
  const SamplerKind& kind = *FindSamplerKind(s.kind);
  for (const SamplerOption& o : SamplerOptions()) {
    const Ctx k = c.Sub(o.key);
    if (!kind.Uses(o.key)) {
      if (n[o.key])
        k.Fail("not used by kind: " + s.kind + " (" +
               (o.required ? kind.without_points
                           : "only by " + JoinList(SamplerKindsUsing(o.key))) +
               ")");
      continue;
    }
    if (!o.required && !n[o.key]) continue;
    const YAML::Node v = o.required ? Required(n, c, o.key) : n[o.key];
    const long value = o.boolean ? (Bool(v, k) ? 1 : 0) : Int(v, k, o.min, o.max);
    if (o.check) {
      const std::string bad = o.check(value);
      if (!bad.empty()) k.Fail(bad);
    }
    o.set(&s, value);
  }
  return s;
}

}  // namespace

SamplerGrid SamplerGridOf(const StudySpec& spec) {
  SamplerGrid g;
  for (const StudyVariable& v : spec.variables) {
    g.levels.push_back(v.kind == "levels" ? static_cast<int>(v.levels.size()) : 0);
    g.endpoints.push_back(v.kind == "range");
  }
  return g;
}

std::vector<std::string> StudySpec::OutputColumns() const {
  std::vector<std::string> out;
  for (const StudyScenario& s : scenarios)
    for (const std::string& o : outputs) out.push_back(s.label + "." + o);
  if (calibration.enabled)
    for (const StudyScenario& s : scenarios)
      for (const std::string& o : StudyCalibration::OutputNames()) out.push_back(s.label + "." + o);
  return out;
}

std::vector<std::string> StudyCalibration::OutputNames() {
  // Objective at the optimum and at the problem's initial calibration (dimensionless, the
  // problem file's weighted sum), simulations spent, 1 when a feasible calibration was found.
  // status_code: 1 the solver converged, 0 it stopped at the evaluation cap, -1 it failed.
  return {"calibration.objective", "calibration.objective_initial", "calibration.evaluations",
          "calibration.feasible", "calibration.status_code"};
}

std::vector<std::string> StudySpec::InputColumns() const {
  std::vector<std::string> out;
  for (const StudyVariable& v : variables) out.push_back(v.name);
  return out;
}

StudySpec ParseStudyText(const std::string& text, const std::string& file) {
  StudySpec spec;
  spec.file = file;
  spec.text = text;
  const std::size_t slash = file.find_last_of('/');
  spec.dir = slash == std::string::npos ? "" : file.substr(0, slash);
  const Ctx root{&spec.file, ""};
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file + ": line " + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  CheckKeys(doc, root, {"name", "scenarios", "variables", "sampler", "outputs", "statics_mu_factor",
                        "objectives", "constraints", "calibration"});
  spec.name = Str(Required(doc, root, "name"), root.Sub("name"));

  const YAML::Node sc = Required(doc, root, "scenarios");
  if (!sc.IsSequence() || sc.size() == 0) root.Sub("scenarios").Fail("must be a non-empty list");
  std::set<std::string> labels;
  for (std::size_t i = 0; i < sc.size(); ++i) {
    spec.scenarios.push_back(ReadScenario(sc[i], root.Sub("scenarios").At(i)));
    if (!labels.insert(spec.scenarios.back().label).second)
      root.Sub("scenarios").At(i).Sub("label").Fail("'" + spec.scenarios.back().label +
                                                    "' is used twice; give each scenario its own label");
  }

  const YAML::Node vars = Required(doc, root, "variables");
  if (!vars.IsSequence() || vars.size() == 0) root.Sub("variables").Fail("must be a non-empty list");
  std::set<std::string> names;
  for (std::size_t i = 0; i < vars.size(); ++i) {
    spec.variables.push_back(ReadVariable(vars[i], root.Sub("variables").At(i)));
    if (!names.insert(spec.variables.back().name).second)
      root.Sub("variables").At(i).Sub("name").Fail("'" + spec.variables.back().name + "' is used twice");
  }

  spec.sampler = ReadSampler(Required(doc, root, "sampler"), root.Sub("sampler"));
  const int max_dims = FindSamplerKind(spec.sampler.kind)->max_dims;
  if (max_dims > 0 && spec.variables.size() > static_cast<std::size_t>(max_dims))
    root.Sub("variables").Fail(spec.sampler.kind + " supports at most " +
                               std::to_string(max_dims) + " variables (" +
                               std::to_string(spec.variables.size()) + " given)");
  CheckDesignSize(spec, root.Sub("sampler"));

  spec.outputs = StrList(Required(doc, root, "outputs"), root.Sub("outputs"));
  for (std::size_t i = 0; i < spec.outputs.size(); ++i) {
    if (!IsIdentifier(spec.outputs[i]))
      root.Sub("outputs").At(i).Fail("'" + spec.outputs[i] + "' is not a metric name");
    for (std::size_t j = 0; j < i; ++j)
      if (spec.outputs[i] == spec.outputs[j]) root.Sub("outputs").At(i).Fail("repeats outputs[" + std::to_string(j) + "]");
  }
  if (doc["statics_mu_factor"]) {
    spec.statics_mu_factor = Num(doc["statics_mu_factor"], root.Sub("statics_mu_factor"));
    if (!(spec.statics_mu_factor > 0 && spec.statics_mu_factor <= 10))
      root.Sub("statics_mu_factor").Fail("must be in (0, 10]");
  }

  if (const YAML::Node cal = doc["calibration"]) {
    const Ctx c = root.Sub("calibration");
    CheckKeys(cal, c, {"problem", "solver", "max_evaluations"});
    spec.calibration.enabled = true;
    spec.calibration.problem = Str(Required(cal, c, "problem"), c.Sub("problem"));
    if (cal["solver"]) spec.calibration.solver = Str(cal["solver"], c.Sub("solver"));
    if (cal["max_evaluations"])
      spec.calibration.max_evaluations =
          static_cast<int>(Int(cal["max_evaluations"], c.Sub("max_evaluations"), 1, 1000000));
  }
  const std::vector<std::string> columns = spec.OutputColumns();
  auto check_column = [&](const std::string& col, const Ctx& c) {
    for (const std::string& k : columns)
      if (k == col) return;
    c.Fail("'" + col + "' is not an output column" + DidYouMean(col, columns) +
           "; columns are <scenario label>.<output>");
  };
  if (const YAML::Node obj = doc["objectives"]) {
    const Ctx oc = root.Sub("objectives");
    if (!obj.IsSequence()) oc.Fail("must be a list of {output, sense}");
    for (std::size_t i = 0; i < obj.size(); ++i) {
      const Ctx c = oc.At(i);
      CheckKeys(obj[i], c, {"output", "sense"});
      StudyObjective o;
      o.output = Str(Required(obj[i], c, "output"), c.Sub("output"));
      check_column(o.output, c.Sub("output"));
      o.sense = OneOf(Required(obj[i], c, "sense"), c.Sub("sense"), {"min", "max"});
      spec.objectives.push_back(o);
    }
  }
  if (const YAML::Node con = doc["constraints"]) {
    const Ctx cc = root.Sub("constraints");
    if (!con.IsSequence()) cc.Fail("must be a list of {output, min and/or max}");
    for (std::size_t i = 0; i < con.size(); ++i) {
      const Ctx c = cc.At(i);
      CheckKeys(con[i], c, {"output", "min", "max"});
      StudyConstraint k;
      k.output = Str(Required(con[i], c, "output"), c.Sub("output"));
      check_column(k.output, c.Sub("output"));
      if (con[i]["min"]) { k.has_min = true; k.min = Num(con[i]["min"], c.Sub("min")); }
      if (con[i]["max"]) { k.has_max = true; k.max = Num(con[i]["max"], c.Sub("max")); }
      if (!k.has_min && !k.has_max) c.Fail("give min and/or max");
      spec.constraints.push_back(k);
    }
  }
  return spec;
}

StudySpec LoadStudyFile(const std::string& path) {
  return ParseStudyText(ReadInputFile(path, "a study file (YAML)"), path);
}

}  // namespace wedgeshift
