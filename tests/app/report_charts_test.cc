// The report's interactive charts (dygraphs, io/report_charts.js): the default view, the
// data the page carries, and the page in headless Chromium (charts drawn, zoom synchronised).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/html_report.h"
#include "io/report_scripts.h"
#include "tests/app/test_support/chromium.h"
#include "tests/app/test_support/cli_text.h"
#include "core/common/error.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(WEDGESHIFT_SOURCE_DIR) + "/tests/data/report/";

using cli_text::ReadText;

std::string FreshDir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("ws_charts_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

// A run with time 0 … t_end and the given metrics.
RunData FakeRun(double t_end, std::vector<std::pair<std::string, double>> metrics) {
  RunData r;
  r.dir = "run";
  r.scenario = "s";
  r.trajectory.columns = {"time_s", "current_A"};
  r.trajectory.rows = {{0.0, 0.0}, {t_end, 1.0}};
  r.metrics = std::move(metrics);
  return r;
}

TEST(ReportCharts, ShiftWindowIsCommandMinus02ToLockPlus05) {
  double t0 = 0, t1 = 0;
  ASSERT_TRUE(ShiftWindow({FakeRun(4.4, {{"shift.command_time_s", 3.1}, {"shift.shift_time_s", 0.42}})},
                          &t0, &t1));
  EXPECT_DOUBLE_EQ(t0, 3.1 - 0.2);
  EXPECT_DOUBLE_EQ(t1, 3.1 + 0.42 + 0.5);
}

TEST(ReportCharts, ShiftWindowCoversEveryRunAndStaysInTheData) {
  double t0 = 0, t1 = 0;
  // Two shifts: the earliest command and the latest lock.
  ASSERT_TRUE(ShiftWindow({FakeRun(4.4, {{"shift.command_time_s", 3.1}, {"shift.shift_time_s", 0.4}}),
                           FakeRun(4.4, {{"shift.command_time_s", 2.9}, {"shift.shift_time_s", 0.3}})},
                          &t0, &t1));
  EXPECT_DOUBLE_EQ(t0, 2.7);
  EXPECT_DOUBLE_EQ(t1, 4.0);
  // Clipped to the runs' time span.
  ASSERT_TRUE(ShiftWindow({FakeRun(0.75, {{"shift.command_time_s", 0.01}, {"shift.shift_time_s", 0.42}})},
                          &t0, &t1));
  EXPECT_DOUBLE_EQ(t0, 0.0);
  EXPECT_DOUBLE_EQ(t1, 0.75);
  // A shift that never locked: up to the end of its metric window.
  ASSERT_TRUE(ShiftWindow({FakeRun(4.0, {{"shift.command_time_s", 1.0}, {"shift.window_end_s", 2.8}})},
                          &t0, &t1));
  EXPECT_DOUBLE_EQ(t0, 0.8);
  EXPECT_DOUBLE_EQ(t1, 3.3);
}

TEST(ReportCharts, NoShiftMeansTheWholeRun) {
  double t0 = -1, t1 = -1;
  EXPECT_FALSE(ShiftWindow({FakeRun(1.0, {{"solver.steps", 10}})}, &t0, &t1));
  EXPECT_EQ(t0, -1);
}

// The JSON the page script reads.
nlohmann::json PageData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"report-data\">";
  const std::size_t a = html.find(open);
  if (a == std::string::npos) return nullptr;
  const std::size_t b = html.find("</script>", a);
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// run_a with a shift: command 0.15 s, lock 0.05 s later (window 0 … 0.3, clipped at its end).
std::string ShiftFixture(const std::string& dir) {
  const std::string run = dir + "/run_shift";
  fs::create_directories(run);
  fs::copy_file(kData + "run_a/trajectory.csv", run + "/trajectory.csv");
  nlohmann::ordered_json m = nlohmann::ordered_json::parse(ReadText(kData + "run_a/metrics.json"));
  m["scenario"] = "fixture_shift_window";
  m["shift"] = {{"command_time_s", 0.15}, {"shift_time_s", 0.05}};
  std::ofstream(run + "/metrics.json") << m.dump(2);
  return run;
}

TEST(ReportCharts, PageCarriesEveryPanelAndSeries) {
  if (!report_scripts::HaveDygraphs()) GTEST_SKIP() << "built without libjs-dygraphs";
  const std::vector<RunData> runs = {LoadRunFolder(kData + "run_a"), LoadRunFolder(kData + "run_b")};
  const std::string html = RenderHtmlReport(runs, ReportOptions{});
  const nlohmann::json data = PageData(html);
  ASSERT_TRUE(data.is_object());
  EXPECT_TRUE(data["window"].is_null());  // no shift in these runs: the whole run
  ASSERT_EQ(data["panels"].size(), Count(html, "<svg"));
  std::size_t series = 0;
  for (std::size_t k = 0; k < data["panels"].size(); ++k) {
    EXPECT_EQ(Count(html, "<div class=\"chart\" id=\"chart-" + std::to_string(k) + "\">"), 1u);
    for (const auto& s : data["panels"][k]["series"]) {
      EXPECT_EQ(s["t"].size(), s["y"].size());
      EXPECT_GT(s["t"].size(), 1u);
      ++series;
    }
  }
  EXPECT_EQ(series, Count(html, "class=\"series\""));  // the same series as the SVG
  EXPECT_EQ(Count(html, "data-run-index="), 2u);
  EXPECT_NE(html.find("Dygraph.synchronize"), std::string::npos);
}

TEST(ReportCharts, DefaultViewIsTheShiftWindow) {
  if (!report_scripts::HaveDygraphs()) GTEST_SKIP() << "built without libjs-dygraphs";
  const std::string dir = FreshDir("window");
  const std::string html = RenderHtmlReport({LoadRunFolder(ShiftFixture(dir))}, ReportOptions{});
  const nlohmann::json data = PageData(html);
  ASSERT_TRUE(data["window"].is_array());
  EXPECT_DOUBLE_EQ(data["window"][0].get<double>(), 0.0);   // 0.15 − 0.2, clipped
  EXPECT_DOUBLE_EQ(data["window"][1].get<double>(), 0.3);   // 0.2 + 0.5, clipped at the end
}

// The page in a real browser, offline: the charts draw (series-coloured pixels in every
// chart's canvas), the default view is the shift window, zooming the first chart (the page's
// test hook, via #zoom=) moves every other chart, and no script error is logged.
TEST(ReportCharts, ZoomIsSynchronisedInHeadlessChromium) {
  if (!report_scripts::HaveDygraphs()) GTEST_SKIP() << "built without libjs-dygraphs";
  ASSERT_TRUE(chromium::Available()) << chromium::Missing();
  const std::string dir = FreshDir("chromium");
  const std::string report = dir + "/report.html";
  WriteHtmlReport({ShiftFixture(dir), kData + "run_b"}, report, ReportOptions{});
  const chromium::Page page = chromium::DumpDom(report, dir, "#zoom=0.05,0.12");
  ASSERT_EQ(page.exit_code, 0) << page.log;
  const std::size_t panels = Count(page.dom, "<svg");
  ASSERT_EQ(panels, 8u) << page.log << page.dom.substr(0, 300);
  chromium::ExpectChartsDrawnAndZoomed(page, panels, 0.05, 0.12);
  const auto def = chromium::Window(chromium::Attr(chromium::HtmlTag(page), "data-default-window"));
  // The shift run's window (0.15 − 0.2 … 0.2 + 0.5 s), clipped to the runs' span 0 … 0.4 s
  // (run_b ends later; it has no shift command).
  EXPECT_NEAR(def.first, 0.0, 1e-9);
  EXPECT_NEAR(def.second, 0.4, 1e-9);
}

}  // namespace
}  // namespace wedgeshift
