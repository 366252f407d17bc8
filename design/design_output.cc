#include "design/design_output.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/run_output.h"
#include "io/html_report.h"
#include "io/output_files.h"
#include "io/yaml_archive.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "optim/dcm.h"

namespace wedgeshift {
namespace {

using nlohmann::ordered_json;

std::string Num(double v) { return std::isfinite(v) ? FormatNumber(v) : ""; }
ordered_json J(double v) { return JsonNumber<ordered_json>(v); }

ordered_json RecordJson(const ActuatorDesignModel& model, const DesignEvaluator& ev,
                        const DesignRecord& d) {
  ordered_json j;
  ordered_json vars = ordered_json::object();
  const auto v = model.variables();
  for (std::size_t i = 0; i < v.size(); ++i) vars[v[i].name] = d.x[i];
  j["design"] = vars;
  j["evaluated"] = d.ok;
  if (!d.reason.empty()) j["reason"] = d.reason;
  j["objective"] = J(ev.Objective(d));
  j["feasible"] = ev.Feasible(d);
  ordered_json m = ordered_json::object();
  const auto& names = DesignMetricNames();
  for (std::size_t i = 0; i < names.size() && i < d.metrics.size(); ++i) m[names[i]] = J(d.metrics[i]);
  j["metrics"] = m;
  ordered_json cons = ordered_json::array();
  for (std::size_t c = 0; c < d.g.size(); ++c)
    cons.push_back({{"constraint", d.constraint_names[c]},
                    {"scaled_value", J(d.g[c])},
                    {"satisfied", d.g[c] <= ev.settings().constraint_tol}});
  j["constraints"] = cons;
  ordered_json shifts = ordered_json::object();
  const auto tn = model.task_names();
  for (std::size_t t = 0; t < d.tasks.size(); ++t) {
    const TaskOutcome& o = d.tasks[t];
    ordered_json s;
    s["ok"] = o.ok;
    if (!o.reason.empty()) s["reason"] = o.reason;
    ordered_json cal = ordered_json::object();
    const auto cn = model.calibration_names(t);
    for (std::size_t i = 0; i < cn.size() && i < o.calibration.size(); ++i) cal[cn[i]] = o.calibration[i];
    s["calibration"] = cal;
    s["calibration_objective_robust"] = J(o.calibration_objective);
    s["calibration_max_scaled_violation"] = J(o.calibration_violation);
    s["calibration_evaluations"] = o.inner_evaluations;
    s["shift_time_s_robust"] = J(o.shift_time_s);
    s["shift_time_s_per_case"] = o.case_shift_time_s;
    s["electrical_energy_J_robust"] = J(o.electrical_energy_J);
    s["peak_current_A_worst"] = J(o.peak_current_A);
    s["I_max_A"] = J(o.current_limit_A);
    s["hold_violation"] = J(o.hold_violation);
    shifts[tn[t]] = s;
  }
  j["shifts"] = shifts;
  return j;
}

std::string Rgb(int r, int b) {
  return "rgb(" + std::to_string(r) + ",80," + std::to_string(b) + ")";
}

// A scatter plot: points (x, y, colour value), labelled axes; `mark` points drawn ringed.
struct Dot {
  double x, y, c;
  bool mark;
  std::string title;
  bool hollow = false;  // drawn as a ring (an infeasible design)
};
std::string ScatterSvg(const std::string& id, const std::vector<Dot>& dots, const std::string& xl,
                       const std::string& yl, const std::string& cl) {
  std::ostringstream o;
  if (dots.empty()) return "<p class=\"dim\">No points.</p>\n";
  double x0 = dots[0].x, x1 = x0, y0 = dots[0].y, y1 = y0, c0 = dots[0].c, c1 = c0;
  for (const Dot& d : dots) {
    x0 = std::min(x0, d.x), x1 = std::max(x1, d.x);
    y0 = std::min(y0, d.y), y1 = std::max(y1, d.y);
    c0 = std::min(c0, d.c), c1 = std::max(c1, d.c);
  }
  auto widen = [](double* a, double* b) {
    if (*b <= *a) {
      const double h = std::max(1e-9, std::fabs(*a) * 0.05);
      *a -= h, *b += h;
    }
  };
  widen(&x0, &x1), widen(&y0, &y1), widen(&c0, &c1);
  const double W = 560, H = 360, L = 80, B = 40;
  o << "<svg id=\"" << id << "\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W + L + 20
    << "\" height=\"" << H + B + 20 << "\"><rect x=\"" << L << "\" y=\"10\" width=\"" << W
    << "\" height=\"" << H << "\" fill=\"none\" stroke=\"#999\"/>";
  for (const Dot& d : dots) {
    const double px = L + 10 + (W - 20) * (d.x - x0) / (x1 - x0);
    const double py = 20 + (H - 20) * (1 - (d.y - y0) / (y1 - y0));
    const double u = (d.c - c0) / (c1 - c0);
    const int red = static_cast<int>(40 + 200 * u), blue = static_cast<int>(240 - 200 * u);
    o << "<circle class=\"point\" cx=\"" << px << "\" cy=\"" << py << "\" r=\"" << (d.mark ? 7 : 4)
      << "\" fill=\"" << (d.hollow ? std::string("none") : Rgb(red, blue)) << "\" stroke=\""
      << (d.mark ? std::string("black") : d.hollow ? Rgb(red, blue) : std::string("none"))
      << "\" stroke-width=\"2\""
      << "><title>" << HtmlEscape(d.title) << "</title></circle>";
  }
  o << "<text x=\"" << L + W / 2 << "\" y=\"" << H + 35 << "\" text-anchor=\"middle\" font-size=\"12\">"
    << HtmlEscape(xl) << " (" << FormatRounded(x0) << " to " << FormatRounded(x1) << ")</text>"
    << "<text x=\"15\" y=\"" << 10 + H / 2 << "\" font-size=\"12\" transform=\"rotate(-90 15 "
    << 10 + H / 2 << ")\" text-anchor=\"middle\">" << HtmlEscape(yl) << " (" << FormatRounded(y0) << " to "
    << FormatRounded(y1) << ")</text></svg>\n<p class=\"dim\">Colour: " << HtmlEscape(cl) << " from "
    << FormatRounded(c0) << " (blue) to " << FormatRounded(c1) << " (red).</p>\n";
  return o.str();
}

// What every part of the design's output folder is written from.
struct DesignOutputs {
  const AtomicDir& out;
  const ActuatorDesignModel& model;
  const DesignEvaluator& ev;
  const DesignResult& r;
  const DesignRecord& best;  // the optimum, or the paper design when none is feasible
  std::vector<DesignVariableInfo> vars;
  std::vector<std::string> tn;  // the shifts (tasks)
};

// calibrations/<shift>/ and calibrations/calibrations.dcm: the optimum's calibration of every
// shift.
void WriteCalibrations(const DesignOutputs& o, const std::string& problem_file) {
  namespace fs = std::filesystem;
  const AtomicDir& out = o.out;
  const ActuatorDesignModel& model = o.model;
  const DesignRecord& best = o.best;
  const std::vector<std::string>& tn = o.tn;
  fs::create_directories(out.Path("calibrations"));
  std::string dcm = DcmHeader(DcmOptions{"wedgeshift design " + problem_file +
                                         ": the optimum design's calibration of every shift"});
  for (std::size_t t = 0; t < tn.size(); ++t) {
    const std::string d = out.Path("calibrations/" + tn[t]);
    fs::create_directories(d);
    const Scenario sc = model.ShiftScenario(t, best.x, best.tasks[t].calibration);
    WriteYamlFile(d + "/calibration.yaml", sc.powertrain.shift);
    WriteYamlFile(d + "/scenario.yaml", sc);
    dcm += CalibrationDcmBlocks(sc.powertrain.shift);
  }
  WriteTextFile(out.Path("calibrations/calibrations.dcm"), dcm);
}

// evaluations.csv: every design evaluated.
void WriteEvaluationsCsv(const DesignOutputs& o) {
  const AtomicDir& out = o.out;
  const DesignEvaluator& ev = o.ev;
  const std::vector<DesignVariableInfo>& vars = o.vars;
  const std::vector<std::string>& tn = o.tn;
  std::ostringstream c;
  c << "seq";
  for (const auto& v : vars) c << "," << v.name;
  c << ",evaluated,feasible,objective";
  for (const auto& m : DesignMetricNames()) c << "," << m;
  c << ",max_scaled_violation";
  for (const auto& t : tn) c << "," << t << ".calibration_objective," << t << ".shift_time_s";
  c << ",reason\n";
  for (const DesignRecord* d : ev.Records()) {
    c << d->seq;
    for (double x : d->x) c << "," << Num(x);
    c << "," << (d->ok ? 1 : 0) << "," << (ev.Feasible(*d) ? 1 : 0) << "," << Num(ev.Objective(*d));
    for (double m : d->metrics) c << "," << Num(m);
    c << "," << Num(d->MaxViolation());
    for (const TaskOutcome& o : d->tasks) c << "," << Num(o.calibration_objective) << "," << Num(o.shift_time_s);
    std::string reason = d->reason;
    std::replace(reason.begin(), reason.end(), '"', '\'');
    c << ",\"" << reason << "\"\n";
  }
  WriteTextFile(out.Path("evaluations.csv"), c.str());
}

// pareto.csv: the ε-constraint sweep.
void WriteParetoCsv(const DesignOutputs& o) {
  const AtomicDir& out = o.out;
  const DesignEvaluator& ev = o.ev;
  const DesignResult& r = o.r;
  const std::vector<DesignVariableInfo>& vars = o.vars;
  std::ostringstream c;
  c << "energy_level_J,margin_level_rel";
  for (const auto& v : vars) c << "," << v.name;
  c << ",shift_time_s,electrical_energy_J,self_locking_margin_rel,objective,non_dominated\n";
  for (const ParetoPoint& p : r.pareto) {
    c << Num(p.energy_level) << "," << Num(p.margin_level);
    if (p.record == nullptr) {
      for (std::size_t i = 0; i < vars.size() + 4; ++i) c << ",";
      c << ",0\n";
      continue;
    }
    for (double x : p.record->x) c << "," << Num(x);
    c << "," << Num(p.record->Metric("shift_time_s")) << ","
      << Num(p.record->Metric("electrical_energy_J")) << ","
      << Num(p.record->Metric("self_locking_margin_rel")) << "," << Num(ev.Objective(*p.record))
      << "," << (p.non_dominated ? 1 : 0) << "\n";
  }
  WriteTextFile(out.Path("pareto.csv"), c.str());
}

// summary.json: the optimum and the paper design side by side.
void WriteSummaryJson(const DesignOutputs& o, const std::string& problem_file,
                      const std::string& store_path, std::size_t jobs) {
  const AtomicDir& out = o.out;
  const ActuatorDesignModel& model = o.model;
  const DesignEvaluator& ev = o.ev;
  const DesignResult& r = o.r;
  const DesignRecord& best = o.best;
  const DesignProblemFile& pf = model.problem();
  ordered_json s;
  s["problem"] = problem_file;
  s["name"] = pf.name;
  s["feasible_optimum_found"] = r.best != nullptr;
  s["objective_definition"] =
      "sum of weight * metric / reference; design metrics sum over the shifts of each shift's "
      "value aggregated over the friction cases (" + pf.friction.aggregation +
      (pf.friction.aggregation == "mean_sd" ? ", k_sigma " + FormatNumber(pf.friction.k_sigma) : "") +
      "), each shift with its own calibration optimised for all cases at once";
  ordered_json cases = ordered_json::array();
  for (const FrictionCase& c : model.cases()) cases.push_back({{"mu_s_factor", c.s()}, {"mu_k_factor", c.k()}});
  s["friction_cases"] = cases;
  s["optimum"] = RecordJson(model, ev, best);
  s["paper"] = RecordJson(model, ev, *r.paper);
  const double fo = ev.Objective(best), fp = ev.Objective(*r.paper);
  s["objective_optimum_minus_paper"] = J(fo - fp);
  s["global_stage"] = {{"algorithm", pf.solver.global}, {"status", r.global_status},
                       {"solver_calls", r.global_evaluations}};
  s["local_stage"] = {{"algorithm", pf.solver.local}, {"status", r.local_status},
                      {"solver_calls", r.local_evaluations},
                      {"integer_variables", "held at the global stage's best design"}};
  s["pareto_solver_calls"] = r.pareto_evaluations;
  s["designs"] = ev.Records().size();
  s["designs_evaluated_this_run"] = ev.evaluated();
  s["designs_from_store"] = ev.from_store();
  s["shift_calibrations_this_run"] = ev.task_runs();
  s["wall_time_s"] = r.wall_time_s;
  s["jobs"] = jobs;
  s["store"] = store_path;
  WriteTextFile(out.Path("summary.json"), s.dump(2) + "\n");
}

// runs/<shift>_paper, runs/<shift>_optimum and shifts/<shift>.html (nominal friction); returns
// the run folders and the report's links to the per-shift pages.
std::vector<std::string> WriteShiftRuns(const DesignOutputs& o, std::ostringstream* links_out) {
  namespace fs = std::filesystem;
  const AtomicDir& out = o.out;
  const ActuatorDesignModel& model = o.model;
  const DesignResult& r = o.r;
  const DesignRecord& best = o.best;
  const std::vector<std::string>& tn = o.tn;
  std::vector<std::string> runs;
  std::ostringstream& links = *links_out;
  fs::create_directories(out.Path("shifts"));
  for (std::size_t t = 0; t < tn.size(); ++t) {
    std::vector<RunData> pair;
    for (int pass = 0; pass < 2; ++pass) {
      const DesignRecord& d = pass == 0 ? *r.paper : best;
      Scenario sc = model.ShiftScenario(t, d.x, d.tasks[t].calibration);
      sc.name = tn[t] + (pass == 0 ? "_paper" : "_optimum");
      const SimulateOutcome o = Simulate(sc);
      const std::string run = out.Path("runs/" + sc.name);
      WriteRunFolder(run, sc, o);
      runs.push_back(run);
      pair.push_back(LoadRunFolder(run));
      pair.back().dir = "../runs/" + sc.name;  // as published, relative to shifts/
    }
    ReportOptions ro;
    ro.title = "wedgeshift design: " + tn[t] + ", paper design vs optimum (nominal friction)";
    WriteTextFile(out.Path("shifts/" + tn[t] + ".html"), RenderHtmlReport(pair, ro));
    links << "<li><a href=\"shifts/" << tn[t] << ".html\">" << HtmlEscape(tn[t])
          << ": paper design vs optimum</a></li>\n";
  }
  return runs;
}

// report.html: the run report of every shift run, then the design tables and plots.
void WriteReport(const DesignOutputs& o, const std::vector<std::string>& runs,
                 const std::string& links) {
  namespace fs = std::filesystem;
  const AtomicDir& out = o.out;
  const ActuatorDesignModel& model = o.model;
  const DesignEvaluator& ev = o.ev;
  const DesignResult& r = o.r;
  const DesignRecord& best = o.best;
  const std::vector<DesignVariableInfo>& vars = o.vars;
  std::vector<RunData> data;
  for (const std::string& d : runs) {
    data.push_back(LoadRunFolder(d));
    data.back().dir = "runs/" + fs::path(d).filename().string();  // not the staging path
  }
  ReportOptions ro;
  ro.title = "wedgeshift design: " + model.problem().name;
  std::string html = RenderHtmlReport(data, ro);
  std::ostringstream x;
  x << "<h2>Design optimum vs paper design</h2>\n<table id=\"design\" class=\"metrics\">\n"
    << "<tr><th>quantity</th><th>paper</th><th>optimum</th></tr>\n";
  for (std::size_t i = 0; i < vars.size(); ++i)
    x << "<tr><td>" << HtmlEscape(vars[i].name) << "</td><td>" << FormatRounded(r.paper->x[i]) << "</td><td>"
      << FormatRounded(best.x[i]) << "</td></tr>\n";
  x << "<tr><td>objective</td><td>" << FormatRounded(ev.Objective(*r.paper)) << "</td><td>"
    << FormatRounded(ev.Objective(best)) << "</td></tr>\n";
  for (const auto& m : DesignMetricNames())
    x << "<tr><td>" << m << "</td><td>" << FormatRounded(r.paper->Metric(m)) << "</td><td>"
      << FormatRounded(best.Metric(m)) << "</td></tr>\n";
  for (std::size_t c = 0; c < best.g.size(); ++c)
    x << "<tr><td>" << HtmlEscape(best.constraint_names[c]) << " (scaled, &lt;= 0 holds)</td><td>"
      << (c < r.paper->g.size() ? FormatRounded(r.paper->g[c]) : "") << "</td><td>"
      << FormatRounded(best.g[c]) << "</td></tr>\n";
  x << "</table>\n<h2>Pareto front (epsilon-constraint sweep)</h2>\n";
  std::vector<Dot> pd;
  for (const ParetoPoint& p : r.pareto)
    if (p.record != nullptr)
      pd.push_back({p.record->Metric("shift_time_s"), p.record->Metric("electrical_energy_J"),
                    p.record->Metric("self_locking_margin_rel"), p.non_dominated,
                    "E <= " + FormatRounded(p.energy_level) + " J, margin >= " +
                        FormatRounded(p.margin_level)});
  x << ScatterSvg("pareto", pd, "sum of robust shift times, s", "electrical energy, J",
                  "self-locking margin (ringed: non-dominated)");
  // Objective over α × n from every feasible evaluated design.
  std::size_t ia = vars.size(), in = vars.size();
  for (std::size_t i = 0; i < vars.size(); ++i) {
    if (vars[i].name == "alpha_deg") ia = i;
    if (vars[i].name == "n") in = i;
  }
  if (ia < vars.size() && in < vars.size()) {
    std::vector<Dot> ad;
    for (const DesignRecord* d : ev.Records())
      if (d->ok && std::isfinite(ev.Objective(*d)))
        ad.push_back({d->x[ia], d->x[in], ev.Objective(*d), d == &best || d == r.paper,
                      (d == r.paper ? "paper design, objective " : "objective ") +
                          FormatRounded(ev.Objective(*d)) + (ev.Feasible(*d) ? "" : ", infeasible"),
                      !ev.Feasible(*d)});
    x << "<h2>Objective over alpha x n (every evaluated design; rings: infeasible; black "
         "outline: paper design and optimum)</h2>\n"
      << ScatterSvg("alpha_n", ad, "alpha, deg", "n", "objective");
  }
  x << "<h2>Per shift</h2>\n<ul>\n" << links << "</ul>\n";
  const std::size_t body = html.rfind("</body>");
  html.insert(body == std::string::npos ? html.size() : body, x.str());
  WriteTextFile(out.Path("report.html"), html);
}

}  // namespace

std::string DesignOverlayYaml(const ActuatorDesignModel& model, const DesignRecord& d,
                              const std::string& comment) {
  std::ostringstream o;
  o << "# " << comment << "\n"
    << "# Every key under set: is a dual-wedge hardware key, set on every wedge actuator of every\n"
    << "# shift of the problem (as --set powertrain.wedge_actuators[k].hardware.<key>=<value>).\n"
    << "name: " << model.problem().name << "_optimum\nset:\n";
  const auto v = model.variables();
  for (std::size_t i = 0; i < v.size(); ++i)
    o << "  " << v[i].name << ": "
      << (v[i].integer ? std::to_string(std::lround(d.x[i])) : FormatNumber(d.x[i])) << "\n";
  return o.str();
}

void WriteDesignOutputs(const AtomicDir& out, const ActuatorDesignModel& model,
                        const DesignEvaluator& ev, const DesignResult& r,
                        const std::string& problem_file, const std::string& store_path,
                        std::size_t jobs) {
  const DesignRecord& best = r.best != nullptr ? *r.best : *r.paper;
  const DesignOutputs o{out, model, ev, r, best, model.variables(), model.task_names()};
  WriteTextFile(out.Path("design.yaml"),
            DesignOverlayYaml(model, best,
                              (r.best != nullptr ? "Optimum design of " : "NO FEASIBLE DESIGN; paper design of ") +
                                  problem_file + " (wedgeshift design)"));
  WriteCalibrations(o, problem_file);
  WriteEvaluationsCsv(o);
  WriteParetoCsv(o);
  WriteSummaryJson(o, problem_file, store_path, jobs);
  std::ostringstream links;
  const std::vector<std::string> runs = WriteShiftRuns(o, &links);
  WriteReport(o, runs, links.str());
}

}  // namespace wedgeshift
