#include "calib/fit_output.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/atomic_dir.h"
#include "io/csv_writer.h"
#include "io/output_files.h"
#include "calib/fit_report.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

namespace {

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream o(path, std::ios::binary);
  if (!o) throw InputError(path + ": cannot write (" + std::strerror(errno) + ")");
  o << text;
  if (!o) throw InputError(path + ": error while writing");
}

nlohmann::json Num(double v) { return JsonNumber(v); }

}  // namespace

std::string FittedYaml(const PreparedFit& fit, const FitResult& result, const std::string& out_dir) {
  const FitProblem& p = fit.problem;
  namespace fs = std::filesystem;
  const std::string base =
      fs::relative(fs::absolute(p.scenario), fs::absolute(out_dir)).generic_string();
  std::ostringstream o;
  o << "# Fitted by `wedgeshift fit " << p.file << "`: the base scenario with the fitted\n"
    << "# parameters (shared across logs). Run it with `wedgeshift simulate` from any folder.\n"
    << "# Intervals and correlations: summary.json, report.html.\n";
  o << "# Status: " << result.status << " (" << result.status_message << ")\n";
  for (const std::string& w : result.warnings)
    if (w.rfind("unidentifiable", 0) == 0 || w.rfind("no fitted signal", 0) == 0)
      o << "# WARNING " << w << "\n";
  o << "base: " << base << "\nset:\n";
  bool any = false;
  for (const FitParameterResult& r : result.parameters) {
    const FitParameterSpec* spec = nullptr;
    for (const FitParameterSpec& s : p.parameters)
      if (s.name == r.name) spec = &s;
    if (spec->is_offset()) continue;
    if (!r.log.empty()) {
      o << "  # " << r.name << " per log: " << r.log << " = " << FormatNumber(r.value) << "\n";
      continue;
    }
    if (r.held)
      o << "  " << r.name << ": " << FormatNumber(r.value) << "   # held: not seen by the logs\n";
    else
      o << "  " << r.name << ": " << FormatNumber(r.value) << "   # ± " << FormatRounded(r.sigma)
        << " " << r.unit << " (1σ)\n";
    any = true;
  }
  if (!any) o << "  {}\n";
  return o.str();
}

std::string SummaryJson(const PreparedFit& fit, const FitResult& r) {
  nlohmann::json j;
  j["problem"] = fit.problem.file;
  j["name"] = fit.problem.name;
  j["status"] = r.status;              // the verdict (calib/fit.h: FitResult::status)
  j["status_message"] = r.status_message;
  j["trustworthy"] = r.trustworthy;
  j["termination"] = r.termination;    // Ceres' termination type
  j["converged"] = r.converged;
  j["held"] = r.held;
  {  // the best start's continuation stages (calib/fit.h); stage −1: the single solve before
    nlohmann::json st = nlohmann::json::array();
    for (const FitStageResult& s : r.stages)
      st.push_back({{"stage", s.stage}, {"window_fraction", s.window_fraction},
                    {"iterations", s.iterations}, {"cost_initial", Num(s.cost_initial)},
                    {"cost_final", Num(s.cost_final)}, {"residual_variance", Num(s.residual_variance)},
                    {"status", s.status}, {"held", s.held}});
    j["continuation"] = {{"mode", fit.problem.solver.continuation},
                         {"windows", fit.problem.solver.continuation_windows}, {"stages", st}};
  }
  {  // knots of each log's drive profiles (calib/fit_model.h)
    nlohmann::json dk = nlohmann::json::array();
    for (const PreparedLog& L : fit.logs)
      for (std::size_t d = 0; d < L.drive_knots.size() && d < fit.problem.drive.size(); ++d)
        dk.push_back({{"log", L.name}, {"signal", fit.problem.drive[d].signal},
                      {"profile", fit.problem.drive[d].profile}, {"knots", L.drive_knots[d]}});
    j["drive_knots"] = dk;
  }
  j["message"] = r.message;
  j["iterations"] = r.iterations;
  j["cost_initial"] = r.cost_initial;
  j["cost_final"] = r.cost_final;
  j["residuals"] = r.residuals;
  j["dof"] = r.dof;
  j["residual_variance"] = r.residual_variance;
  j["simulations"] = r.simulations;
  j["jacobian_evaluations"] = r.jacobian_evaluations;
  {  // the Jacobian source of every log (solver.jacobian; exact where the sensitivities cover it)
    nlohmann::json logs = nlohmann::json::array();
    for (const FitLogJacobian& lj : r.jacobians)
      logs.push_back({{"log", lj.log}, {"jacobian", lj.jacobian}, {"reason", lj.reason}});
    j["jacobian"] = {{"requested", fit.problem.solver.jacobian},
                     {"sensitivity_rtol", r.jacobian_rtol},
                     {"sensitivity_runs", r.sensitivity_runs},
                     {"logs", logs}};
  }
  j["wall_time_s"] = r.wall_time_s;
  j["loss"] = {{"kind", fit.problem.loss.kind}, {"scale", fit.problem.loss.scale}};
  {  // every start of the multistart stage (one entry without it)
    nlohmann::json runs = nlohmann::json::array();
    for (const FitStartResult& s : r.starts) {
      nlohmann::json st = nlohmann::json::object(), en = nlohmann::json::object();
      for (std::size_t v = 0; v < fit.vars.size() && v < s.start.size(); ++v) {
        st[fit.vars[v].label] = s.start[v];
        en[fit.vars[v].label] = s.end[v];
      }
      nlohmann::json c = {{"index", s.index}, {"status", s.status},
                          {"iterations", s.iterations}, {"start", st}, {"end", en},
                          {"residual_variance", Num(s.residual_variance)},
                          {"continued", s.continued}, {"stages", int(s.stages.size())}};
      c["cost_initial"] = std::isfinite(s.cost_initial) ? nlohmann::json(s.cost_initial) : nlohmann::json();
      c["cost_final"] = std::isfinite(s.cost_final) ? nlohmann::json(s.cost_final) : nlohmann::json();
      runs.push_back(c);
    }
    j["multistart"] = {{"starts", int(r.starts.size())}, {"best", r.best_start},
                       {"polished", r.polished}, {"starts_at_best", r.starts_at_best},
                       {"runs", runs}};
  }
  nlohmann::json ps = nlohmann::json::array();
  std::vector<std::string> labels;
  for (const FitParameterResult& p : r.parameters) {
    labels.push_back(p.label);
    ps.push_back({{"label", p.label},       {"name", p.name},
                  {"log", p.log},           {"unit", p.unit},
                  {"initial", p.initial},   {"value", p.value},
                  {"sigma", Num(p.sigma)},  {"sigma_drive", Num(p.sigma_drive)},  {"ci95", {Num(p.lo95), Num(p.hi95)}},
                  {"lower", p.lower},       {"upper", p.upper},
                  {"at_bound", p.at_bound}, {"identifiable", p.identifiable},
                  {"held", p.held}});
  }
  j["parameters"] = ps;
  nlohmann::json corr = nlohmann::json::array();
  for (const auto& row : r.correlation) {
    nlohmann::json jr = nlohmann::json::array();
    for (double v : row) jr.push_back(Num(v));
    corr.push_back(jr);
  }
  j["correlation"] = {{"labels", labels}, {"matrix", corr}};
  j["singular_values"] = r.singular_values;
  nlohmann::json bs = nlohmann::json::array();
  for (const FitBlockResult& b : r.blocks)
    bs.push_back({{"log", b.log}, {"signal", b.signal}, {"samples", b.time.size()},
                  {"sigma", b.sigma}, {"rms", b.rms}, {"rms_over_sigma", b.rms / b.sigma},
                  {"autocorrelation_lag1", b.rho1}});
  j["blocks"] = bs;
  j["warnings"] = r.warnings;
  return j.dump(2) + "\n";
}

const std::vector<std::string>& FitFolderFiles() {
  static const std::vector<std::string> kFiles = {"fitted.yaml", "summary.json", "residuals.csv",
                                                  "report.html"};
  return kFiles;
}

void WriteFitOutputs(const PreparedFit& fit, const FitResult& result, const std::string& out_dir) {
  // All four files appear together or not at all (a killed fit leaves the previous folder).
  AtomicDir dir(out_dir, FitFolderFiles());
  WriteFitOutputs(fit, result, &dir);
}

void WriteFitOutputs(const PreparedFit& fit, const FitResult& result, AtomicDir* out) {
  AtomicDir& dir = *out;
  WriteText(dir.Path("fitted.yaml"), FittedYaml(fit, result, dir.dir()));
  WriteText(dir.Path("summary.json"), SummaryJson(fit, result));
  std::ostringstream csv;
  csv << "log,signal,time_s,measured,fitted,residual,weighted_residual\n";
  const auto N = [](double v) { return FormatCsvNumber(v); };  // every digit (csv_writer.h)
  for (const FitBlockResult& b : result.blocks)
    for (std::size_t i = 0; i < b.time.size(); ++i) {
      const double e = b.measured[i] - b.fitted[i];
      csv << b.log << "," << b.signal << "," << N(b.time[i]) << "," << N(b.measured[i]) << ","
          << N(b.fitted[i]) << "," << N(e) << "," << N(e / b.sigma) << "\n";
    }
  WriteText(dir.Path("residuals.csv"), csv.str());
  WriteText(dir.Path("report.html"), RenderFitReport(fit, result));
  dir.Commit();
}

}  // namespace wedgeshift
