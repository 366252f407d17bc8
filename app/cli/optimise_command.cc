#include "app/cli/optimise_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/cli/optimise_batch.h"
#include "app/cli/optimise_report.h"
#include "app/cli/run_output.h"
#include "app/io/output_files.h"
#include "app/io/progress.h"
#include "app/io/yaml_archive.h"
#include "core/common/error.h"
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

}  // namespace

std::function<int()> AddOptimiseCommand(CLI::App& app) {
  auto args = std::make_shared<OptimiseArgs>();
  CLI::App* sub = app.add_subcommand(
      "optimise", "Optimise a shift calibration (problem file: data/optim/*.yaml); write "
                  "calibration.yaml, scenario.yaml, calibration.dcm, history.csv, summary.json, "
                  "report.html to --out");
  sub->add_option("PROBLEM", args->problem, "optimisation problem YAML (e.g. data/optim/upshift_1_2_slope_a.yaml)")
      ->required()->check(CLI::ExistingFile);
  sub->add_option("--out", args->out_dir, "output folder (default runs/optim/<problem name>)");
  sub->add_option("--solver", args->solver,
                  "auto (space-filling samples, local polish of the best basins, Ipopt where "
                  "differentiable), ipopt or nlopt:ALGORITHM (LN_BOBYQA, LN_COBYLA, LD_SLSQP, "
                  "LD_MMA, GN_ISRES, GN_DIRECT_L, ...); default: the problem file's solver.name "
                  "(auto without one)");
  sub->add_option("--jobs", args->jobs, "threads evaluating points in parallel (default: every core)")
      ->check(CLI::Range(1, 1024));
  sub->add_option("--max-evaluations", args->max_evaluations,
                  "simulations per start (default: the problem file's solver.max_evaluations)")
      ->check(CLI::Range(1, 10000000));
  sub->add_option("--starts", args->starts,
                  "multi-start count; auto: the distinct basins polished (default: solver.starts)")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--samples", args->samples,
                  "auto: points of the space-filling stage (default: solver.samples; 0 there: "
                  "12 per variable)")
      ->check(CLI::Range(1, 10000000));
  sub->add_option("--gradients", args->gradients,
                  "gradients for ipopt and the LD_ algorithms: exact (sensitivities; differences "
                  "where not differentiable) or finite_difference; default: solver.gradients");
  sub->add_flag("--fresh", args->fresh, "ignore DIR/evaluations.csv of an earlier run");
  return [sub, args]() { return *sub ? RunOptimise(*args, std::cout) : -1; };
}

OptimiseOutcome OptimiseOne(const OptimiseArgs& args, std::ostream& out, bool show_progress) {
  ProblemFile pf = LoadProblemFile(args.problem);
  OptimOptions o;
  o.solver = args.solver.empty() ? pf.solver.name : args.solver;
  CheckSolverName(o.solver, args.solver.empty() ? args.problem + ": solver.name" : "--solver");
  o.samples = static_cast<std::size_t>(args.samples > 0 ? args.samples : pf.solver.samples);
  o.auto_local = pf.solver.local;  // checked by LoadProblemFile
  o.max_evaluations = static_cast<std::size_t>(args.max_evaluations > 0 ? args.max_evaluations
                                                                        : pf.solver.max_evaluations);
  o.max_iterations = static_cast<std::size_t>(pf.solver.max_iterations);
  o.tol = pf.solver.tol;
  o.constraint_tol = pf.solver.constraint_tol;
  o.fd_step = pf.solver.fd_step;
  o.gradients = args.gradients.empty() ? pf.solver.gradients : args.gradients;
  CheckGradientMode(o.gradients);  // before any simulation: a one-line error naming the flag
  o.starts = static_cast<std::size_t>(args.starts > 0 ? args.starts : pf.solver.starts);
  o.seed = static_cast<unsigned>(pf.solver.seed);
  const std::size_t jobs =
      args.jobs > 0 ? static_cast<std::size_t>(args.jobs)
                    : std::max<std::size_t>(1, std::thread::hardware_concurrency());
  const std::string dir = args.out_dir.empty() ? "runs/optim/" + pf.name : args.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the output folder: " + ec.message());

  ShiftProblem problem(pf, args.problem, jobs);
  problem.CheckMetricNames();
  // The evaluation cache: a killed run, rerun, replays its solver path from here.
  const std::string cache = dir + "/evaluations.csv";
  if (args.fresh) std::filesystem::remove(cache, ec);
  const std::size_t resumed = problem.UseCacheFile(cache);
  if (resumed > 0)
    out << pf.name << ": resuming from " << resumed << " cached evaluations in " << cache << "\n";

  ProgressOptions po;
  po.label = "optimise " + pf.name;
  po.unit = "evaluations";
  // The budget: the ETA is an upper bound.
  const std::size_t starts = o.starts > 0 ? o.starts : o.solver == "auto" ? kAutoBasins : 1;
  po.total = static_cast<long>(o.max_evaluations * starts +
                               (o.solver != "auto"   ? 0
                                : o.samples > 0 ? o.samples
                                                : kAutoSamplesPerVariable * problem.num_variables()));
  po.tty = StderrIsTerminal();
  po.plain_interval_s = 2.0;
  Progress progress(show_progress ? &std::cerr : nullptr, po);
  ProgressFn report_progress;
  HistoryRow last;
  if (show_progress)
    report_progress = [&](const HistoryRow& h) {
      last = h;
      progress.Update(static_cast<long>(h.evaluations + h.exact_gradients), IterationDetail(h));
    };
  const OptimResult r = Optimise(&problem, o, report_progress);
  progress.Finish(static_cast<long>(r.evaluations + r.exact_gradients), IterationDetail(last));

  // Outputs, from the best feasible point (or the least violation when none).
  const std::vector<double>& x = r.x.empty() ? r.x0 : r.x;
  const Scenario best = problem.ScenarioAt(x, 0);
  WriteYamlFile(dir + "/calibration.yaml", best.powertrain.shift);
  WriteYamlFile(dir + "/scenario.yaml", best);
  for (std::size_t k = 1; k < problem.num_points(); ++k)
    WriteYamlFile(dir + "/scenario_" + problem.point_name(k) + ".yaml", problem.ScenarioAt(x, k));
  DcmOptions dcm;
  dcm.comment = "wedgeshift optimise " + args.problem + " (" + r.solver + ")\n" +
                "shift calibration " + best.powertrain.shift.name + ": status " + r.status +
                (r.feasible ? "" : " -- NO FEASIBLE POINT");
  WriteTextFile(dir + "/calibration.dcm", CalibrationDcm(best.powertrain.shift, dcm));
  {
    std::ostringstream h;
    h << "start,iteration,evaluations,objective,max_violation,best_feasible_objective,wall_time_s,"
         "exact_gradients,fd_fallbacks\n";
    for (const HistoryRow& row : r.history)
      h << row.start << "," << row.iteration << "," << row.evaluations << "," << Num(row.objective)
        << "," << Num(row.max_violation) << "," << Num(row.best_feasible) << ","
        << Num(row.wall_time_s) << "," << row.exact_gradients << "," << row.fd_fallbacks << "\n";
    WriteTextFile(dir + "/history.csv", h.str());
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
  s["exact_gradients"] = r.exact_gradients;
  s["fd_gradients"] = r.fd_gradients;
  s["fd_fallbacks"] = r.fd_fallbacks;
  if (!r.fallback_reason.empty()) s["fallback_reason"] = r.fallback_reason;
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
  WriteTextFile(dir + "/summary.json", s.dump(2) + "\n");
  WriteOptimiseReport(dir, problem, before, after, r);

  std::ostringstream line;
  line << pf.name << ": " << (r.feasible ? "feasible" : "NO FEASIBLE POINT") << ", objective "
       << std::setprecision(6) << (r.value0.ok ? r.value0.f : NAN) << " -> "
       << (r.value.ok ? r.value.f : NAN) << ", " << r.evaluations << " evaluations"
       << (r.exact_gradients > 0 ? " + " + std::to_string(r.exact_gradients) + " exact gradients"
                                 : std::string())
       << ", "
       << std::setprecision(3) << r.wall_time_s << " s, " << r.status << " -> " << dir << "/\n";
  out << line.str();
  OptimiseOutcome oc;
  oc.name = pf.name;
  oc.dir = dir;
  oc.calibration = best.powertrain.shift;
  oc.result = r;
  return oc;
}

int RunOptimise(const OptimiseArgs& args, std::ostream& out) {
  TuneAllocatorForManyRuns();
  if (IsBatchFile(args.problem)) return RunOptimiseBatch(args, out);
  const OptimiseOutcome oc = OptimiseOne(args, out, true);
  if (!oc.result.feasible) {
    std::cerr << "wedgeshift: optimise: " << oc.result.infeasible_reason << "\n";
    return 2;
  }
  return 0;
}

}  // namespace wedgeshift
