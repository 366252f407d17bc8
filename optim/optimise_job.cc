#include "optim/optimise_job.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "optim/optimise_report.h"
#include "io/atomic_dir.h"
#include "io/run_output.h"
#include "io/output_files.h"
#include "io/progress.h"
#include "io/yaml_archive.h"
#include "core/common/error.h"
#include "core/common/parallel_for.h"
#include "core/common/parameter_path.h"
#include "optim/dcm.h"
#include "optim/shift_problem.h"
#include "optim/solver.h"

namespace wedgeshift {
namespace {

std::string Num(double v) { return FormatNumber(v); }

// The progress detail of an iteration (the count, rate and ETA are the evaluations').
std::string IterationDetail(const HistoryRow& r) {
  std::ostringstream o;
  o << "start " << r.start << ", iteration " << r.iteration;
  if (r.exact_gradients > 0)
    o << ", " << r.exact_gradients << " exact gradients"
      << (r.fd_fallbacks > 0 ? " (" + std::to_string(r.fd_fallbacks) + " by differences)" : "");
  o << ", objective "
    << std::setprecision(6) << r.objective << ", violation " << std::setprecision(3)
    << r.max_violation << ", best feasible " << std::setprecision(6) << r.best_feasible;
  return o.str();
}

nlohmann::ordered_json MetricsOf(const ShiftProblem::Detail& d) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const Metric& m : d.metrics)
    if (m.key.rfind("shift.", 0) == 0) j[m.key] = m.value;
  return j;
}

nlohmann::ordered_json PointJson(const ShiftProblem& p, const std::vector<double>& x,
                                 const PointValue& v, std::vector<ShiftProblem::Detail>* details) {
  using nlohmann::ordered_json;
  ordered_json j;
  ordered_json vars = ordered_json::object();
  const auto names = p.variable_names();
  for (std::size_t i = 0; i < x.size(); ++i) vars[names[i]] = x[i];
  j["variables"] = vars;
  j["evaluated"] = v.ok;
  if (!v.ok) j["reason"] = v.reason;
  if (v.ok) j["objective"] = v.f;
  ordered_json cons = ordered_json::array();
  const auto cn = p.constraint_names();
  for (std::size_t c = 0; c < cn.size(); ++c) {
    ordered_json e{{"constraint", cn[c]}};
    if (v.ok) {
      e["scaled_value"] = v.g[c];
      e["satisfied"] = v.g[c] <= 1e-6;
    }
    cons.push_back(e);
  }
  j["constraints"] = cons;
  ordered_json pts = ordered_json::object();
  details->clear();
  for (std::size_t k = 0; k < p.num_points(); ++k) {
    details->push_back(p.DetailAt(x, k));
    ordered_json pj;
    if (!details->back().error.empty()) pj["error"] = details->back().error;
    pj["metrics"] = MetricsOf(details->back());
    pts[p.point_name(k)] = pj;
  }
  j["operating_points"] = pts;
  return j;
}

// A driveline's calibration.yaml: its clutches (their normal-force signals are the shift), or
// with driveline.shift.calibration that shift file (as a powertrain's).
struct DrivelineCalibration {
  std::vector<DrivelineClutch> clutches;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(NestedList<DrivelineClutch>{"clutches", &clutches, "the driveline's clutches"});
  }
};
}  // namespace

std::vector<std::string> OptimiseFolderFiles(const ShiftProblem& problem) {
  std::vector<std::string> f = {"calibration.yaml", "scenario.yaml", "calibration.dcm",
                                "history.csv",      "summary.json",  "report.html",
                                "evaluations.csv",  "runs/"};
  // A driveline's calibration is its clutches' normal-force signals, not a powertrain shift's
  // maps: no DCM export.
  if (problem.scenario_kind() == "driveline") f.erase(f.begin() + 2);
  for (std::size_t k = 1; k < problem.num_points(); ++k)
    f.push_back("scenario_" + problem.point_name(k) + ".yaml");
  return f;
}

bool ShiftOptimisationOptions::Validate(std::string* error) const {
  const auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (problem.empty()) return fail("problem: no problem file given");
  if (jobs < 0 || jobs > 1024) return fail("jobs " + std::to_string(jobs) + ": allowed 0 (every core) to 1024");
  if (max_evaluations < 0) return fail("max_evaluations " + std::to_string(max_evaluations) + ": allowed 0 (the problem file's) or more");
  if (starts < 0 || starts > 1000) return fail("starts " + std::to_string(starts) + ": allowed 0 (the problem file's) to 1000");
  return true;
}

std::string ShiftOptimisationSummary::BriefReport() const {
  const OptimResult& r = result;
  std::ostringstream line;
  line << name << ": " << (r.feasible ? "feasible" : "NO FEASIBLE POINT") << ", objective "
       << std::setprecision(6) << (r.value0.ok ? r.value0.f : NAN) << " -> "
       << (r.value.ok ? r.value.f : NAN) << ", " << r.evaluations << " evaluations"
       << (r.exact_gradients > 0 ? " + " + std::to_string(r.exact_gradients) + " exact gradients"
                                 : std::string())
       << ", "
       << std::setprecision(3) << r.wall_time_s << " s, " << r.status << " -> " << dir << "/\n";
  return line.str();
}

ShiftOptimisationSummary RunShiftOptimisation(const ShiftOptimisationOptions& args,
                                              const JobObserver& observer) {
  {
    std::string why;
    if (!args.Validate(&why)) throw InputError("optimise: " + why);
  }
  ProblemFile pf = LoadProblemFile(args.problem);
  OptimOptions o = OptimOptionsOf(pf.solver);  // solver.local: checked by LoadProblemFile
  if (!args.solver.empty()) o.solver = args.solver;
  CheckSolverName(o.solver, args.solver.empty() ? args.problem + ": solver.name" : "--solver");
  if (args.samples > 0) o.samples = static_cast<std::size_t>(args.samples);
  if (args.max_evaluations > 0) o.max_evaluations = static_cast<std::size_t>(args.max_evaluations);
  if (!args.gradients.empty()) o.gradients = args.gradients;
  CheckGradientMode(o.gradients);  // before any simulation: a one-line error naming the flag
  if (args.starts > 0) o.starts = static_cast<std::size_t>(args.starts);
  const std::size_t jobs = ThreadCount(args.jobs);
  const std::string dir = args.out_dir.empty() ? "runs/optim/" + pf.name : args.out_dir;

  ShiftProblem problem(pf, args.problem, jobs);
  // A model without sensitivities (kind: driveline): a solver that takes exact gradients is
  // refused before any simulation, naming the key; auto runs its derivative-free stages
  // (sample, local, restart) and skips its exact-gradient stage, and says so.
  if (!problem.HasGradients()) {
    const bool takes_gradients = SolverTakesGradients(o.solver);
    const std::string key = args.gradients.empty() ? args.problem + ": solver.gradients = exact"
                                                   : std::string("--gradients = exact");
    if (takes_gradients && o.gradients == "exact")
      throw InputError(key + ": " + problem.gradients_off_reason() + "; " + o.solver +
                       " cannot have them: give gradients: finite_difference "
                       "(--gradients finite_difference) or solver auto");
    const std::string note = SolverNoteWithoutGradients(o.solver);
    if (!note.empty() && observer.message)
      observer.message(pf.name + ": " + problem.gradients_off_reason() + ": " + note + "\n");
  }
  // The launch shared: said here; where it is not (the usual case outside the launch
  // problems), summary.json's launch_not_shared_reason says why.
  if (observer.message && problem.launch_shared())
    observer.message(pf.name + ": launch shared: every evaluation goes on from the shift command "
                     "at t = " + FormatRounded(problem.launch_time_s()) + " s\n");
  // Lock and stage the folder before any simulation: a second writer is refused at once, and a
  // reader sees the previous complete folder until the new one replaces it as a whole.
  AtomicDir outdir(dir, OptimiseFolderFiles(problem));
  problem.CheckMetricNames();
  // The evaluation cache lives beside the folder (DIR.evaluations.csv, as design's
  // DIR.designs.sqlite), so a killed run keeps what it computed; DIR/evaluations.csv is its
  // published copy and seeds a missing cache. Rows are checksummed (optim/evaluation_cache.h).
  std::string norm = dir;
  while (norm.size() > 1 && norm.back() == '/') norm.pop_back();
  const std::string cache = norm + ".evaluations.csv";
  std::error_code ec;
  if (args.fresh) std::filesystem::remove(cache, ec);
  const std::size_t resumed =
      problem.UseCacheFile(cache, args.fresh ? std::string() : dir + "/evaluations.csv");
  if (resumed > 0 && observer.message)
    observer.message(pf.name + ": resuming from " + std::to_string(resumed) +
                     " cached evaluations in " + cache + "\n");
  if (problem.cache_rows_dropped() > 0 && observer.message)
    observer.message(pf.name + ": " + std::to_string(problem.cache_rows_dropped()) + " cache row" +
                     (problem.cache_rows_dropped() > 1 ? "s" : "") + " in " + cache +
                     " failed the checksum (torn or altered) and will be recomputed\n");

  // The budget: the ETA is an upper bound.
  const long budget = static_cast<long>(SolverBudget(o, problem.num_variables()));
  ProgressFn report_progress;
  HistoryRow last;
  if (observer.progress) {
    observer.progress({0, budget, 0, "", false});
    report_progress = [&](const HistoryRow& h) {
      last = h;
      observer.progress({static_cast<long>(h.evaluations + h.exact_gradients), budget, 0,
                         IterationDetail(h), false});
    };
  }
  OptimResult r;
  try {
    r = Optimise(&problem, o, report_progress);
  } catch (...) {
    if (!problem.cache_error().empty()) throw InputError(problem.cache_error());
    throw;
  }
  if (!problem.cache_error().empty()) throw InputError(problem.cache_error());  // nothing published
  if (observer.progress)
    observer.progress({static_cast<long>(r.evaluations + r.exact_gradients), budget, 0,
                       IterationDetail(last), true});

  // Outputs, from the best feasible point (or the least violation when none).
  const std::vector<double>& x = r.x.empty() ? r.x0 : r.x;
  const Scenario best = problem.ScenarioAt(x, 0);
  const bool driveline = problem.scenario_kind() == "driveline";
  if (driveline && best.driveline.shift.sequenced())  // the sequencer's shift file (issue 25)
    WriteYamlFile(outdir.Path("calibration.yaml"), best.driveline.shift.calibration);
  else if (driveline)
    WriteYamlFile(outdir.Path("calibration.yaml"), DrivelineCalibration{best.driveline.clutches});
  else
    WriteYamlFile(outdir.Path("calibration.yaml"), best.powertrain.shift);
  WriteYamlFile(outdir.Path("scenario.yaml"), best);
  for (std::size_t k = 1; k < problem.num_points(); ++k)
    WriteYamlFile(outdir.Path("scenario_" + problem.point_name(k) + ".yaml"), problem.ScenarioAt(x, k));
  if (!driveline) {
    DcmOptions dcm;
    dcm.comment = "wedgeshift optimise " + args.problem + " (" + r.solver + ")\n" +
                  "shift calibration " + best.powertrain.shift.name + ": status " + r.status +
                  (r.feasible ? "" : " -- NO FEASIBLE POINT");
    WriteTextFile(outdir.Path("calibration.dcm"), CalibrationDcm(best.powertrain.shift, dcm));
  }
  {
    std::ostringstream h;
    h << "start,iteration,evaluations,objective,max_violation,best_feasible_objective,wall_time_s,"
         "exact_gradients,fd_fallbacks\n";
    for (const HistoryRow& row : r.history)
      h << row.start << "," << row.iteration << "," << row.evaluations << "," << Num(row.objective)
        << "," << Num(row.max_violation) << "," << Num(row.best_feasible) << ","
        << Num(row.wall_time_s) << "," << row.exact_gradients << "," << row.fd_fallbacks << "\n";
    WriteTextFile(outdir.Path("history.csv"), h.str());
  }
  std::vector<ShiftProblem::Detail> before, after;
  nlohmann::ordered_json s;
  s["problem"] = args.problem;
  s["name"] = pf.name;
  s["solver"] = r.solver;
  s["status"] = r.status;
  s["feasible"] = r.feasible;
  if (!r.feasible) s["infeasible_reason"] = r.infeasible_reason;
  s["evaluations"] = r.evaluations;
  s["simulations_from_cache"] = problem.cache_hits();
  // Gradient cost (optim/solver.h): sensitivity runs and central-difference gradients.
  s["gradients"] = r.gradients;
  if (!problem.HasGradients()) s["exact_gradients_unavailable"] = problem.gradients_off_reason();
  s["exact_gradients"] = r.exact_gradients;
  s["fd_gradients"] = r.fd_gradients;
  s["fd_fallbacks"] = r.fd_fallbacks;
  if (!r.fallback_reason.empty()) s["fallback_reason"] = r.fallback_reason;
  // The launch shared (optim/launch_snapshot.h): the plain evaluations went on from the shift
  // command's snapshot (bit-identical to full runs), or why not.
  s["launch_shared"] = problem.launch_shared();
  if (problem.launch_shared()) {
    s["launch_time_s"] = problem.launch_time_s();
    s["launch_shared_by_sensitivity_runs"] = problem.launch_shared_by_gradients();
  }
  else
    s["launch_not_shared_reason"] = problem.launch_not_shared_reason();
  s["iterations"] = r.iterations;
  s["wall_time_s"] = r.wall_time_s;
  s["cpu_time_s"] = r.cpu_time_s;
  s["jobs"] = jobs;
  // Per stage (auto's sample / local / ipopt, or each start): its best point, cost and time.
  s["failed_starts"] = r.failed_starts;
  nlohmann::ordered_json stages = nlohmann::ordered_json::array();
  const auto vnames = problem.variable_names();
  for (const StageResult& st : r.stages) {
    nlohmann::ordered_json e;
    e["stage"] = st.name;
    e["start"] = st.start;
    e["method"] = st.method;
    e["status"] = st.status;
    e["evaluations"] = st.evaluations;
    e["exact_gradients"] = st.exact_gradients;
    e["wall_time_s"] = st.wall_time_s;
    e["cpu_time_s"] = st.cpu_time_s;
    e["feasible"] = st.feasible;
    if (st.value.ok) e["objective"] = st.value.f;
    if (!st.x.empty()) {
      nlohmann::ordered_json bx = nlohmann::ordered_json::object();
      for (std::size_t i = 0; i < st.x.size(); ++i) bx[vnames[i]] = st.x[i];
      e["best_point"] = bx;
    }
    stages.push_back(e);
  }
  s["stages"] = stages;
  s["objective_definition"] = "sum over operating points and terms of weight * metric / reference";
  s["before"] = PointJson(problem, r.x0, r.value0, &before);
  s["after"] = PointJson(problem, x, r.value, &after);
  ShiftOptimisationSummary oc;
  oc.summary_json = s.dump(2) + "\n";
  WriteTextFile(outdir.Path("summary.json"), oc.summary_json);
  WriteOptimiseReport(outdir.staging(), problem, before, after, r);

  // The cache's published copy (its rows sorted: the same file for any thread count, though
  // auto's parallel basins append in an interleaved order), then the whole folder in one step.
  problem.PublishCache(outdir.Path("evaluations.csv"));
  outdir.Commit();

  oc.name = pf.name;
  oc.dir = dir;
  oc.calibration = best.powertrain.shift;
  oc.result = r;
  oc.resumed_evaluations = resumed;
  return oc;
}

}  // namespace wedgeshift
