#include "design/design_problem.h"

#include <cmath>
#include <random>
#include <set>

#include "io/yaml_archive.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

const std::vector<std::string>& DesignMetricNames() {
  // shift_time_s: Σ over shifts of the aggregated shift time; electrical_energy_J: Σ over
  // shifts of the aggregated electrical energy of every actuator; calibration_objective: Σ of
  // the shifts' robust calibration objectives; negative_margin_rel: − the self-locking margin
  // (to minimise); self_locking_margin_rel: the margin itself (Pareto axis, report).
  static const std::vector<std::string> names = {"shift_time_s", "electrical_energy_J",
                                                 "calibration_objective", "negative_margin_rel",
                                                 "self_locking_margin_rel"};
  return names;
}

std::vector<FrictionCase> FrictionSection::Cases() const {
  if (!cases.empty()) return cases;
  std::vector<FrictionCase> out;
  if (sampled.samples > 0) {
    out.push_back(FrictionCase{});
    std::mt19937_64 rng(static_cast<std::uint64_t>(sampled.seed));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < sampled.samples; ++i) {
      FrictionCase c;
      c.mu_factor = 1.0 + sampled.spread * u(rng);
      out.push_back(c);
    }
    return out;
  }
  for (double f : {0.8, 1.0, 1.2}) {
    FrictionCase c;
    c.mu_factor = f;
    out.push_back(c);
  }
  return out;
}

DesignProblemFile LoadDesignProblemFile(const std::string& path) {
  DesignProblemFile pf;
  LoadYamlFile(path, &pf);
  auto where = [&](const std::string& key) { return path + ": " + key; };
  if (pf.variables.empty())  // nothing to choose: a "design" would only rerun the paper's
    throw InputError(where("variables") + ": an empty list; give at least one design variable "
                     "(e.g. {parameter: alpha_deg, lower: 7, upper: 14})");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < pf.variables.size(); ++i) {
    const DesignVariable& v = pf.variables[i];
    const std::string key = IndexKey("variables", i);
    if (!(v.lower < v.upper))
      throw InputError(where(key + ".lower") + ": " + FormatNumber(v.lower) +
                       " must be below upper " + FormatNumber(v.upper));
    if (v.integer && (v.lower != std::floor(v.lower) || v.upper != std::floor(v.upper)))
      throw InputError(where(key + ".lower") + ": an integer variable needs integer bounds, got [" +
                       FormatNumber(v.lower) + ", " + FormatNumber(v.upper) + "]");
    if (v.parameter.rfind("powertrain.", 0) == 0 || v.parameter.rfind("hardware.", 0) == 0)
      throw InputError(where(key + ".parameter") + ": '" + v.parameter +
                       "': give the key inside the dual-wedge hardware (e.g. alpha_deg, "
                       "clutch.N_interfaces); it is set on every wedge actuator of every shift");
    if (!seen.insert(v.parameter).second)
      throw InputError(where(key + ".parameter") + ": '" + v.parameter + "' is given twice");
  }
  if (pf.shifts.empty()) throw InputError(where("shifts") + ": at least one shift is needed");
  std::set<std::string> names;
  for (std::size_t i = 0; i < pf.shifts.size(); ++i) {
    const std::string& n = pf.shifts[i].name;
    if (n.empty() || n.find_first_of("/\\ ") != std::string::npos)
      throw InputError(where(IndexKey("shifts", i) + ".name") + ": '" + n +
                       "' must be a non-empty word without '/', '\\' or spaces (a folder name)");
    if (!names.insert(n).second)
      throw InputError(where(IndexKey("shifts", i) + ".name") + ": '" + n + "' is given twice");
  }
  const std::vector<std::string>& m = DesignMetricNames();
  if (pf.objective.empty()) throw InputError(where("objective") + ": at least one term is needed");
  for (std::size_t i = 0; i < pf.objective.size(); ++i) {
    const std::string& name = pf.objective[i].metric;
    bool known = false;
    for (const std::string& k : m) known = known || k == name;
    if (!known) {
      std::string list;
      for (const std::string& k : m) list += (list.empty() ? "" : ", ") + k;
      throw InputError(where(IndexKey("objective", i) + ".metric") + ": '" + name +
                       "' is not a design metric" + DidYouMean(name, m) + "; allowed: " + list);
    }
  }
  const FrictionSection& f = pf.friction;
  if (!f.cases.empty() && f.sampled.samples > 0)
    throw InputError(where("friction.sampled") +
                     ": give either friction.cases or friction.sampled, not both");
  return pf;
}

}  // namespace wedgeshift
