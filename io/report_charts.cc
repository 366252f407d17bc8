#include "io/report_charts.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/report_scripts.h"

namespace wedgeshift {

namespace {

// The SVG shows until report_charts.js has drawn the charts (html.charts), so a page without
// scripts keeps its static panels; only the SVG beside a chart box hides (report_charts.js
// marks its box's parent .charted), other SVG panels of the page stay.
const char* const kChartStyle =
    ".chart,.chart-legend{display:none}html.charts .charted>svg{display:none}"
    "html.charts .chart{display:block;height:320px;margin:4px 8px 0 0}"
    "html.charts .chart-legend{display:block;font-size:11px;min-height:3.2em;padding:2px 10px}"
    ".dygraph-title{font-size:14px}.dygraph-label{font-size:12px}"
    "#chart-controls button{margin-right:6px}input.run-toggle{margin-right:6px}";

// Numbers in the page's JSON: 7 significant digits (the values under the cursor), null for
// what JSON cannot hold.
void JsonNumber(double v, std::ostream& o) {
  if (!std::isfinite(v)) {
    o << "null";
    return;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7g", v);
  o << buf;
}

// Text as a JSON string; "</" written "<\/" so that no label ends the <script> element.
std::string JsonText(const std::string& s) {
  std::string j = nlohmann::ordered_json(s).dump();
  for (std::size_t at = j.find("</"); at != std::string::npos; at = j.find("</", at + 2))
    j.replace(at, 2, "<\\/");
  return j;
}

}  // namespace

bool HaveCharts() { return report_scripts::HaveDygraphs(); }

const char* ReportStyle() {
  return "body{font-family:'DejaVu Sans','Liberation Sans',Arial,sans-serif;margin:18px;color:#222}"
         "h1{font-size:22px;margin:0 0 8px}h2{font-size:17px;margin:18px 0 6px}"
         "h3{font-size:14px;margin:12px 0 4px}"
         ".swatch{display:inline-block;width:22px;height:4px;vertical-align:middle;margin-right:6px}"
         ".fail{color:#b00020;font-weight:bold}.ok{color:#1b7f2a}.dim{color:#666}"
         ".grid-panels{display:grid;grid-template-columns:repeat(auto-fill,minmax(520px,1fr));gap:10px}"
         ".panel{border:1px solid #ddd;background:#fff}.panel svg{width:100%;height:auto;display:block}"
         "svg text{font-family:'DejaVu Sans','Liberation Sans',Arial,sans-serif}"
         "svg .title{font-size:14px;font-weight:bold}svg .tick{font-size:11px;fill:#333}"
         "svg .label{font-size:12px}svg .frame{fill:none;stroke:#444;stroke-width:1}"
         "svg .grid{stroke:#e3e3e3;stroke-width:1}"
         "svg .series{fill:none;stroke-width:1.6;stroke-linejoin:round}"
         "table{border-collapse:collapse;font-size:12px}td,th{border:1px solid #ccc;padding:2px 6px}"
         "th{background:#f2f2f2}td.num{text-align:right;font-variant-numeric:tabular-nums}";
}

std::string ChartStyle() {
  return HaveCharts() ? std::string(kChartStyle) + report_scripts::kDygraphsCss : std::string();
}

std::string ChartBox(std::size_t k) {
  if (!HaveCharts()) return "";
  return "<div class=\"chart\" id=\"chart-" + std::to_string(k) +
         "\"></div><div class=\"chart-legend\" id=\"legend-" + std::to_string(k) + "\"></div>";
}

std::string ChartControls() {
  return HaveCharts() ? "<p id=\"chart-controls\" class=\"dim\"></p>\n" : "";
}

std::string ChartScripts(const std::vector<ChartPanel>& panels, const double* window) {
  if (!HaveCharts()) return "";
  std::ostringstream o;
  o << "<script type=\"application/json\" id=\"report-data\">{\"window\":";
  if (window != nullptr) {
    o << "[";
    JsonNumber(window[0], o);
    o << ",";
    JsonNumber(window[1], o);
    o << "]";
  } else {
    o << "null";
  }
  o << ",\"panels\":[";
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const ChartPanel& p = panels[k];
    o << (k ? "," : "") << "{\"title\":" << JsonText(p.title) << ",\"ylabel\":" << JsonText(p.ylabel);
    if (!p.xlabel.empty()) o << ",\"xlabel\":" << JsonText(p.xlabel);
    o << ",\"series\":[";
    for (std::size_t i = 0; i < p.series.size(); ++i) {
      const ChartSeries& s = p.series[i];
      o << (i ? "," : "") << "{\"label\":" << JsonText(s.label) << ",\"run\":" << s.run
        << ",\"colour\":" << JsonText(s.colour) << ",\"dash\":" << JsonText(s.dash) << ",\"t\":[";
      for (std::size_t j = 0; j < s.t.size(); ++j) {
        if (j) o << ",";
        JsonNumber(s.t[j], o);
      }
      o << "],\"y\":[";
      for (std::size_t j = 0; j < s.y.size(); ++j) {
        if (j) o << ",";
        JsonNumber(s.y[j], o);
      }
      o << "]}";
    }
    o << "]}";
  }
  o << "]}</script>\n<script>" << report_scripts::kDygraphsJs << "</script>\n<script>"
    << report_scripts::kSynchronizerJs << "</script>\n<script>" << report_scripts::kChartsJs
    << "</script>\n";
  return o.str();
}

}  // namespace wedgeshift
