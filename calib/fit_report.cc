#include "calib/fit_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "io/html_report.h"
#include "io/output_files.h"
#include "io/report_charts.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

namespace {

std::string F(double v, int digits = 4) {
  if (!std::isfinite(v)) return "–";
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

struct Line {
  const std::vector<double>* x;
  const std::vector<double>* y;
  std::string color, cls;
  bool dots = false;
};

constexpr int kW = 560, kH = 220, kL = 60, kR = 10, kT = 24, kB = 30;

void Plot(std::ostringstream& o, const std::string& title, const std::string& ylabel,
          const std::vector<Line>& lines) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const Line& l : lines)
    for (std::size_t i = 0; i < l.x->size(); ++i) {
      const double y = (*l.y)[i];
      if (!std::isfinite(y)) continue;
      x0 = std::min(x0, (*l.x)[i]);
      x1 = std::max(x1, (*l.x)[i]);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) { y0 -= 1; y1 += 1; }
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  const auto X = [&](double x) { return kL + (x - x0) / (x1 - x0) * (kW - kL - kR); };
  const auto Y = [&](double y) { return kT + (y1 - y) / (y1 - y0) * (kH - kT - kB); };
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << kW << " " << kH
    << "\" width=\"" << kW << "\" height=\"" << kH << "\">"
    << "<text class=\"title\" x=\"" << kL << "\" y=\"16\">" << HtmlEscape(title) << "</text>"
    << "<rect class=\"frame\" x=\"" << kL << "\" y=\"" << kT << "\" width=\"" << kW - kL - kR
    << "\" height=\"" << kH - kT - kB << "\"/>";
  for (int i = 0; i <= 4; ++i) {
    const double yv = y0 + (y1 - y0) * i / 4.0, xv = x0 + (x1 - x0) * i / 4.0;
    o << "<text class=\"tick\" x=\"" << kL - 4 << "\" y=\"" << Y(yv) + 4
      << "\" text-anchor=\"end\">" << F(yv, 3) << "</text>"
      << "<text class=\"tick\" x=\"" << X(xv) << "\" y=\"" << kH - kB + 14
      << "\" text-anchor=\"middle\">" << F(xv, 3) << "</text>";
  }
  o << "<text class=\"label\" x=\"" << kW - kR << "\" y=\"" << kH - 4
    << "\" text-anchor=\"end\">time_s</text><text class=\"label\" x=\"4\" y=\"16\">"
    << HtmlEscape(ylabel) << "</text>";
  for (const Line& l : lines) {
    const std::vector<std::size_t> keep = DownsampleMinMax(*l.y, 1200);
    if (l.dots) {
      o << "<g class=\"" << l.cls << "\" fill=\"" << l.color << "\">";
      for (std::size_t i : keep)
        if (std::isfinite((*l.y)[i]))
          o << "<circle cx=\"" << F(X((*l.x)[i]), 6) << "\" cy=\"" << F(Y((*l.y)[i]), 6)
            << "\" r=\"1\"/>";
      o << "</g>";
      continue;
    }
    o << "<path class=\"" << l.cls << "\" fill=\"none\" stroke=\"" << l.color
      << "\" stroke-width=\"1.3\" d=\"";
    bool pen = false;
    for (std::size_t i : keep) {
      if (!std::isfinite((*l.y)[i])) { pen = false; continue; }
      o << (pen ? "L" : "M") << F(X((*l.x)[i]), 6) << "," << F(Y((*l.y)[i]), 6);
      pen = true;
    }
    o << "\"/>";
  }
  o << "</svg>\n";
}

void Histogram(std::ostringstream& o, const std::string& title, const std::vector<double>& z,
               double s) {
  const int bins = 31;
  const double lim = 5.0 * std::max(1e-12, s);
  std::vector<int> h(bins, 0);
  int outside = 0;
  for (double v : z) {
    const int b = int(std::floor((v + lim) / (2 * lim) * bins));
    if (b < 0 || b >= bins) ++outside;
    else ++h[b];
  }
  const double width = 2 * lim / bins;
  const double peak = double(z.size()) * width / (std::sqrt(2 * M_PI) * std::max(1e-12, s));
  const double top = std::max(peak, double(*std::max_element(h.begin(), h.end()))) * 1.1;
  const auto X = [&](double x) { return kL + (x + lim) / (2 * lim) * (kW - kL - kR); };
  const auto Y = [&](double y) { return kT + (top - y) / top * (kH - kT - kB); };
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << kW << " " << kH
    << "\" width=\"" << kW << "\" height=\"" << kH << "\"><text class=\"title\" x=\"" << kL
    << "\" y=\"16\">" << HtmlEscape(title) << "</text><rect class=\"frame\" x=\"" << kL << "\" y=\""
    << kT << "\" width=\"" << kW - kL - kR << "\" height=\"" << kH - kT - kB << "\"/>";
  for (int b = 0; b < bins; ++b)
    o << "<rect class=\"bar\" fill=\"#8fb3d9\" x=\"" << F(X(-lim + b * width), 6) << "\" y=\""
      << F(Y(h[b]), 6) << "\" width=\"" << F(X(width) - X(0) - 1, 6) << "\" height=\""
      << F(Y(0) - Y(h[b]), 6) << "\"/>";
  o << "<path fill=\"none\" stroke=\"#c0392b\" stroke-width=\"1.5\" d=\"";
  for (int i = 0; i <= 100; ++i) {
    const double x = -lim + 2 * lim * i / 100.0;
    o << (i ? "L" : "M") << F(X(x), 6) << "," << F(Y(peak * std::exp(-0.5 * x * x / (s * s))), 6);
  }
  o << "\"/>";
  for (int i = -2; i <= 2; ++i)
    o << "<text class=\"tick\" x=\"" << X(i * lim / 2) << "\" y=\"" << kH - kB + 14
      << "\" text-anchor=\"middle\">" << F(i * lim / 2, 3) << "</text>";
  o << "<text class=\"label\" x=\"" << kW - kR << "\" y=\"" << kH - 4
    << "\" text-anchor=\"end\">(measured − fitted)/σ; " << outside
    << " outside</text></svg>\n";
}

std::string HeatColor(double r) {
  if (!std::isfinite(r)) return "#dddddd";
  const double a = std::min(1.0, std::abs(r));
  const int c = int(255 * (1 - a));
  char b[16];
  if (r >= 0) std::snprintf(b, sizeof b, "#ff%02x%02x", c, c);
  else std::snprintf(b, sizeof b, "#%02x%02xff", c, c);
  return b;
}

}  // namespace

std::string RenderFitReport(const PreparedFit& fit, const FitResult& r) {
  std::ostringstream o;
  const std::string title = "wedgeshift fit: " + fit.problem.name;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>"
    << HtmlEscape(title) << "</title>\n<style>"
    << ReportStyle()
    << "svg .title{font-size:13px}svg .tick{font-size:10px}svg .label{font-size:11px}"
       ".warn{color:#b00020}.legend span{margin-right:14px}.row{display:flex;flex-wrap:wrap;gap:8px}"
       ".row .panel{flex:1 1 560px;min-width:560px}.dim{color:#666}"
    << ChartStyle() << "</style>\n</head>\n<body>\n<h1>" << HtmlEscape(title) << "</h1>\n<p>Problem <code>"
    << HtmlEscape(fit.problem.file) << "</code>: <b" << (r.trustworthy ? "" : " class=\"warn\"")
    << ">" << HtmlEscape(r.status) << "</b> (" << HtmlEscape(r.status_message) << "; Ceres: "
    << HtmlEscape(r.termination) << ") after " << r.iterations
    << " iterations, cost " << F(r.cost_initial, 6) << " → " << F(r.cost_final, 6) << ", "
    << r.residuals << " residuals, residual variance s² = " << F(r.residual_variance, 4)
    << " (1 when the σ's are right), " << r.simulations << " simulations in "
    << F(r.wall_time_s, 3) << " s. Loss: " << HtmlEscape(fit.problem.loss.kind) << ".</p>\n";
  if (!r.warnings.empty()) {
    o << "<h2>Warnings</h2>\n<ul class=\"warn\">\n";
    for (const std::string& w : r.warnings) o << "<li>" << HtmlEscape(w) << "</li>\n";
    o << "</ul>\n";
  }
  if (!r.stages.empty()) {
    // The continuation over the data (calib/fit.h): stage −1 is the single solve that failed
    // the basin test, the last stage the whole window.
    o << "<h2>Continuation over the data</h2>\n<table class=\"stages\"><tr><th>stage</th>"
         "<th>window</th><th>iterations</th><th>cost</th><th>s²</th><th>Ceres</th>"
         "<th>held</th></tr>\n";
    for (const FitStageResult& st : r.stages)
      o << "<tr><td class=\"num\">" << (st.stage < 0 ? "single solve" : std::to_string(st.stage))
        << "</td><td class=\"num\">" << F(100.0 * st.window_fraction, 3) << " %</td><td class=\"num\">"
        << st.iterations << "</td><td class=\"num\">" << F(st.cost_initial, 6) << " → "
        << F(st.cost_final, 6) << "</td><td class=\"num\">" << F(st.residual_variance, 4)
        << "</td><td>" << HtmlEscape(st.status) << "</td><td>" << HtmlEscape(JoinList(st.held))
        << "</td></tr>\n";
    o << "</table>\n";
  }
  o << "<h2>Parameters</h2>\n<table class=\"params\"><tr><th>parameter</th><th>unit</th>"
       "<th>initial</th><th>fitted</th><th>σ</th><th>of it from the drives</th>"
       "<th>95 % interval</th><th>bounds</th>"
       "<th>identifiable</th></tr>\n";
  for (const FitParameterResult& p : r.parameters)
    o << "<tr><td><code>" << HtmlEscape(p.label) << "</code></td><td>" << HtmlEscape(p.unit)
      << "</td><td class=\"num\">" << F(p.initial, 6) << "</td><td class=\"num\">"
      << F(p.value, 6) << "</td><td class=\"num\">" << F(p.sigma, 3) << "</td><td class=\"num\">"
      << F(p.sigma_drive, 3) << "</td><td class=\"num\">["
      << F(p.lo95, 6) << ", " << F(p.hi95, 6) << "]</td><td class=\"num\">[" << F(p.lower, 4)
      << ", " << F(p.upper, 4) << "]" << (p.at_bound ? " <b>at bound</b>" : "") << "</td><td>"
      << (p.held ? "<b class=\"warn\">no: held, no fitted signal depends on it</b>"
                 : p.identifiable ? "yes" : "<b class=\"warn\">no</b>") << "</td></tr>\n";
  o << "</table>\n<h2>Correlation matrix</h2>\n";
  const int n = int(r.parameters.size());
  const int cell = 34, lab = 260;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"heatmap\" width=\"" << lab + n * cell + 10
    << "\" height=\"" << n * cell + 10 << "\">";
  for (int a = 0; a < n; ++a) {
    o << "<text class=\"tick\" x=\"" << lab - 6 << "\" y=\"" << a * cell + cell / 2 + 4
      << "\" text-anchor=\"end\">" << a + 1 << ". " << HtmlEscape(r.parameters[a].label) << "</text>";
    for (int b = 0; b < n; ++b) {
      const double c = r.correlation[a][b];
      o << "<rect x=\"" << lab + b * cell << "\" y=\"" << a * cell << "\" width=\"" << cell - 1
        << "\" height=\"" << cell - 1 << "\" fill=\"" << HeatColor(c) << "\"><title>"
        << HtmlEscape(r.parameters[a].label) << " / " << HtmlEscape(r.parameters[b].label) << ": " << F(c, 3)
        << "</title></rect><text class=\"tick\" x=\"" << lab + b * cell + cell / 2 << "\" y=\""
        << a * cell + cell / 2 + 4 << "\" text-anchor=\"middle\">" << F(c, 2) << "</text>";
    }
  }
  o << "</svg>\n<p class=\"legend\">Columns in the order of the rows. Red +1, white 0, blue −1.</p>\n";
  o << "<h2>Logs</h2>\n<p class=\"legend\"><span style=\"color:#888\">● measured (resampled)"
       "</span><span style=\"color:#999\">— initial</span><span style=\"color:#1f77b4\">— "
       "fitted</span></p>\n" << ChartControls();
  // Each log's measured / initial / fitted signal is also an interactive chart (the same as
  // the simulation reports': io/report_charts.h), all zoomed together; its SVG stays as
  // the fallback.
  std::vector<ChartPanel> charts;
  for (const FitBlockResult& b : r.blocks) {
    o << "<h3>" << HtmlEscape(b.log) << ": " << HtmlEscape(b.signal) << " (rms " << F(b.rms, 3) << " vs σ "
      << F(b.sigma, 3) << ", lag-1 autocorrelation " << F(b.rho1, 2) << ")</h3>\n<div class=\"row\">"
      << "<div class=\"panel\">";
    Plot(o, b.log + ": " + b.signal, b.signal,
         {{&b.time, &b.measured, "#888888", "measured", true},
          {&b.time, &b.initial, "#bbbbbb", "initial", false},
          {&b.time, &b.fitted, "#1f77b4", "fitted", false}});
    o << ChartBox(charts.size()) << "</div>";
    charts.push_back({b.log + ": " + b.signal, b.signal,
                      {{"measured", 0, "#888888", "", b.time, b.measured},
                       {"initial", 1, "#bbbbbb", "7 4", b.time, b.initial},
                       {"fitted", 2, "#1f77b4", "", b.time, b.fitted}}});
    std::vector<double> e(b.time.size()), z(b.time.size());
    for (std::size_t i = 0; i < e.size(); ++i) {
      e[i] = b.measured[i] - b.fitted[i];
      z[i] = e[i] / b.sigma;
    }
    Plot(o, "residual " + b.signal, "measured − fitted", {{&b.time, &e, "#c0392b", "residual", true}});
    Histogram(o, "histogram " + b.signal, z, std::sqrt(r.residual_variance));
    o << "</div>\n";
  }
  o << ChartScripts(charts, nullptr) << "</body>\n</html>\n";
  return o.str();
}

}  // namespace wedgeshift
