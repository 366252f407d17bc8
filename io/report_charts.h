#pragma once
// The interactive time-series charts of every wedgeshift HTML report (`report`, `paper`,
// `optimise`, `fit`): dygraphs (Debian libjs-dygraphs) and io/report_charts.js, inlined so
// the page opens offline; zoom and pan in time, values under the cursor, runs toggled, every
// chart zoomed together. A page keeps its own SVG for each chart as the fallback: put the SVG
// and ChartBox(k) inside one <div class="panel">; the SVG hides once the charts have drawn.
//
//   o << "<style>" << my_style << ChartStyle() << "</style>";
//   o << "<div class=\"panel\">" << svg << ChartBox(0) << "</div>";
//   o << ChartScripts(panels, nullptr) << "</body>";
// Built without libjs-dygraphs, ChartStyle/ChartBox/ChartScripts are empty: SVG only.
#include <cstddef>
#include <string>
#include <vector>

namespace wedgeshift {

struct ChartSeries {
  std::string label;           // legend text, e.g. "run_a: F_n_N"
  std::size_t run = 0;         // a run list entry <li data-run-index="run"> toggles it
  std::string colour;          // CSS colour
  std::string dash;            // dygraphs strokePattern ("7 4"), empty for solid
  std::vector<double> t, y;    // time_s (increasing within the series) and values
};

struct ChartPanel {
  std::string title, ylabel;
  std::vector<ChartSeries> series;
  std::string xlabel;  // empty: "time [s]" (series' t is time_s); else the x axis' name
};

bool HaveCharts();
// The CSS every report page shares (page, headings, run swatches, status colours, the panel
// grid, SVG axes and tables); a page appends its own rules after it.
const char* ReportStyle();
std::string ChartStyle();
// The chart and legend boxes of panel k (ids chart-k, legend-k).
std::string ChartBox(std::size_t k);
// <p id="chart-controls"> (buttons: shift window, whole run).
std::string ChartControls();
// The page data (JSON) and the scripts; `window` (two numbers, or nullptr: the whole run) is the
// default view.
std::string ChartScripts(const std::vector<ChartPanel>& panels, const double* window);

}  // namespace wedgeshift
