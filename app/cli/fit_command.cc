#include "app/cli/fit_command.h"

#include <cstdio>
#include <cstring>
#include <exception>
#include <iomanip>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "calib/fit.h"
#include "calib/fit_model.h"
#include "calib/fit_output.h"
#include "calib/fit_problem.h"
#include "calib/paper_losses.h"
#include "io/progress.h"
#include "io/scenario_file.h"
#include "calib/synth_log.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

int RunFit(const FitArgs& args, std::ostream& out) {
  // Checked here: a CLI11 check on this subcommand's option runs after its callback, too late.
  if (args.threads < 0 || args.threads > 1024)
    throw InputError("--threads: " + std::to_string(args.threads) +
                     " is out of range [0, 1024] (0 = all cores)");
  FitProblem problem = LoadFitProblem(args.problem);
  if (args.threads > 0) problem.solver.threads = args.threads;
  const std::string dir = args.out_dir.empty() ? "runs/fit_" + problem.name : args.out_dir;
  // Lock and stage the output before the logs are read and fitted: a second fit into DIR is
  // refused at once, not after doing all its work (issue 21 §1).
  AtomicDir outdir(dir, FitFolderFiles());
  const PreparedFit fit = PrepareFit(problem);
  out << problem.name << ": " << fit.logs.size() << " logs, " << fit.blocks.size()
      << " residual blocks, " << fit.residual_count() << " residuals, " << fit.vars.size()
      << " variables\n";
  for (const std::string& w : fit.warnings) out << "warning: " << w << "\n";
  out.flush();
  ProgressOptions po;
  po.label = "fit";
  po.unit = "iterations";
  po.total = problem.solver.max_iterations;  // Ceres may stop earlier: the ETA is an upper bound
  po.tty = StderrIsTerminal();
  po.plain_interval_s = 2.0;
  const bool show = !args.quiet && problem.solver.progress;
  Progress bar(show ? &std::cerr : nullptr, po);
  FitProgressCallback progress;
  FitProgress last;
  auto detail = [](const FitProgress& p) {
    char b[200];
    char s[48] = "";
    if (p.starts > 1 && p.start >= 0) std::snprintf(s, sizeof s, "start %d/%d, ", p.start + 1, p.starts);
    if (p.starts > 1 && p.start < 0) std::snprintf(s, sizeof s, "polish of the best, ");
    if (p.stage >= 0) std::snprintf(s + std::strlen(s), sizeof s - std::strlen(s), "stage %d, ", p.stage);
    std::snprintf(b, sizeof b, "%scost %.6g, step %.3g, %ld simulations", s, p.cost, p.step_norm,
                  p.simulations);
    return std::string(b);
  };
  int last_start = 0;
  if (show)
    progress = [&](const FitProgress& p) {
      // A new start: close its predecessor's line with its final cost (plain lines for a log).
      if (p.start != last_start) {
        bar.Finish(last.iteration, detail(last));
        last_start = p.start;
      }
      last = p;
      bar.Update(p.iteration, detail(p));
    };
  const FitResult r = RunFit(fit, progress);
  bar.Finish(r.iterations, detail(last));
  if (r.starts.size() > 1) {
    out << "multistart: " << r.starts.size() << " starts, best " << r.best_start
        << (r.polished ? " (polished)" : "") << ", " << r.starts_at_best
        << " reached the best cost within 1 %\n";
    for (const FitStartResult& s : r.starts)
      out << "  start " << s.index << ": " << s.status << " after " << s.iterations
          << " iterations, cost " << s.cost_initial << " -> " << s.cost_final
          << (s.index == r.best_start ? "  BEST" : "") << "\n";
  }
  WriteFitOutputs(fit, r, &outdir);
  for (const FitLogJacobian& lj : r.jacobians)
    out << "jacobian " << lj.log << ": " << lj.jacobian
        << (lj.jacobian == "exact" ? " (forward sensitivities, rtol " + FormatRounded(r.jacobian_rtol) + ")"
                                   : " (central differences: " + lj.reason + ")")
        << "\n";
  for (const FitStageResult& st : r.stages)
    out << "  stage " << (st.stage < 0 ? std::string("single") : std::to_string(st.stage)) << " ("
        << FormatRounded(100.0 * st.window_fraction) << " % of each log): " << st.status
        << " after " << st.iterations << " iterations, cost " << st.cost_initial << " -> "
        << st.cost_final << ", s^2 = " << FormatRounded(st.residual_variance) << "\n";
  out << r.status << ": " << r.status_message << "\n";
  out << "Ceres " << r.termination << " after " << r.iterations << " iterations: cost " << r.cost_initial
      << " -> " << r.cost_final << ", s^2 = " << FormatRounded(r.residual_variance) << ", "
      << r.simulations << " simulations, " << r.sensitivity_runs << " sensitivity runs ("
      << r.jacobian_evaluations << " Jacobians), "
      << std::setprecision(3) << r.wall_time_s << " s\n";
  out << std::setprecision(6);
  for (const PreparedLog& L : fit.logs)
    for (std::size_t d = 0; d < L.drive_knots.size() && d < problem.drive.size(); ++d)
      out << "drive " << L.name << ": " << problem.drive[d].signal << " -> " << L.drive_knots[d]
          << " knots\n";
  for (const FitParameterResult& p : r.parameters)
    if (p.held)
      out << "  " << p.label << " = " << p.value << " " << p.unit
          << "  HELD (no fitted signal depends on it; sigma undefined)\n";
    else
    out << "  " << p.label << " = " << p.value << " ± " << FormatRounded(p.sigma) << " " << p.unit
        << "  95% [" << p.lo95 << ", " << p.hi95 << "]" << (p.identifiable ? "" : "  UNIDENTIFIABLE")
        << (p.at_bound ? "  AT BOUND" : "") << "\n";
  for (const std::string& w : r.warnings) out << "warning: " << w << "\n";
  out << "-> " << dir << "/ (fitted.yaml, summary.json, residuals.csv, report.html)\n";
  // Exit code: 0 a trustworthy fit (CONVERGED), 3 outputs written but not trustworthy
  // (the status says why), 1 an error.
  return r.status == "FAILURE" ? 1 : r.trustworthy ? 0 : 3;
}

int RunSynthLog(const std::string& spec, const std::string& out_dir, std::ostream& out) {
  const SynthLogSummary s = WriteSynthLogs(spec, out_dir);
  for (std::size_t i = 0; i < s.files.size(); ++i)
    out << s.files[i] << (i < s.rows.size() ? ": " + std::to_string(s.rows[i]) + " rows" : "")
        << "\n";
  return 0;
}

int RunFitPaperLosses(const std::string& data_dir, std::ostream& out) {
  Scenario a, b;
  LoadScenarioFile(data_dir + "/scenarios/f_bench_slope_a.yaml", &a);
  LoadScenarioFile(data_dir + "/scenarios/f_bench_slope_b.yaml", &b);
  const PaperLossTargets t;
  struct Case {
    const char* what;
    std::vector<PaperLossParameter> params;
  };
  const std::vector<Case> cases = {
      {"worm losses only (eta_worm, T_c_m)",
       {{"bench.actuator.eta_worm", 0.95, 0.5, 1.0}, {"bench.actuator.T_c_m_Nm", 0.001, 0.0, 0.05}}},
      {"eta_worm and the plate's kinetic friction mu_k",
       {{"bench.actuator.eta_worm", 0.95, 0.5, 1.0}, {"bench.actuator.clutch.mu_k", 0.12, 0.03, 0.139}}},
  };
  out << "targets: Slope A/B mean F_n ratio " << t.force_ratio << " (paper §6.1), current ratio "
      << t.current_ratio << " at constant speed (paper §4)\n";
  for (const Case& c : cases) {
    const PaperLossFit f = FitPaperLosses(a, b, c.params, t);
    out << "\n" << c.what << ": " << (f.converged ? "converged" : "not converged") << ", cost "
        << FormatRounded(f.cost) << "\n";
    for (std::size_t i = 0; i < f.names.size(); ++i)
      out << "  " << f.names[i] << ": " << f.initial[i] << " -> " << FormatRounded(f.value[i])
          << " ± " << FormatRounded(f.sigma[i]) << "\n";
    out << "  force ratio   " << FormatRounded(f.force_ratio0) << " -> "
        << FormatRounded(f.force_ratio) << "  (target " << t.force_ratio << ")\n"
        << "  current ratio " << FormatRounded(f.current_ratio0) << " -> "
        << FormatRounded(f.current_ratio) << "  (target " << t.current_ratio << ")\n";
  }
  return 0;
}

namespace {

// Runs a command inside a CLI11 callback: errors one line on stderr, the exit code through
// CLI11's own exceptions (main's parse catches them).
template <class F>
void Finish(F&& run) {
  int code = 1;
  try {
    code = run();
  } catch (const std::exception& e) {
    std::cerr << "wedgeshift: error: " << e.what() << "\n";
    code = 1;
  }
  if (code == 0) throw CLI::Success();
  throw CLI::RuntimeError(code);
}

}  // namespace

void AddCalibCommands(CLI::App& app) {
  auto fit = std::make_shared<FitArgs>();
  CLI::App* f = app.add_subcommand(
      "fit", "Fit model parameters to bench/dyno logs (Ceres) with confidence intervals; write "
             "fitted.yaml, summary.json, residuals.csv, report.html");
  f->add_option("PROBLEM", fit->problem, "fit problem YAML (e.g. data/fits/bench_fit.yaml)")
      ->required()->check(CLI::ExistingFile);
  f->add_option("--out", fit->out_dir, "output folder (default runs/fit_<problem name>)");
  f->add_option("--threads", fit->threads, "simulations run in parallel (default: the problem's "
                                           "solver.threads, 0 = all cores)");
  f->add_flag("--quiet", fit->quiet, "no progress lines");
  f->callback([fit]() { Finish([&]() { return RunFit(*fit, std::cout); }); });

  auto spec = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>("logs");
  CLI::App* s = app.add_subcommand(
      "synth-log", "Write synthetic bench/dyno logs from the model at stated true parameters, "
                   "with noise, spikes, jitter, a sensor offset, a gap, foreign column names "
                   "and their mapping file");
  s->add_option("SPEC", *spec, "synth-log spec YAML (e.g. data/logs/bench_synth.yaml)")
      ->required()->check(CLI::ExistingFile);
  s->add_option("--out", *out, "folder for the logs and the mapping file (default logs)");
  s->callback([spec, out]() { Finish([&]() { return RunSynthLog(*spec, *out, std::cout); }); });

  auto data = std::make_shared<std::string>("data");
  CLI::App* pl = app.add_subcommand(
      "fit-paper-losses", "Fit loss parameters to the paper's bench numbers: Slope A/B mean-force "
                          "ratio 2.74 (§6.1) and 20 % current asymmetry (§4); prints what it takes");
  pl->add_option("--data", *data, "data folder holding scenarios/ (default data)")
      ->check(CLI::ExistingDirectory);
  pl->callback([data]() { Finish([&]() { return RunFitPaperLosses(*data, std::cout); }); });
}

}  // namespace wedgeshift
