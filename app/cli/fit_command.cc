#include "app/cli/fit_command.h"

#include <exception>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "app/cli/job_options.h"
#include "calib/fit_job.h"
#include "calib/fit_problem.h"
#include "calib/paper_losses.h"
#include "calib/synth_log.h"
#include "io/progress.h"
#include "io/scenario_file.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

int RunFitCommand(const FitArgs& args, std::ostream& out) {
  // Checked here, naming the flag: a CLI11 check on this subcommand's option runs after its
  // callback, too late.
  if (args.threads < 0 || args.threads > 1024)
    throw InputError("--threads: " + std::to_string(args.threads) +
                     " is out of range [0, 1024] (0 = all cores)");
  FitOptions o;
  o.out_dir = args.out_dir;
  o.threads = args.threads;
  o.progress = !args.quiet;
  const FitSummary s = RunFit(o, LoadFitProblem(args.problem), TerminalObserver("fit", "iterations", &out));
  out << s.FullReport();
  // Exit code: 0 a trustworthy fit (CONVERGED), 3 outputs written but not trustworthy
  // (the status says why), 1 an error.
  return s.ExitCode();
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
  AddInputAndOut(f, "PROBLEM", &fit->problem, "fit problem YAML (e.g. data/fits/bench_fit.yaml)",
                 &fit->out_dir, "output folder (default runs/fit_<problem name>)");
  f->add_option("--threads", fit->threads, "simulations run in parallel (default: the problem's "
                                           "solver.threads, 0 = all cores)");
  f->add_flag("--quiet", fit->quiet, "no progress lines");
  f->callback([fit]() { Finish([&]() { return RunFitCommand(*fit, std::cout); }); });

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
