#include "studies/study_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "io/atomic_dir.h"
#include "io/output_files.h"
#include "io/report_charts.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "studies/analysis.h"
#include "studies/study_runner.h"

namespace wedgeshift {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string G(double v, int digits = 4) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string Csv(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return FormatNumber(v);
}

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                          "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
const char* Colour(std::size_t i) { return kColours[i % 10]; }

struct Range {
  double lo = 0, hi = 1;
};

Range RangeOf(const std::vector<double>& v) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double x : v)
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  if (!(lo <= hi)) return {0, 1};
  if (lo == hi) {
    const double d = lo == 0 ? 1 : std::abs(lo) * 0.05;
    return {lo - d, hi + d};
  }
  const double pad = 0.04 * (hi - lo);
  return {lo - pad, hi + pad};
}

std::vector<double> Ticks(Range r, int n = 5) {
  const double raw = (r.hi - r.lo) / n;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(r.lo / step) * step; v <= r.hi + 1e-9 * step; v += step)
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

// Tick label with enough digits to tell neighbouring ticks apart (3.9990, 3.9995, 4.0000).
std::string TickLabel(double v, const std::vector<double>& ticks) {
  if (ticks.size() < 2) return G(v);
  const double step = std::abs(ticks[1] - ticks[0]);
  double big = 0;
  for (double t : ticks) big = std::max(big, std::abs(t));
  const int digits = step > 0 && big > 0 ? std::max(3, static_cast<int>(std::ceil(std::log10(big / step))) + 2) : 4;
  return G(v, std::min(digits, 12));
}

// One plot area in an SVG: maps data to pixels and draws axes.
struct Plot {
  double x0, y0, w, h;  // pixel box of the plotting area
  Range xr, yr;
  double X(double v) const { return x0 + (v - xr.lo) / (xr.hi - xr.lo) * w; }
  double Y(double v) const { return y0 + h - (v - yr.lo) / (yr.hi - yr.lo) * h; }
  void Axes(std::ostream& o, const std::string& xlabel, const std::string& ylabel, bool ticks = true) const {
    o << "<rect class=\"frame\" x=\"" << G(x0, 6) << "\" y=\"" << G(y0, 6) << "\" width=\"" << G(w, 6)
      << "\" height=\"" << G(h, 6) << "\"/>\n";
    if (ticks) {
      const std::vector<double> xt = Ticks(xr), yt = Ticks(yr);
      for (double t : xt)
        o << "<text class=\"tick\" x=\"" << G(X(t), 6) << "\" y=\"" << G(y0 + h + 13, 6)
          << "\" text-anchor=\"middle\">" << TickLabel(t, xt) << "</text>\n";
      for (double t : yt)
        o << "<text class=\"tick\" x=\"" << G(x0 - 4, 6) << "\" y=\"" << G(Y(t) + 4, 6)
          << "\" text-anchor=\"end\">" << TickLabel(t, yt) << "</text>\n";
    }
    if (!xlabel.empty())
      o << "<text class=\"label\" x=\"" << G(x0 + w / 2, 6) << "\" y=\"" << G(y0 + h + 28, 6)
        << "\" text-anchor=\"middle\">" << HtmlEscape(xlabel) << "</text>\n";
    if (!ylabel.empty())
      o << "<text class=\"label\" transform=\"translate(" << G(x0 - 44, 6) << "," << G(y0 + h / 2, 6)
        << ") rotate(-90)\" text-anchor=\"middle\">" << HtmlEscape(ylabel) << "</text>\n";
  }
};

struct Data {
  std::vector<std::string> in, out;
  std::vector<StoredRow> rows;
  std::vector<double> Column(bool input, std::size_t k, bool ok_only) const {
    std::vector<double> v;
    for (const StoredRow& r : rows) {
      const double x = input ? r.inputs[k] : r.outputs[k];
      v.push_back(ok_only && r.status != "ok" ? kNaN : x);
    }
    return v;
  }
  // Values indexed by design point (NaN when not stored).
  std::vector<double> ByPoint(std::size_t k, long points) const {
    std::vector<double> y(points, kNaN);
    for (const StoredRow& r : rows)
      if (r.point >= 0 && r.point < points && r.status != "failed") y[r.point] = r.outputs[k];
    return y;
  }
};

std::size_t IndexOf(const std::vector<std::string>& v, const std::string& s) {
  return static_cast<std::size_t>(std::find(v.begin(), v.end(), s) - v.begin());
}

void ScatterMatrix(const Data& d, const std::vector<std::size_t>& outs, std::ostream& o) {
  struct Dim {
    std::string name;
    bool input;
    std::size_t k;
  };
  std::vector<Dim> dims;
  for (std::size_t k = 0; k < d.in.size(); ++k) dims.push_back({d.in[k], true, k});
  for (std::size_t k : outs) dims.push_back({d.out[k], false, k});
  const std::size_t n = dims.size();
  const double cell = n > 6 ? 110 : 150, pad = 8, left = 20;
  const double size = left + n * cell + 10;
  std::vector<std::vector<double>> cols;
  for (const Dim& dm : dims) cols.push_back(d.Column(dm.input, dm.k, false));
  std::vector<std::size_t> rows;
  const std::size_t stride = std::max<std::size_t>(1, d.rows.size() / 1500);
  for (std::size_t i = 0; i < d.rows.size(); i += stride)
    if (d.rows[i].status != "failed") rows.push_back(i);
  o << "<svg id=\"scatter-matrix\" viewBox=\"0 0 " << G(size, 6) << " " << G(size, 6)
    << "\" xmlns=\"http://www.w3.org/2000/svg\">\n";
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < n; ++c) {
      Plot p{left + c * cell + pad, 10 + r * cell + pad, cell - 2 * pad, cell - 2 * pad,
             RangeOf(cols[c]), RangeOf(cols[r])};
      p.Axes(o, "", "", false);
      if (r == c) {
        o << "<text class=\"label\" x=\"" << G(p.x0 + p.w / 2, 6) << "\" y=\"" << G(p.y0 + p.h / 2, 6)
          << "\" text-anchor=\"middle\">" << HtmlEscape(dims[r].name.size() > 26 ? "…" + dims[r].name.substr(dims[r].name.size() - 25) : dims[r].name)
          << "</text>\n<text class=\"tick\" x=\"" << G(p.x0 + p.w / 2, 6) << "\" y=\""
          << G(p.y0 + p.h / 2 + 16, 6) << "\" text-anchor=\"middle\">" << G(p.xr.lo) << " … "
          << G(p.xr.hi) << "</text>\n";
        continue;
      }
      o << "<g class=\"cell\" data-x=\"" << HtmlEscape(dims[c].name) << "\" data-y=\"" << HtmlEscape(dims[r].name) << "\">";
      for (std::size_t i : rows) {
        const double x = cols[c][i], y = cols[r][i];
        if (!std::isfinite(x) || !std::isfinite(y)) continue;
        o << "<circle cx=\"" << G(p.X(x), 5) << "\" cy=\"" << G(p.Y(y), 5) << "\" r=\"1.5\" fill=\""
          << (d.rows[i].status == "ok" ? "#1f77b4" : "#ff7f0e") << "\"/>";
      }
      o << "</g>\n";
    }
  o << "</svg>\n";
}

void ParetoPlots(const StudySpec& spec, const Data& d, const std::vector<std::size_t>& front,
                 std::ostream& o) {
  const std::size_t k = spec.objectives.size();
  std::vector<std::size_t> oc;
  for (const StudyObjective& ob : spec.objectives) oc.push_back(IndexOf(d.out, ob.output));
  o << "<div class=\"grid-panels\">\n";
  for (std::size_t j = 1; j < k; ++j) {
    const std::vector<double> xs = d.Column(false, oc[0], true), ys = d.Column(false, oc[j], true);
    Plot p{70, 30, 420, 300, RangeOf(xs), RangeOf(ys)};
    o << "<div class=\"panel\"><svg class=\"pareto\" viewBox=\"0 0 520 380\" xmlns=\"http://www.w3.org/2000/svg\">\n"
      << "<text class=\"title\" x=\"10\" y=\"18\">Pareto front: " << HtmlEscape(spec.objectives[0].output) << " ("
      << spec.objectives[0].sense << ") vs " << HtmlEscape(spec.objectives[j].output) << " ("
      << spec.objectives[j].sense << ")</text>\n";
    p.Axes(o, spec.objectives[0].output, spec.objectives[j].output);
    for (std::size_t i = 0; i < xs.size(); ++i)
      if (std::isfinite(xs[i]) && std::isfinite(ys[i]))
        o << "<circle cx=\"" << G(p.X(xs[i]), 5) << "\" cy=\"" << G(p.Y(ys[i]), 5)
          << "\" r=\"2\" fill=\"#bbb\"/>";
    o << "\n";
    std::vector<std::size_t> f = front;
    std::sort(f.begin(), f.end(), [&](std::size_t a, std::size_t b) { return xs[a] < xs[b]; });
    if (k == 2 && f.size() > 1) {
      o << "<polyline fill=\"none\" stroke=\"#d62728\" stroke-width=\"1\" points=\"";
      for (std::size_t i : f) o << G(p.X(xs[i]), 5) << "," << G(p.Y(ys[i]), 5) << " ";
      o << "\"/>\n";
    }
    for (std::size_t i : f)
      o << "<circle class=\"front\" data-point=\"" << d.rows[i].point << "\" cx=\"" << G(p.X(xs[i]), 5)
        << "\" cy=\"" << G(p.Y(ys[i]), 5) << "\" r=\"3.5\" fill=\"#d62728\"/>";
    o << "\n</svg></div>\n";
  }
  o << "</div>\n";
}

// Each main-effect panel is also an interactive chart (io/report_charts.h, as in the
// simulation, optimiser and fit reports): the same x (position in the range) on all, so
// zooming one zooms all; the values under the cursor. The SVG stays as the fallback.
void MainEffectPlots(const Data& d, const std::vector<std::size_t>& outs, std::ostream& o,
                     std::vector<ChartPanel>* charts) {
  o << "<p class=\"dim\">Mean of each output over the points in each bin of one variable (its "
       "levels, or five equal-count bins), the other variables averaged out; x is the variable's "
       "position within its sampled range (0 = lowest, 1 = highest). Infeasible points count (they keep "
       "their outputs); failed points do not.</p>\n<p>";
  for (std::size_t v = 0; v < d.in.size(); ++v)
    o << "<span class=\"swatch\" style=\"background:" << Colour(v) << "\"></span>" << HtmlEscape(d.in[v]) << " &#160; ";
  o << "</p>\n" << ChartControls() << "<div class=\"grid-panels\">\n";
  for (std::size_t k : outs) {
    const std::vector<double> y = d.Column(false, k, false);
    ChartPanel chart;
    chart.title = d.out[k];
    chart.xlabel = "variable position in its range";
    std::vector<MainEffect> me;
    std::vector<Range> xr;
    std::vector<double> all;
    for (std::size_t v = 0; v < d.in.size(); ++v) {
      const std::vector<double> x = d.Column(true, v, false);
      me.push_back(ComputeMainEffect(x, y));
      xr.push_back(RangeOf(x));
      all.insert(all.end(), me.back().mean.begin(), me.back().mean.end());
    }
    Plot p{70, 30, 420, 230, {-0.04, 1.04}, RangeOf(all)};
    o << "<div class=\"panel\"><svg class=\"main-effect\" data-output=\"" << HtmlEscape(d.out[k])
      << "\" viewBox=\"0 0 520 300\" xmlns=\"http://www.w3.org/2000/svg\">\n<text class=\"title\" x=\"10\" y=\"18\">"
      << HtmlEscape(d.out[k]) << "</text>\n";
    p.Axes(o, "variable position in its range", "");
    for (std::size_t v = 0; v < me.size(); ++v) {
      if (me[v].x.empty()) continue;
      o << "<polyline fill=\"none\" stroke=\"" << Colour(v) << "\" stroke-width=\"2\" points=\"";
      const double lo = xr[v].lo, hi = xr[v].hi;
      ChartSeries cs{d.in[v], v, Colour(v), "", {}, {}};
      for (std::size_t b = 0; b < me[v].x.size(); ++b) {
        o << G(p.X((me[v].x[b] - lo) / (hi - lo)), 5) << "," << G(p.Y(me[v].mean[b]), 5) << " ";
        cs.t.push_back((me[v].x[b] - lo) / (hi - lo));
        cs.y.push_back(me[v].mean[b]);
      }
      o << "\"/>\n";
      chart.series.push_back(std::move(cs));
    }
    o << "</svg>" << ChartBox(charts->size()) << "</div>\n";
    charts->push_back(std::move(chart));
  }
  o << "</div>\n";
}

struct Sens {
  std::string method;  // morris | sobol | spearman
  // [output][variable]
  std::vector<std::vector<double>> a, a_lo, a_hi, b, b_lo, b_hi;
};

Sens ComputeSensitivity(const StudySpec& spec, const StudyDesign& design, const Data& d) {
  Sens s;
  const int dims = static_cast<int>(d.in.size());
  for (std::size_t k = 0; k < d.out.size(); ++k) {
    const std::vector<double> y = d.ByPoint(k, design.size());
    std::vector<double> a(dims, kNaN), alo = a, ahi = a, b = a, blo = a, bhi = a;
    if (spec.sampler.kind == "morris") {
      s.method = "morris";
      const MorrisIndices m = ComputeMorris(design.u, design.morris_changed, y, dims);
      a = m.mu_star, b = m.sigma;
      for (int v = 0; v < dims; ++v) alo[v] = ahi[v] = kNaN, blo[v] = bhi[v] = m.mu[v];  // b_lo holds mu
    } else if (spec.sampler.kind == "saltelli") {
      s.method = "sobol";
      const SobolIndices x = ComputeSobol(y, dims, spec.sampler.bootstrap, spec.sampler.seed + 1);
      a = x.S1, alo = x.S1_lo, ahi = x.S1_hi, b = x.ST, blo = x.ST_lo, bhi = x.ST_hi;
    } else {
      s.method = "spearman";
      for (int v = 0; v < dims; ++v) {
        const std::vector<double> xin = d.Column(true, v, true), yo = d.Column(false, k, true);
        a[v] = SpearmanCorrelation(xin, yo);
        b[v] = PearsonCorrelation(xin, yo);
      }
    }
    s.a.push_back(a), s.a_lo.push_back(alo), s.a_hi.push_back(ahi);
    s.b.push_back(b), s.b_lo.push_back(blo), s.b_hi.push_back(bhi);
  }
  return s;
}

void SensitivityBars(const Sens& s, const Data& d, const std::vector<std::size_t>& outs, std::ostream& o) {
  const std::size_t nv = d.in.size();
  const char* what = s.method == "morris" ? "Morris μ* (bar) and σ (black tick), unit-coordinate elementary effects"
                     : s.method == "sobol" ? "Sobol' first-order S1 (blue) and total ST (red) with bootstrap 95 % intervals"
                                           : "Spearman rank correlation (bar) and Pearson (black tick) of each input with the output";
  o << "<p class=\"dim\">" << what << ".</p>\n<div class=\"grid-panels\">\n";
  for (std::size_t k : outs) {
    std::vector<double> all{0.0};
    for (std::size_t v = 0; v < nv; ++v)
      for (double x : {s.a[k][v], s.b[k][v], s.a_hi[k][v], s.b_hi[k][v], s.a_lo[k][v], s.b_lo[k][v]}) all.push_back(x);
    if (s.method == "sobol") all.push_back(1.0);
    if (s.method == "spearman") all = {-1.0, 1.0};
    const double rowh = 34;
    Plot p{150, 30, 340, rowh * nv, RangeOf(all), {0, double(nv)}};
    o << "<div class=\"panel\"><svg class=\"sensitivity\" data-output=\"" << HtmlEscape(d.out[k]) << "\" viewBox=\"0 0 520 "
      << G(80 + rowh * nv, 6) << "\" xmlns=\"http://www.w3.org/2000/svg\">\n<text class=\"title\" x=\"10\" y=\"18\">"
      << HtmlEscape(d.out[k]) << "</text>\n";
    o << "<rect class=\"frame\" x=\"" << G(p.x0, 6) << "\" y=\"" << G(p.y0, 6) << "\" width=\"" << G(p.w, 6)
      << "\" height=\"" << G(p.h, 6) << "\"/>\n";
    for (double t : Ticks(p.xr))
      o << "<text class=\"tick\" x=\"" << G(p.X(t), 6) << "\" y=\"" << G(p.y0 + p.h + 13, 6)
        << "\" text-anchor=\"middle\">" << G(t) << "</text>\n";
    const double zero = p.X(0.0);
    for (std::size_t v = 0; v < nv; ++v) {
      const double y = p.y0 + v * rowh;
      o << "<text class=\"label\" x=\"" << G(p.x0 - 6, 6) << "\" y=\"" << G(y + rowh / 2 + 4, 6)
        << "\" text-anchor=\"end\">" << HtmlEscape(d.in[v]) << "</text>\n";
      auto bar = [&](double val, double lo, double hi, double yy, double hh, const char* col) {
        if (!std::isfinite(val)) return;
        const double x1 = p.X(val);
        o << "<rect class=\"bar\" data-variable=\"" << HtmlEscape(d.in[v]) << "\" data-value=\"" << G(val, 6) << "\" x=\""
          << G(std::min(zero, x1), 6) << "\" y=\"" << G(yy, 6) << "\" width=\"" << G(std::abs(x1 - zero), 6)
          << "\" height=\"" << G(hh, 6) << "\" fill=\"" << col << "\"/>";
        if (std::isfinite(lo) && std::isfinite(hi))
          o << "<line x1=\"" << G(p.X(lo), 6) << "\" x2=\"" << G(p.X(hi), 6) << "\" y1=\"" << G(yy + hh / 2, 6)
            << "\" y2=\"" << G(yy + hh / 2, 6) << "\" stroke=\"#000\"/>";
      };
      if (s.method == "sobol") {
        bar(s.a[k][v], s.a_lo[k][v], s.a_hi[k][v], y + 4, 12, "#1f77b4");
        bar(s.b[k][v], s.b_lo[k][v], s.b_hi[k][v], y + 17, 12, "#d62728");
      } else {
        bar(s.a[k][v], kNaN, kNaN, y + 6, rowh - 12, "#1f77b4");
        if (std::isfinite(s.b[k][v]))
          o << "<line x1=\"" << G(p.X(s.b[k][v]), 6) << "\" x2=\"" << G(p.X(s.b[k][v]), 6) << "\" y1=\""
            << G(y + 3, 6) << "\" y2=\"" << G(y + rowh - 3, 6) << "\" stroke=\"#000\" stroke-width=\"2\"/>";
      }
      o << "\n";
    }
    o << "</svg></div>\n";
  }
  o << "</div>\n";
}

// The study report's own rules, after the shared ReportStyle() (io/report_charts.h).
const char* const kStyle =
    "#scatter-matrix{max-width:1100px;width:100%;height:auto}"
    "svg .tick{font-size:10px}svg .label{font-size:11px}"
    "td,th{text-align:right}td.text{text-align:left}";

void WriteText(const std::string& path, const std::string& text) { WriteFileAtomically(path, text); }

}  // namespace

std::vector<std::string> WriteStudyAnalysis(const StudySpec& spec, const StudyDesign& design,
                                            const StudyStore& store, FileSet* set) {
  Data d;
  d.in = store.InputNames();
  d.out = store.OutputNames();
  d.rows = store.ReadAll();
  std::vector<std::string> files;
  long n_ok = 0, n_failed = 0, n_inf = 0;
  for (const StoredRow& r : d.rows) (r.status == "ok" ? n_ok : r.status == "failed" ? n_failed : n_inf)++;

  // Pareto front over the feasible rows.
  std::vector<std::size_t> front;
  if (!spec.objectives.empty()) {
    std::vector<std::vector<double>> objs;
    std::vector<bool> minimise;
    for (const StudyObjective& ob : spec.objectives) minimise.push_back(ob.sense == "min");
    for (const StoredRow& r : d.rows) {
      std::vector<double> v;
      for (const StudyObjective& ob : spec.objectives)
        v.push_back(r.status == "ok" ? r.outputs[IndexOf(d.out, ob.output)] : kNaN);
      objs.push_back(v);
    }
    front = ParetoFront(objs, minimise);
    std::ostringstream c;
    c << "point";
    for (const std::string& s : d.in) c << "," << s;
    for (const std::string& s : d.out) c << "," << s;
    c << "\n";
    for (std::size_t i : front) {
      c << d.rows[i].point;
      for (double v : d.rows[i].inputs) c << "," << Csv(v);
      for (double v : d.rows[i].outputs) c << "," << Csv(v);
      c << "\n";
    }
    WriteText(set->Stage("pareto.csv"), c.str());
    files.push_back(set->Final("pareto.csv"));
  }

  const Sens sens = ComputeSensitivity(spec, design, d);
  {
    std::ostringstream c;
    if (sens.method == "morris") c << "output,variable,mu_star,sigma,mu\n";
    else if (sens.method == "sobol") c << "output,variable,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi\n";
    else c << "output,variable,spearman,pearson\n";
    for (std::size_t k = 0; k < d.out.size(); ++k)
      for (std::size_t v = 0; v < d.in.size(); ++v) {
        c << d.out[k] << "," << d.in[v] << "," << Csv(sens.a[k][v]);
        if (sens.method == "morris") c << "," << Csv(sens.b[k][v]) << "," << Csv(sens.b_lo[k][v]);
        else if (sens.method == "sobol")
          c << "," << Csv(sens.a_lo[k][v]) << "," << Csv(sens.a_hi[k][v]) << "," << Csv(sens.b[k][v]) << ","
            << Csv(sens.b_lo[k][v]) << "," << Csv(sens.b_hi[k][v]);
        else c << "," << Csv(sens.b[k][v]);
        c << "\n";
      }
    const std::string f = sens.method == "spearman" ? "correlations.csv" : "sensitivity.csv";
    WriteText(set->Stage(f), c.str());
    files.push_back(set->Final(f));
  }

  // Outputs shown in plots: objectives first, then the rest, at most 12.
  std::vector<std::size_t> outs;
  for (const StudyObjective& ob : spec.objectives) {
    const std::size_t k = IndexOf(d.out, ob.output);
    if (std::find(outs.begin(), outs.end(), k) == outs.end()) outs.push_back(k);
  }
  for (std::size_t k = 0; k < d.out.size() && outs.size() < 12; ++k)
    if (std::find(outs.begin(), outs.end(), k) == outs.end()) outs.push_back(k);
  std::vector<std::size_t> scatter_outs(outs.begin(), outs.begin() + std::min<std::size_t>(outs.size(), std::max<std::size_t>(2, 8 - std::min<std::size_t>(d.in.size(), 6))));

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>study "
    << HtmlEscape(spec.name) << "</title>\n<style>" << ReportStyle() << kStyle << ChartStyle() << "</style>\n</head>\n<body>\n<h1>Study "
    << HtmlEscape(spec.name) << "</h1>\n<p>" << HtmlEscape(spec.file) << " — sampler " << spec.sampler.kind << ", "
    << design.size() << " points, " << d.rows.size() << " evaluated: <span class=\"ok\">" << n_ok
    << " ok</span>, " << n_inf << " infeasible, <span class=\"" << (n_failed ? "fail" : "dim") << "\">"
    << n_failed << " failed</span>. Scenarios: ";
  for (std::size_t i = 0; i < spec.scenarios.size(); ++i)
    h << (i ? ", " : "") << "<b>" << HtmlEscape(spec.scenarios[i].label) << "</b> (" << HtmlEscape(spec.scenarios[i].file) << ")";
  h << ".</p>\n";
  h << "<h2>Scatter matrix</h2>\n<p class=\"dim\">Inputs and the main outputs; blue ok, orange "
       "infeasible (failed points have no outputs).</p>\n";
  ScatterMatrix(d, scatter_outs, h);
  h << "<h2>Pareto front</h2>\n";
  if (spec.objectives.size() >= 2) {
    h << "<p class=\"dim\">" << front.size() << " non-dominated of " << n_ok
      << " feasible points (red; pareto.csv), grey the others.</p>\n";
    ParetoPlots(spec, d, front, h);
    h << "<details><summary>The non-dominated points</summary>\n<table id=\"pareto\"><tr><th>point</th>";
    for (const std::string& v : d.in) h << "<th>" << HtmlEscape(v) << "</th>";
    for (const StudyObjective& ob : spec.objectives) h << "<th>" << HtmlEscape(ob.output) << " (" << ob.sense << ")</th>";
    h << "</tr>\n";
    for (std::size_t i : front) {
      h << "<tr><td>" << d.rows[i].point << "</td>";
      for (double v : d.rows[i].inputs) h << "<td>" << G(v, 6) << "</td>";
      for (const StudyObjective& ob : spec.objectives) h << "<td>" << G(d.rows[i].outputs[IndexOf(d.out, ob.output)], 6) << "</td>";
      h << "</tr>\n";
    }
    h << "</table>\n</details>\n";
  } else {
    h << "<p class=\"dim\">Needs two or more objectives in the study file (objectives:).</p>\n";
  }
  h << "<h2>Main effects</h2>\n";
  std::vector<ChartPanel> charts;
  MainEffectPlots(d, outs, h, &charts);
  h << "<h2>Sensitivity</h2>\n";
  SensitivityBars(sens, d, outs, h);
  h << "<h2>Correlations</h2>\n<table id=\"correlations\"><tr><th>output</th>";
  for (const std::string& v : d.in) h << "<th>" << HtmlEscape(v) << " (Spearman / Pearson)</th>";
  h << "</tr>\n";
  for (std::size_t k = 0; k < d.out.size(); ++k) {
    h << "<tr><td class=\"text\">" << HtmlEscape(d.out[k]) << "</td>";
    for (std::size_t v = 0; v < d.in.size(); ++v) {
      const std::vector<double> x = d.Column(true, v, true), y = d.Column(false, k, true);
      h << "<td>" << G(SpearmanCorrelation(x, y), 3) << " / " << G(PearsonCorrelation(x, y), 3) << "</td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n<h2>Failed and infeasible points</h2>\n";
  if (n_failed + n_inf == 0) {
    h << "<p class=\"ok\">None.</p>\n";
  } else {
    h << "<table id=\"failed\"><tr><th>point</th><th>status</th>";
    for (const std::string& v : d.in) h << "<th>" << HtmlEscape(v) << "</th>";
    h << "<th>reason</th></tr>\n";
    long shown = 0;
    for (const StoredRow& r : d.rows) {
      if (r.status == "ok") continue;
      if (++shown > 500) break;
      h << "<tr><td>" << r.point << "</td><td class=\"text " << (r.status == "failed" ? "fail" : "") << "\">"
        << r.status << "</td>";
      for (double v : r.inputs) h << "<td>" << G(v, 6) << "</td>";
      h << "<td class=\"text\">" << HtmlEscape(r.reason) << "</td></tr>\n";
    }
    h << "</table>\n";
    if (shown > 500) h << "<p class=\"dim\">First 500 shown; all are in results.csv.</p>\n";
  }
  h << ChartScripts(charts, nullptr) << "</body>\n</html>\n";
  WriteText(set->Stage("report.html"), h.str());
  files.push_back(set->Final("report.html"));
  return files;
}

std::vector<std::string> RebuildStudyReport(const std::string& dir) {
  const std::string db = (std::filesystem::path(dir) / "results.sqlite").string();
  if (std::error_code ec; !std::filesystem::exists(db, ec))
    throw InputError(db + ": no results store here (run `wedgeshift study STUDY.yaml --out " + dir + "` first)");
  const PreparedStudy::Lock lock = LockStudyFolder(dir);  // one writer of the exports
  StudyStore store(db);
  if (!store.initialised()) throw InputError(db + ": not a study results store (no study_hash in meta)");
  const StudySpec spec = ParseStudyText(store.Meta("study_text"), store.Meta("study_file"));
  const StudyDesign design = BuildDesign(spec);
  return PublishStudyExports(spec, design, store, dir);
}

std::vector<std::string> PublishStudyExports(const StudySpec& spec, const StudyDesign& design,
                                             const StudyStore& store, const std::string& dir) {
  FileSet set(dir, {"results.csv", "pareto.csv", "sensitivity.csv", "correlations.csv",
                    "report.html"});
  ExportResultsCsv(store, set.Stage("results.csv"));
  std::vector<std::string> files{set.Final("results.csv")};
  for (const std::string& f : WriteStudyAnalysis(spec, design, store, &set)) files.push_back(f);
  set.Publish();
  return files;
}

}  // namespace wedgeshift
