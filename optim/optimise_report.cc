#include "optim/optimise_report.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "io/run_output.h"
#include "io/html_report.h"
#include "io/output_files.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {
namespace {

// Best feasible objective over evaluations, as an inline SVG polyline.
std::string ConvergenceSvg(const OptimResult& r) {
  std::vector<std::pair<double, double>> pts;
  for (const HistoryRow& h : r.history)
    if (std::isfinite(h.best_feasible)) pts.push_back({double(h.evaluations), h.best_feasible});
  std::ostringstream o;
  o << "<h2>Convergence</h2>\n";
  if (pts.size() < 2) {
    o << "<p class=\"dim\">" << (pts.empty() ? "No feasible point was evaluated." : "One point.")
      << "</p>\n";
    return o.str();
  }
  double x0 = pts.front().first, x1 = pts.back().first, y0 = pts[0].second, y1 = y0;
  for (auto& p : pts) {
    y0 = std::min(y0, p.second);
    y1 = std::max(y1, p.second);
  }
  if (x1 <= x0) x1 = x0 + 1;
  if (y1 <= y0) y1 = y0 + 1e-12 + std::abs(y0) * 1e-6;
  const double W = 640, H = 240, L = 70, B = 30;
  o << "<svg id=\"convergence\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W + L + 10
    << "\" height=\"" << H + B + 10 << "\"><rect x=\"" << L << "\" y=\"5\" width=\"" << W
    << "\" height=\"" << H << "\" fill=\"none\" stroke=\"#999\"/><path class=\"series\" "
    << "data-signal=\"best_feasible_objective\" fill=\"none\" stroke=\"#1f77b4\" d=\"";
  for (std::size_t i = 0; i < pts.size(); ++i)
    o << (i ? " L" : "M") << L + W * (pts[i].first - x0) / (x1 - x0) << ","
      << 5 + H * (1 - (pts[i].second - y0) / (y1 - y0));
  o << "\"/><text x=\"" << L - 5 << "\" y=\"15\" text-anchor=\"end\" font-size=\"11\">"
    << FormatRounded(y1) << "</text><text x=\"" << L - 5 << "\" y=\"" << H + 5
    << "\" text-anchor=\"end\" font-size=\"11\">" << FormatRounded(y0) << "</text><text x=\""
    << L + W / 2 << "\" y=\"" << H + 25 << "\" text-anchor=\"middle\" font-size=\"12\">"
    << "evaluations (" << x0 << " to " << x1 << "); best feasible objective</text></svg>\n";
  return o.str();
}

std::string Value(const std::vector<Metric>& ms, const std::string& key) {
  for (const Metric& m : ms)
    if (m.key == key) return FormatRounded(m.value);
  return "&#8212;";
}

}  // namespace

void WriteOptimiseReport(const std::string& dir, const ShiftProblem& problem,
                         const std::vector<ShiftProblem::Detail>& before,
                         const std::vector<ShiftProblem::Detail>& after, const OptimResult& r) {
  std::vector<std::string> runs;
  for (std::size_t k = 0; k < problem.num_points(); ++k) {
    const std::string sfx = problem.num_points() > 1 ? "_" + problem.point_name(k) : "";
    for (int pass = 0; pass < 2; ++pass) {
      const ShiftProblem::Detail& d = pass == 0 ? before[k] : after[k];
      Scenario sc = d.scenario;
      sc.name = (pass == 0 ? "before" : "after") + sfx;
      SimulateOutcome out = d.outcome;
      out.result.scenario = sc.name;
      const std::string run = dir + "/runs/" + sc.name;
      WriteRunFolder(run, sc, out);
      runs.push_back(run);
    }
  }
  std::vector<RunData> data;
  for (const std::string& d : runs) data.push_back(LoadRunFolder(d));
  ReportOptions ro;
  ro.title = "wedgeshift optimise: " + problem.problem().name + " (" + r.solver + ")";
  std::string html = RenderHtmlReport(data, ro);
  std::ostringstream extra;
  extra << "<h2>Optimisation</h2>\n<p>Solver " << HtmlEscape(r.solver) << ", status " << HtmlEscape(r.status)
        << ", " << r.evaluations << " evaluations, "
        << (r.exact_gradients > 0 ? std::to_string(r.exact_gradients) + " exact gradients (" +
                                        std::to_string(r.fd_fallbacks) + " by differences), "
                                  : std::string())
        << FormatRounded(r.wall_time_s) << " s; "
        << (r.feasible ? "feasible." : "<b>no feasible point</b>: " + HtmlEscape(r.infeasible_reason))
        << "</p>\n<table id=\"optimisation\" class=\"metrics\">\n<tr><th>quantity</th>"
        << "<th>before</th><th>after</th></tr>\n";
  extra << "<tr><td>objective</td><td>" << (r.value0.ok ? FormatRounded(r.value0.f) : "failed")
        << "</td><td>" << (r.value.ok ? FormatRounded(r.value.f) : "failed") << "</td></tr>\n";
  const auto names = problem.variable_names();
  for (std::size_t i = 0; i < names.size() && i < r.x.size(); ++i)
    extra << "<tr><td>" << HtmlEscape(names[i]) << "</td><td>" << FormatRounded(r.x0[i]) << "</td><td>"
          << FormatRounded(r.x[i]) << "</td></tr>\n";
  const auto cn = problem.constraint_names();
  for (std::size_t c = 0; c < cn.size(); ++c)
    extra << "<tr><td>" << HtmlEscape(cn[c]) << " (scaled, &lt;= 0 holds)</td><td>"
          << (r.value0.ok ? FormatRounded(r.value0.g[c]) : "&#8212;") << "</td><td>"
          << (r.value.ok ? FormatRounded(r.value.g[c]) : "&#8212;") << "</td></tr>\n";
  for (std::size_t k = 0; k < problem.num_points(); ++k)
    for (const char* key : {"shift.shift_time_s", "shift.jerk_rms_m_s3", "shift.jerk_peak_m_s3",
                            "shift.peak_current_A", "shift.output_torque_dip_Nm",
                            "shift.engine_flare_rpm", "shift.tie_up_torque_Nm",
                            "shift.oncoming_peak_F_n_N"})
      extra << "<tr><td>" << key
            << (problem.num_points() > 1 ? " @ " + HtmlEscape(problem.point_name(k)) : "") << "</td><td>"
            << Value(before[k].metrics, key) << "</td><td>" << Value(after[k].metrics, key)
            << "</td></tr>\n";
  for (const auto& m : before.empty() ? std::vector<Metric>{} : before[0].metrics)
    if (m.key.rfind("shift.friction_energy.", 0) == 0 ||
        m.key.rfind("shift.electrical_energy.", 0) == 0)
      extra << "<tr><td>" << m.key << "</td><td>" << FormatRounded(m.value) << "</td><td>"
            << Value(after[0].metrics, m.key) << "</td></tr>\n";
  extra << "</table>\n" << ConvergenceSvg(r);
  const std::size_t body = html.rfind("</body>");
  html.insert(body == std::string::npos ? html.size() : body, extra.str());
  WriteTextFile(dir + "/report.html", html);
}

}  // namespace wedgeshift
