// The report's interactive charts (dygraphs, app/io/report_charts.js): the default view, the
// data the page carries, and the page in headless Chromium (charts drawn, zoom synchronised).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/io/html_report.h"
#include "app/io/report_scripts.h"
#include "core/common/error.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(WEDGESHIFT_SOURCE_DIR) + "/tests/data/report/";

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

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

std::string Attr(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t at = tag.find(key);
  if (at == std::string::npos) return "";
  const std::size_t begin = at + key.size();
  return tag.substr(begin, tag.find('"', begin) - begin);
}

// "a,b" -> {a, b}.
std::pair<double, double> Window(const std::string& text) {
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos) return {-1, -1};
  return {std::atof(text.substr(0, comma).c_str()), std::atof(text.substr(comma + 1).c_str())};
}

// The page in a real browser, offline: the charts draw (series-coloured pixels in every
// chart's canvas), the default view is the shift window, zooming the first chart (the page's
// test hook, via #zoom=) moves every other chart, and no script error is logged.
TEST(ReportCharts, ZoomIsSynchronisedInHeadlessChromium) {
  if (!report_scripts::HaveDygraphs()) GTEST_SKIP() << "built without libjs-dygraphs";
  const std::string chromium = "/usr/bin/chromium";
  ASSERT_TRUE(fs::exists(chromium)) << "needs Chromium at /usr/bin/chromium (apt-get install chromium)";
  const std::string dir = FreshDir("chromium");
  const std::string report = dir + "/report.html";
  WriteHtmlReport({ShiftFixture(dir), kData + "run_b"}, report, ReportOptions{});
  const std::string flags =
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --enable-logging=stderr --v=0 --user-data-dir=\"" + dir + "/profile\"";
  const std::string dom = dir + "/dom.html", log = dir + "/chromium.log";
  const std::string dump = "timeout 120 " + chromium + flags + " --dump-dom \"file://" + report +
                           "#zoom=0.05,0.12\" > \"" + dom + "\" 2> \"" + log + "\"";
  ASSERT_EQ(std::system(dump.c_str()), 0) << ReadText(log);
  const std::string text = ReadText(dom);
  const std::string log_text = ReadText(log);
  EXPECT_EQ(log_text.find("Uncaught"), std::string::npos) << log_text;
  EXPECT_EQ(log_text.find(":CONSOLE("), std::string::npos) << log_text;

  const std::size_t html_at = text.find("<html");
  ASSERT_NE(html_at, std::string::npos) << text.substr(0, 500);
  const std::string html_tag = text.substr(html_at, text.find('>', html_at) - html_at);
  EXPECT_EQ(Attr(html_tag, "data-js-errors"), "") << html_tag;
  EXPECT_NE(Attr(html_tag, "class").find("charts"), std::string::npos) << html_tag;
  const std::size_t panels = Count(text, "<svg");
  ASSERT_EQ(panels, 8u);
  EXPECT_EQ(Attr(html_tag, "data-charts"), std::to_string(panels));
  const auto def = Window(Attr(html_tag, "data-default-window"));
  // The shift run's window (0.15 − 0.2 … 0.2 + 0.5 s), clipped to the runs' span 0 … 0.4 s
  // (run_b ends later; it has no shift command).
  EXPECT_NEAR(def.first, 0.0, 1e-9);
  EXPECT_NEAR(def.second, 0.4, 1e-9);

  for (std::size_t k = 0; k < panels; ++k) {
    const std::string id = "id=\"chart-" + std::to_string(k) + "\"";
    const std::size_t at = text.find(id);
    ASSERT_NE(at, std::string::npos) << id;
    const std::size_t open = text.rfind('<', at);
    const std::string tag = text.substr(open, text.find('>', at) - open);
    EXPECT_EQ(Attr(tag, "data-drawn"), "1") << tag;
    EXPECT_GT(std::atoi(Attr(tag, "data-ink").c_str()), 50) << "chart " << k << " is blank: " << tag;
    const auto w = Window(Attr(tag, "data-window"));
    EXPECT_NEAR(w.first, 0.05, 1e-9) << "chart " << k << " did not follow the zoom: " << tag;
    EXPECT_NEAR(w.second, 0.12, 1e-9) << tag;
  }
}

}  // namespace
}  // namespace wedgeshift
