#include "io/html_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/atomic_dir.h"
#include "io/output_files.h"
#include "io/report_charts.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

const double* RunData::Metric(const std::string& key) const {
  for (const auto& kv : metrics)
    if (kv.first == key) return &kv.second;
  return nullptr;
}

namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

std::string Printf(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  std::string s = buf;
  if (StartsWith(s, "-0") && s.find_first_not_of("-0.") == std::string::npos)
    s.erase(0, 1);  // no "-0" on an axis or in the table
  return s;
}

// 4 significant digits, as the metrics table shows every number.
std::string Sig4(double v) { return Printf("%.4g", v); }

std::string JsonType(const ordered_json& j) { return j.type_name(); }

void Flatten(const ordered_json& j, const std::string& prefix,
             std::vector<std::pair<std::string, double>>* out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    const ordered_json& v = it.value();
    if (v.is_object()) {
      Flatten(v, key, out);
    } else if (v.is_number()) {
      out->emplace_back(key, v.get<double>());
    } else if (v.is_boolean()) {
      out->emplace_back(key, v.get<bool>() ? 1.0 : 0.0);
    }
    // Strings and lists below the top level carry no metric value.
  }
}

// ---- Which columns feed which panel ----------------------------------------------------------

// `column` is `signal` itself or `<prefix>_<signal>` (CB26_F_n_N for F_n_N).
bool MatchesSignal(const std::string& column, const std::string& signal) {
  return column == signal || EndsWith(column, "_" + signal);
}

bool HasColumnWithPrefix(const CsvTable& t, const std::string& prefix,
                         const std::vector<std::string>& signals) {
  for (const std::string& s : signals)
    if (t.HasColumn(prefix + s)) return true;
  return false;
}

// Slip of the clutches that have an actuator in this run (the on-coming and off-going clutch of a
// shift): X_slip_rpm when the run also logs X_F_n_N, X_current_A, X_pressure_bar or X_theta_m_rad.
// The open clutches of the gearbox spin at thousands of rpm and would flatten the plot. A run with
// slip columns but no actuated clutch (a dyno log) shows them all.
std::vector<std::string> SlipColumns(const CsvTable& t) {
  static const std::vector<std::string> kActuatorSignals = {"F_n_N", "current_A", "pressure_bar",
                                                            "theta_m_rad"};
  std::vector<std::string> all, actuated;
  for (const std::string& c : t.columns) {
    if (!MatchesSignal(c, "slip_rpm")) continue;
    all.push_back(c);
    const std::string prefix = c.substr(0, c.size() - std::string("slip_rpm").size());
    if (prefix.empty() || HasColumnWithPrefix(t, prefix, kActuatorSignals)) actuated.push_back(c);
  }
  return actuated.empty() ? all : actuated;
}

struct PanelSpec {
  std::string title;   // without the letter
  std::string y_axis;  // quantity and unit
  std::function<std::vector<std::string>(const CsvTable&)> columns;
};

std::function<std::vector<std::string>(const CsvTable&)> BySignal(const std::string& signal) {
  return [signal](const CsvTable& t) {
    std::vector<std::string> r;
    for (const std::string& c : t.columns)
      if (c != "time_s" && MatchesSignal(c, signal)) r.push_back(c);
    return r;
  };
}

// Display unit of a unit-suffixed column name, longest suffix first.
std::string UnitOf(const std::string& column) {
  static const std::vector<std::pair<std::string, std::string>> kUnits = {
      {"_rad_s2", "rad/s²"}, {"_rad_s", "rad/s"}, {"_m_s2", "m/s²"},   {"_m_s", "m/s"},
      {"_N_per_m", "N/m"},   {"_kgm2", "kg·m²"},  {"_Nm", "N·m"},      {"_rpm", "rpm"},
      {"_bar", "bar"},       {"_kmh", "km/h"},    {"_pct", "%"},       {"_deg", "°"},
      {"_rad", "rad"},       {"_ohm", "Ω"},       {"_A", "A"},         {"_V", "V"},
      {"_W", "W"},           {"_J", "J"},         {"_N", "N"},         {"_mm", "mm"},
      {"_m", "m"},           {"_s", "s"},         {"_K", "K"},         {"_C", "°C"}};
  for (const auto& u : kUnits)
    if (EndsWith(column, u.first)) return u.second;
  return "";
}

std::vector<PanelSpec> Panels(const ReportOptions& options) {
  // The paper's Figs 11–13: current and motor angle, wedge speeds, force, slip and output torque.
  std::vector<PanelSpec> p = {
      {"Motor current i", "i [A]", BySignal("current_A")},
      {"Motor angle θ_m", "θ_m [rad]", BySignal("theta_m_rad")},
      {"Wedge rotary speed θ̇_wb", "θ̇_wb [rad/s]", BySignal("theta_wb_dot_rad_s")},
      {"Wedge translational speed Ṡ_wb", "Ṡ_wb [m/s]", BySignal("S_wb_dot_m_s")},
      {"Normal force F_n", "F_n [N]", BySignal("F_n_N")},
      {"Clutch slip (actuated clutches)", "slip [rpm]", SlipColumns},
      {"Output torque", "T_out [N·m]", BySignal("output_torque_Nm")},
      {"Hydraulic pressure p", "p [bar]", BySignal("pressure_bar")},
  };
  for (const std::string& s : options.extra_signals) {
    const std::string unit = UnitOf(s);
    p.push_back({s, unit.empty() ? s : s + " [" + unit + "]", BySignal(s)});
  }
  return p;
}

// ---- Axes -------------------------------------------------------------------------------------

struct Axis {
  double lo = 0, hi = 1, step = 0.2;
  std::vector<double> ticks;
};

double NiceStep(double raw) {
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double nice = f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 2.5 ? 2.5 : f <= 5.0 ? 5.0 : 10.0;
  return nice * mag;
}

// About `target` ticks; the axis ends on ticks so the plot is framed like the paper's.
Axis NiceAxis(double lo, double hi, int target) {
  if (!(hi > lo)) {
    const double d = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= d;
    hi += d;
  }
  Axis a;
  a.step = NiceStep((hi - lo) / target);
  a.lo = std::floor(lo / a.step + 1e-9) * a.step;
  a.hi = std::ceil(hi / a.step - 1e-9) * a.step;
  for (int i = 0;; ++i) {
    const double t = a.lo + i * a.step;
    if (t > a.hi + 0.5 * a.step) break;
    a.ticks.push_back(std::abs(t) < 1e-12 * a.step ? 0.0 : t);
  }
  return a;
}

std::string TickLabel(double v, const Axis& a) {
  const double big = std::max(std::abs(a.lo), std::abs(a.hi));
  if (a.step < 1e-4 || big >= 1e6) return Printf("%.3g", v);
  // As many decimals as the step needs: 250 → 0, 2.5 → 1, 0.025 → 3.
  int decimals = 0;
  while (decimals < 8) {
    const double scaled = a.step * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * scaled) break;
    ++decimals;
  }
  char format[16];
  std::snprintf(format, sizeof format, "%%.%df", decimals);
  return Printf(format, v);
}

// ---- Series and panels ------------------------------------------------------------------------

const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
const char* const kDashes[] = {"", "7 4", "2 3", "9 3 2 3"};

std::string Colour(std::size_t run) { return kColours[run % (sizeof kColours / sizeof *kColours)]; }

struct Series {
  std::size_t run = 0;
  std::size_t index_in_run = 0;  // which of this run's columns in the panel: the dash pattern
  std::string column;
  std::vector<double> t, y;      // downsampled
};

struct Panel {
  std::string title, y_axis;
  std::vector<Series> series;
};

std::vector<std::string> RunLabels(const std::vector<RunData>& runs) {
  std::vector<std::string> labels;
  for (const RunData& r : runs) {
    std::size_t same = 0;
    for (const RunData& o : runs) same += o.scenario == r.scenario ? 1 : 0;
    std::string folder = fs::path(r.dir).lexically_normal().filename().string();
    if (folder.empty()) folder = fs::path(r.dir).lexically_normal().parent_path().filename().string();
    labels.push_back(same > 1 ? r.scenario + " (" + (folder.empty() ? r.dir : folder) + ")"
                              : r.scenario);
  }
  // Same scenario and same folder name in different places: number them.
  for (std::size_t i = 0; i < labels.size(); ++i)
    for (std::size_t j = i + 1; j < labels.size(); ++j)
      if (labels[j] == labels[i]) labels[j] += " #" + std::to_string(j + 1);
  return labels;
}

std::vector<Panel> BuildPanels(const std::vector<RunData>& runs, const ReportOptions& options) {
  std::vector<Panel> panels;
  const std::vector<PanelSpec> specs = Panels(options);
  const std::size_t builtin = specs.size() - options.extra_signals.size();
  for (std::size_t k = 0; k < specs.size(); ++k) {
    Panel panel{specs[k].title, specs[k].y_axis, {}};
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const CsvTable& t = runs[r].trajectory;
      const std::vector<std::string> columns = specs[k].columns(t);
      const std::size_t it = t.ColumnIndex("time_s");
      for (std::size_t c = 0; c < columns.size(); ++c) {
        const std::size_t ic = t.ColumnIndex(columns[c]);
        std::vector<double> y(t.rows.size());
        for (std::size_t i = 0; i < t.rows.size(); ++i) y[i] = t.rows[i][ic];
        Series s;
        s.run = r;
        s.index_in_run = c;
        s.column = columns[c];
        for (std::size_t i : DownsampleMinMax(y, options.max_points)) {
          s.t.push_back(t.rows[i][it]);
          s.y.push_back(y[i]);
        }
        if (!s.t.empty()) panel.series.push_back(std::move(s));
      }
    }
    if (panel.series.empty()) {
      if (k >= builtin) {
        std::string msg = "signal '" + specs[k].title + "': no run has a column named so or "
                          "ending in '_" + specs[k].title + "'; columns of " + runs[0].dir + ": ";
        for (std::size_t i = 0; i < runs[0].trajectory.columns.size(); ++i)
          msg += (i ? ", " : "") + runs[0].trajectory.columns[i];
        throw InputError(msg);
      }
      continue;  // a panel no run has
    }
    panels.push_back(std::move(panel));
  }
  return panels;
}

void RenderPanel(const Panel& p, char letter, const std::vector<std::string>& labels,
                 std::ostream& o) {
  // Geometry in SVG user units; the SVG scales to the grid cell.
  const double W = 600, left = 74, right = 14, top = 34, plot_h = 240, axis_h = 42;
  const double plot_w = W - left - right;
  double t0 = p.series[0].t.front(), t1 = t0, y0 = p.series[0].y.front(), y1 = y0;
  for (const Series& s : p.series) {
    for (double v : s.t) { t0 = std::min(t0, v); t1 = std::max(t1, v); }
    for (double v : s.y) { y0 = std::min(y0, v); y1 = std::max(y1, v); }
  }
  const Axis ax = NiceAxis(t0, t1, 6), ay = NiceAxis(y0, y1, 5);
  const auto X = [&](double t) { return left + (t - ax.lo) / (ax.hi - ax.lo) * plot_w; };
  const auto Y = [&](double y) { return top + plot_h - (y - ay.lo) / (ay.hi - ay.lo) * plot_h; };

  // Legend below the axis: as many columns as the longest label allows.
  std::size_t longest = 0;
  std::vector<std::string> legend;
  for (const Series& s : p.series) {
    legend.push_back(labels[s.run] + ": " + s.column);
    longest = std::max(longest, legend.back().size());
  }
  const double item_w = 40 + 6.9 * static_cast<double>(longest);  // 11 px DejaVu Sans
  const std::size_t per_row =
      std::max<std::size_t>(1, static_cast<std::size_t>((W - left) / std::max(item_w, 1.0)));
  const std::size_t rows = (legend.size() + per_row - 1) / per_row;
  const double legend_top = top + plot_h + axis_h;
  const double H = legend_top + 18.0 * static_cast<double>(rows) + 6;

  o << "<div class=\"panel\"><svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 "
    << W << " " << H << "\" width=\"" << W << "\" height=\"" << H << "\" role=\"img\">\n";
  o << "<text class=\"title\" x=\"" << left << "\" y=\"20\">(" << letter << ") "
    << HtmlEscape(p.title) << "</text>\n";
  o << "<rect class=\"frame\" x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w
    << "\" height=\"" << plot_h << "\"/>\n";
  o << "<g class=\"xaxis\">\n";
  for (double t : ax.ticks) {
    const std::string x = Printf("%.1f", X(t));
    o << "<line class=\"grid\" x1=\"" << x << "\" y1=\"" << top << "\" x2=\"" << x << "\" y2=\""
      << top + plot_h << "\"/><text class=\"tick\" x=\"" << x << "\" y=\"" << top + plot_h + 15
      << "\" text-anchor=\"middle\">" << TickLabel(t, ax) << "</text>\n";
  }
  o << "<text class=\"label\" x=\"" << left + plot_w / 2 << "\" y=\"" << top + plot_h + 34
    << "\" text-anchor=\"middle\">time [s]</text>\n</g>\n<g class=\"yaxis\">\n";
  for (double v : ay.ticks) {
    const std::string y = Printf("%.1f", Y(v));
    o << "<line class=\"grid\" x1=\"" << left << "\" y1=\"" << y << "\" x2=\"" << left + plot_w
      << "\" y2=\"" << y << "\"/><text class=\"tick\" x=\"" << left - 5 << "\" y=\"" << y
      << "\" dy=\"4\" text-anchor=\"end\">" << TickLabel(v, ay) << "</text>\n";
  }
  o << "<text class=\"label\" transform=\"translate(14," << top + plot_h / 2
    << ") rotate(-90)\" text-anchor=\"middle\">" << HtmlEscape(p.y_axis) << "</text>\n</g>\n";
  for (const Series& s : p.series) {
    std::ostringstream d;
    for (std::size_t i = 0; i < s.t.size(); ++i)
      d << (i ? " L" : "M") << Printf("%.2f", X(s.t[i])) << "," << Printf("%.2f", Y(s.y[i]));
    const char* dash = kDashes[s.index_in_run % (sizeof kDashes / sizeof *kDashes)];
    o << "<path class=\"series\" data-run=\"" << HtmlEscape(labels[s.run]) << "\" data-signal=\""
      << HtmlEscape(s.column) << "\" data-points=\"" << s.t.size() << "\" stroke=\""
      << Colour(s.run) << "\"" << (*dash ? std::string(" stroke-dasharray=\"") + dash + "\"" : "")
      << " d=\"" << d.str() << "\"/>\n";
  }
  o << "<g class=\"legend\">\n";
  for (std::size_t i = 0; i < legend.size(); ++i) {
    const double x = left + static_cast<double>(i % per_row) * item_w;
    const double y = legend_top + 18.0 * static_cast<double>(i / per_row) + 9;
    const Series& s = p.series[i];
    const char* dash = kDashes[s.index_in_run % (sizeof kDashes / sizeof *kDashes)];
    o << "<line x1=\"" << x << "\" y1=\"" << y - 4 << "\" x2=\"" << x + 26 << "\" y2=\"" << y - 4
      << "\" stroke=\"" << Colour(s.run) << "\" stroke-width=\"2\""
      << (*dash ? std::string(" stroke-dasharray=\"") + dash + "\"" : "")
      << "/><text class=\"tick\" x=\"" << x + 31 << "\" y=\"" << y << "\">" << HtmlEscape(legend[i])
      << "</text>\n";
  }
  o << "</g>\n</svg>";
}

// ---- Metrics table ----------------------------------------------------------------------------

bool IsPerSignalStatistic(const std::string& key) {
  return StartsWith(key, "max.") || StartsWith(key, "min.") || StartsWith(key, "final.");
}

void RenderMetrics(const std::vector<RunData>& runs, const std::vector<std::string>& labels,
                   std::ostream& o) {
  // Every key in first-seen order over the runs.
  std::vector<std::string> keys;
  std::set<std::string> seen;
  for (const RunData& r : runs)
    for (const auto& kv : r.metrics)
      if (seen.insert(kv.first).second) keys.push_back(kv.first);

  // The key scalars first (shift quality, energies, solver effort), present in any run.
  std::vector<std::string> main_rows, other_rows;
  std::set<std::string> shown;
  const auto add = [&](const std::string& k) {
    if (shown.insert(k).second) main_rows.push_back(k);
  };
  for (const std::string& k : keys)
    if (StartsWith(k, "shift.")) add(k);
  for (const std::string& k : keys)
    if (!IsPerSignalStatistic(k) && EndsWith(k, "_J")) add(k);
  for (const char* k : {"solver.steps", "solver.rhs_evals", "wall_time_s"})
    if (seen.count(k)) add(k);
  // Then whatever every run has.
  for (const std::string& k : keys) {
    if (shown.count(k)) continue;
    bool everywhere = true;
    for (const RunData& r : runs) everywhere = everywhere && r.Metric(k) != nullptr;
    if (everywhere) other_rows.push_back(k);
  }

  const auto header = [&]() {
    o << "<tr><th>metric</th>";
    for (const std::string& l : labels) o << "<th>" << HtmlEscape(l) << "</th>";
    o << "</tr>\n";
  };
  const auto row = [&](const std::string& k) {
    o << "<tr data-key=\"" << HtmlEscape(k) << "\"><td class=\"key\">" << HtmlEscape(k) << "</td>";
    for (const RunData& r : runs) {
      const double* v = r.Metric(k);
      o << "<td class=\"num\">" << (v ? Sig4(*v) : "—") << "</td>";
    }
    o << "</tr>\n";
  };
  o << "<h2>Metrics</h2>\n<table id=\"metrics\" class=\"metrics\">\n";
  header();
  o << "<tr data-key=\"completed\"><td class=\"key\">completed</td>";
  for (const RunData& r : runs)
    o << "<td class=\"" << (r.completed ? "ok" : "fail") << "\">" << (r.completed ? "yes" : "no")
      << "</td>";
  o << "</tr>\n";
  for (const std::string& k : main_rows) row(k);
  o << "</table>\n";
  if (!other_rows.empty()) {
    o << "<details><summary>Other metrics every run has (" << other_rows.size()
      << ")</summary>\n<table id=\"metrics-common\" class=\"metrics\">\n";
    header();
    for (const std::string& k : other_rows) row(k);
    o << "</table>\n</details>\n";
  }
}

// The run report's own rules, after the shared ReportStyle() (io/report_charts.h).
const char* const kStyle =
    "ul.runs{padding-left:0;list-style:none;font-size:13px}ul.runs li{margin:3px 0}"
    "table.metrics th,table.metrics td{padding:2px 8px}"
    "td.key{font-family:'DejaVu Sans Mono',monospace}";

// ---- Interactive charts (dygraphs, io/report_charts.h) -------------------------------------

std::string ChartScriptsOf(const std::vector<RunData>& runs, const std::vector<Panel>& panels,
                           const std::vector<std::string>& labels) {
  std::vector<ChartPanel> charts;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const Panel& p = panels[k];
    const char letter = static_cast<char>(k < 26 ? 'a' + k : 'z');
    ChartPanel c;
    c.title = std::string("(") + letter + ") " + p.title;
    c.ylabel = p.y_axis;
    for (const Series& s : p.series)
      c.series.push_back({labels[s.run] + ": " + s.column, s.run, Colour(s.run),
                          kDashes[s.index_in_run % (sizeof kDashes / sizeof *kDashes)], s.t, s.y});
    charts.push_back(std::move(c));
  }
  double w[2];
  return ChartScripts(charts, ShiftWindow(runs, &w[0], &w[1]) ? w : nullptr);
}

std::string Render(const std::vector<RunData>& runs, const ReportOptions& options,
                   std::size_t* panel_count) {
  if (runs.empty()) throw InputError("report: no run folders given");
  if (options.max_points < 4)
    throw InputError("report: max_points " + std::to_string(options.max_points) +
                     " is below 4");
  const std::vector<std::string> labels = RunLabels(runs);
  const std::vector<Panel> panels = BuildPanels(runs, options);
  if (panel_count) *panel_count = panels.size();

  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>"
    << HtmlEscape(options.title) << "</title>\n<style>" << ReportStyle() << kStyle;
  o << ChartStyle();
  o << "</style>\n</head>\n<body>\n";
  o << "<h1>" << HtmlEscape(options.title) << "</h1>\n<h2>Runs</h2>\n<ul class=\"runs\">\n";
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const RunData& run = runs[r];
    const CsvTable& t = run.trajectory;
    o << "<li data-run=\"" << HtmlEscape(labels[r]) << "\" data-run-index=\"" << r
      << "\"><span class=\"swatch\" style=\"background:"
      << Colour(r) << "\"></span><b>" << HtmlEscape(labels[r]) << "</b> — ";
    if (run.completed)
      o << "<span class=\"ok\">completed</span>";
    else
      o << "<span class=\"fail\">not completed" << (run.error.empty() ? "" : ": ")
        << HtmlEscape(run.error) << "</span>";
    o << " <span class=\"dim\">(" << HtmlEscape(run.dir) << "; " << t.rows.size() << " samples";
    if (!t.rows.empty()) {
      const std::size_t it = t.ColumnIndex("time_s");
      o << ", t = " << Sig4(t.rows.front()[it]) << " … " << Sig4(t.rows.back()[it]) << " s";
    }
    o << "; " << run.event_count << " events)</span></li>\n";
  }
  o << "</ul>\n";
  o << "<h2>Signals</h2>\n<p class=\"dim\">One colour per run; a run's second and further "
       "columns in a panel are dashed. Series longer than "
    << options.max_points << " points keep the minimum and maximum of each bucket.</p>\n";
  o << ChartControls();
  o << "<div class=\"grid-panels\">\n";
  for (std::size_t k = 0; k < panels.size(); ++k) {
    RenderPanel(panels[k], static_cast<char>(k < 26 ? 'a' + k : 'z'), labels, o);
    o << ChartBox(k);  // the interactive chart of this panel; hidden until it is drawn
    o << "</div>\n";
  }
  o << "</div>\n";
  RenderMetrics(runs, labels, o);
  o << ChartScriptsOf(runs, panels, labels);
  o << "</body>\n</html>\n";
  return o.str();
}

}  // namespace

std::vector<std::size_t> DownsampleMinMax(const std::vector<double>& y, std::size_t max_points) {
  if (max_points < 4) max_points = 4;
  const std::size_t n = y.size();
  std::vector<std::size_t> keep;
  if (n <= max_points) {
    for (std::size_t i = 0; i < n; ++i) keep.push_back(i);
    return keep;
  }
  // Interior samples 1 .. n-2 in `buckets` contiguous runs.
  const std::size_t buckets = (max_points - 2) / 2;
  const std::size_t interior = n - 2;
  keep.push_back(0);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t begin = 1 + b * interior / buckets;
    const std::size_t end = 1 + (b + 1) * interior / buckets;
    if (begin >= end) continue;
    std::size_t imin = begin, imax = begin;
    for (std::size_t i = begin; i < end; ++i) {
      if (y[i] < y[imin]) imin = i;
      if (y[i] > y[imax]) imax = i;
    }
    keep.push_back(std::min(imin, imax));
    if (imax != imin) keep.push_back(std::max(imin, imax));
  }
  keep.push_back(n - 1);
  return keep;
}

RunData LoadRunFolder(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec))
    throw InputError(dir + ": run folder does not exist (a run folder is written by `wedgeshift "
                           "simulate ... --out DIR`)");
  if (!fs::is_directory(dir, ec))
    throw InputError(dir + ": is not a run folder (expected a folder holding trajectory.csv and "
                           "metrics.json)");
  const std::string csv = (fs::path(dir) / "trajectory.csv").string();
  const std::string json = (fs::path(dir) / "metrics.json").string();
  if (!fs::exists(csv, ec))
    throw InputError(dir + ": no trajectory.csv in the run folder (expected trajectory.csv and "
                           "metrics.json, as written by `wedgeshift simulate`)");
  if (!fs::exists(json, ec))
    throw InputError(dir + ": no metrics.json in the run folder (expected trajectory.csv and "
                           "metrics.json, as written by `wedgeshift simulate`)");

  RunData run;
  run.dir = dir;
  run.trajectory = ReadCsv(csv);  // names file, line and column of a bad cell
  if (!run.trajectory.HasColumn("time_s")) {
    std::string msg = csv + ": no column 'time_s'; a trajectory's time column is time_s; columns: ";
    for (std::size_t i = 0; i < run.trajectory.columns.size(); ++i)
      msg += (i ? ", " : "") + run.trajectory.columns[i];
    throw InputError(msg);
  }
  {
    // Plots and the time-window metrics assume time runs forward (a hand-edited or
    // concatenated file may not). Equal stamps are tolerated: event rows repeat a time,
    // and files written with fewer digits (before issue 12: %.10g) can round two close samples
    // of a long run to one text.
    const std::size_t it = run.trajectory.ColumnIndex("time_s");
    const auto& rows = run.trajectory.rows;
    for (std::size_t i = 1; i < rows.size(); ++i)
      if (rows[i][it] < rows[i - 1][it])
        throw InputError(csv + ": line " + std::to_string(run.trajectory.lines[i]) +
                         ": time_s " + FormatNumber(rows[i][it]) + " goes back from " +
                         FormatNumber(rows[i - 1][it]) + " on line " +
                         std::to_string(run.trajectory.lines[i - 1]) +
                         "; a trajectory's time_s must not decrease");
  }

  std::ifstream in(json);
  if (!in) throw InputError(json + ": cannot open");
  std::stringstream text;
  text << in.rdbuf();
  ordered_json j;
  try {
    j = ordered_json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line 1, column 1: ..."
    std::string what = e.what();
    const std::size_t at = what.find("] ");
    if (at != std::string::npos) what = what.substr(at + 2);
    throw InputError(json + ": not valid JSON: " + what);
  }
  if (!j.is_object())
    throw InputError(json + ": expected a JSON object of metrics, got " + JsonType(j));
  if (!j.contains("scenario") || !j["scenario"].is_string())
    throw InputError(json + ": key 'scenario' must be a string (the scenario name)" +
                     (j.contains("scenario") ? ", got " + JsonType(j["scenario"]) : ", missing"));
  if (!j.contains("completed") || !j["completed"].is_boolean())
    throw InputError(json + ": key 'completed' must be true or false" +
                     (j.contains("completed") ? ", got " + JsonType(j["completed"]) : ", missing"));
  run.scenario = j["scenario"].get<std::string>();
  run.completed = j["completed"].get<bool>();
  if (j.contains("error")) {
    if (!j["error"].is_string())
      throw InputError(json + ": key 'error' must be a string, got " + JsonType(j["error"]));
    run.error = j["error"].get<std::string>();
  }
  if (j.contains("events")) {
    if (!j["events"].is_array())
      throw InputError(json + ": key 'events' must be a list, got " + JsonType(j["events"]));
    run.event_count = j["events"].size();
  }
  ordered_json rest = j;
  for (const char* k : {"scenario", "completed", "error", "events"}) rest.erase(k);
  Flatten(rest, "", &run.metrics);
  return run;
}

bool ShiftWindow(const std::vector<RunData>& runs, double* t0, double* t1) {
  bool any = false, data = false;
  double lo = 0, hi = 0, first = 0, last = 0;
  for (const RunData& r : runs) {
    const CsvTable& t = r.trajectory;
    if (!t.rows.empty() && t.HasColumn("time_s")) {
      const std::size_t it = t.ColumnIndex("time_s");
      first = data ? std::min(first, t.rows.front()[it]) : t.rows.front()[it];
      last = data ? std::max(last, t.rows.back()[it]) : t.rows.back()[it];
      data = true;
    }
    const double* command = r.Metric("shift.command_time_s");
    if (command == nullptr) continue;
    const double* shift_time = r.Metric("shift.shift_time_s");
    const double* window_end = r.Metric("shift.window_end_s");
    double lock = *command;
    if (shift_time != nullptr)
      lock = *command + *shift_time;
    else if (window_end != nullptr)
      lock = *window_end;  // the shift did not lock: all the shift metrics looked at
    lo = any ? std::min(lo, *command - 0.2) : *command - 0.2;
    hi = any ? std::max(hi, lock + 0.5) : lock + 0.5;
    any = true;
  }
  if (!any) return false;
  if (data) {
    lo = std::max(lo, first);
    hi = std::min(hi, last);
  }
  if (!(hi > lo)) return false;
  *t0 = lo;
  *t1 = hi;
  return true;
}

std::string RenderHtmlReport(const std::vector<RunData>& runs, const ReportOptions& options) {
  return Render(runs, options, nullptr);
}

std::size_t WriteHtmlReport(const std::vector<std::string>& run_dirs, const std::string& out_file,
                            const ReportOptions& options) {
  if (run_dirs.empty()) throw InputError("report: no run folders given");
  std::vector<RunData> runs;
  for (const std::string& d : run_dirs) runs.push_back(LoadRunFolder(d));
  std::size_t panels = 0;
  const std::string html = Render(runs, options, &panels);
  try {
    WriteFileAtomically(out_file, html);  // a reader never sees half a report
  } catch (const InputError&) {
    throw InputError(out_file + ": cannot write the report");
  }
  return panels;
}

}  // namespace wedgeshift
