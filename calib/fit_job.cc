#include "calib/fit_job.h"

#include <cstdio>
#include <cstring>
#include <iomanip>
#include <memory>
#include <sstream>

#include "calib/fit_model.h"
#include "calib/fit_output.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "io/atomic_dir.h"

namespace wedgeshift {
namespace {

// The detail of a progress line: "start 2/8, stage 1, cost 3.1, step 0.02, 40 simulations".
std::string ProgressDetail(const FitProgress& p) {
  char b[200];
  char s[48] = "";
  if (p.starts > 1 && p.start >= 0) std::snprintf(s, sizeof s, "start %d/%d, ", p.start + 1, p.starts);
  if (p.starts > 1 && p.start < 0) std::snprintf(s, sizeof s, "polish of the best, ");
  if (p.stage >= 0) std::snprintf(s + std::strlen(s), sizeof s - std::strlen(s), "stage %d, ", p.stage);
  std::snprintf(b, sizeof b, "%scost %.6g, step %.3g, %ld simulations", s, p.cost, p.step_norm,
                p.simulations);
  return std::string(b);
}

// SolveFit's progress as the observer's: one line per start, closed (final) when the next
// start begins, and the last closed at the end (Finish).
class FitProgressReporter {
 public:
  FitProgressReporter(const JobObserver& observer, long total)
      : observer_(observer), total_(total) {}
  void operator()(const FitProgress& p) {
    if (p.start != last_start_) {
      Report(last_.iteration, ProgressDetail(last_), true);
      last_start_ = p.start;
    }
    last_ = p;
    Report(p.iteration, ProgressDetail(p), false);
  }
  void Finish(long iterations) { Report(iterations, ProgressDetail(last_), true); }

 private:
  void Report(long done, const std::string& detail, bool final) {
    JobProgress jp;
    jp.done = done;
    jp.total = total_;
    jp.detail = detail;
    jp.final = final;
    observer_.progress(jp);
  }
  const JobObserver& observer_;
  long total_;
  FitProgress last_;
  int last_start_ = 0;
};

// What the summary keeps of the prepared problem (counts, warnings, drive knots).
void DescribePrepared(const PreparedFit& fit, FitSummary* s) {
  s->logs = fit.logs.size();
  s->blocks = fit.blocks.size();
  s->residuals = fit.residual_count();
  s->variables = fit.vars.size();
  s->data_warnings = fit.warnings;
  for (const PreparedLog& L : fit.logs)
    for (std::size_t d = 0; d < L.drive_knots.size() && d < fit.problem.drive.size(); ++d)
      s->drive_knots.push_back({L.name, fit.problem.drive[d].signal, L.drive_knots[d]});
}

}  // namespace

bool FitOptions::Validate(std::string* error) const {
  const auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (threads < 0 || threads > 1024)
    return fail("threads " + std::to_string(threads) + ": allowed 0 (the problem's "
                "solver.threads) to 1024");
  if (max_iterations < 0)
    return fail("max_iterations " + std::to_string(max_iterations) +
                ": allowed 0 (the problem's solver.max_iterations) or more");
  return true;
}

std::string FitSummary::BriefReport() const {
  std::ostringstream o;
  o << name << ": " << logs << " logs, " << blocks << " residual blocks, " << residuals
    << " residuals, " << variables << " variables";
  return o.str();
}

int FitSummary::ExitCode() const {
  return result.status == "FAILURE" ? 1 : result.trustworthy ? 0 : 3;
}

std::string FitSummary::FullReport() const {
  const FitResult& r = result;
  std::ostringstream out;
  if (r.starts.size() > 1) {
    out << "multistart: " << r.starts.size() << " starts, best " << r.best_start
        << (r.polished ? " (polished)" : "") << ", " << r.starts_at_best
        << " reached the best cost within 1 %\n";
    for (const FitStartResult& s : r.starts)
      out << "  start " << s.index << ": " << s.status << " after " << s.iterations
          << " iterations, cost " << s.cost_initial << " -> " << s.cost_final
          << (s.index == r.best_start ? "  BEST" : "") << "\n";
  }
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
  for (const FitDriveKnots& d : drive_knots)
    out << "drive " << d.log << ": " << d.signal << " -> " << d.knots << " knots\n";
  for (const FitParameterResult& p : r.parameters)
    if (p.held)
      out << "  " << p.label << " = " << p.value << " " << p.unit
          << "  HELD (no fitted signal depends on it; sigma undefined)\n";
    else
      out << "  " << p.label << " = " << p.value << " ± " << FormatRounded(p.sigma) << " " << p.unit
          << "  95% [" << p.lo95 << ", " << p.hi95 << "]" << (p.identifiable ? "" : "  UNIDENTIFIABLE")
          << (p.at_bound ? "  AT BOUND" : "") << "\n";
  for (const std::string& w : r.warnings) out << "warning: " << w << "\n";
  if (!dir.empty()) out << "-> " << dir << "/ (fitted.yaml, summary.json, residuals.csv, report.html)\n";
  return out.str();
}

FitSummary RunFit(const FitOptions& options, const FitProblem& problem_in,
                  const JobObserver& observer) {
  {
    std::string why;
    if (!options.Validate(&why)) throw InputError("fit: " + why);
  }
  FitProblem problem = problem_in;
  if (options.threads > 0) problem.solver.threads = options.threads;
  if (options.max_iterations > 0) problem.solver.max_iterations = options.max_iterations;
  FitSummary s;
  s.name = problem.name;
  // Lock and stage the output before the logs are read and fitted: a second fit into DIR is
  // refused at once, not after doing all its work (issue 21 §1).
  std::unique_ptr<AtomicDir> outdir;
  if (options.write_outputs) {
    s.dir = options.out_dir.empty() ? "runs/fit_" + problem.name : options.out_dir;
    outdir = std::make_unique<AtomicDir>(s.dir, FitFolderFiles());
  }
  const PreparedFit fit = PrepareFit(problem);
  DescribePrepared(fit, &s);
  if (observer.message) {
    observer.message(s.BriefReport() + "\n");
    for (const std::string& w : fit.warnings) observer.message("warning: " + w + "\n");
  }
  const bool show = options.progress && problem.solver.progress && observer.progress;
  // Ceres may stop earlier: the ETA is an upper bound.
  FitProgressReporter reporter(observer, problem.solver.max_iterations);
  FitProgressCallback progress;
  if (show) progress = [&reporter](const FitProgress& p) { reporter(p); };
  s.result = SolveFit(fit, progress);
  if (show) reporter.Finish(s.result.iterations);
  if (outdir) WriteFitOutputs(fit, s.result, outdir.get());
  s.summary_json = SummaryJson(fit, s.result);
  return s;
}

}  // namespace wedgeshift
