#include "io/html_report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "io/report_scripts.h"
#include "tests/app/test_support/chromium.h"
#include "tests/app/test_support/cli_text.h"
#include "core/common/error.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(WEDGESHIFT_SOURCE_DIR) + "/tests/data/report/";

using cli_text::ReadText;

// A fresh folder under the test temp dir.
std::string FreshDir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("ws_report_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string LoadError(const std::string& dir) {
  try {
    LoadRunFolder(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Value of attribute `name` in the tag text `tag` ("<path a=\"1\" .../>").
std::string Attr(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t at = tag.find(key);
  if (at == std::string::npos) return "";
  const std::size_t begin = at + key.size();
  return tag.substr(begin, tag.find('"', begin) - begin);
}

struct SeriesTag {
  std::string run, signal;
  int points = 0;
};

std::vector<SeriesTag> SeriesTags(const std::string& html) {
  std::vector<SeriesTag> r;
  const std::string open = "<path class=\"series\"";
  for (std::size_t at = html.find(open); at != std::string::npos; at = html.find(open, at + 1)) {
    const std::string tag = html.substr(at, html.find('>', at) - at + 1);
    r.push_back({Attr(tag, "data-run"), Attr(tag, "data-signal"),
                 std::atoi(Attr(tag, "data-points").c_str())});
  }
  return r;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Well-formedness: every start tag is closed by its own end tag or is self-closing ("<x/>"),
// nothing is closed that is not open. Counts the elements by name. Returns "" or the problem.
std::string CheckTags(const std::string& html, std::map<std::string, int>* counts) {
  std::vector<std::string> stack;
  std::size_t i = 0;
  while ((i = html.find('<', i)) != std::string::npos) {
    const std::size_t end = html.find('>', i);
    if (end == std::string::npos) return "unterminated tag at " + std::to_string(i);
    const std::string tag = html.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.empty()) return "empty tag";
    if (tag[0] == '!') continue;  // <!DOCTYPE html>
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || stack.back() != name)
        return "</" + name + "> closes <" + (stack.empty() ? "nothing" : stack.back()) + ">";
      stack.pop_back();
      continue;
    }
    const std::string name = tag.substr(0, tag.find_first_of(" \n/"));
    ++(*counts)[name];
    if (name == "script" || name == "style") {  // raw text up to its end tag (the charts' JS)
      const std::size_t close = html.find("</" + name + ">", i);
      if (close == std::string::npos) return "<" + name + "> is never closed";
      i = close + name.size() + 3;
      continue;
    }
    if (tag.back() != '/') stack.push_back(name);
  }
  if (!stack.empty()) return "<" + stack.back() + "> is never closed";
  return "";
}

std::vector<RunData> Fixtures() {
  return {LoadRunFolder(kData + "run_a"), LoadRunFolder(kData + "run_b")};
}

TEST(Report, LoadsRunFolder) {
  const RunData a = LoadRunFolder(kData + "run_a");
  EXPECT_EQ(a.scenario, "fixture_bench");
  EXPECT_TRUE(a.completed);
  EXPECT_EQ(a.error, "");
  EXPECT_EQ(a.event_count, 2u);
  EXPECT_EQ(a.trajectory.rows.size(), 61u);
  ASSERT_NE(a.Metric("solver.steps"), nullptr);
  EXPECT_EQ(*a.Metric("solver.steps"), 1005.0);
  EXPECT_EQ(a.Metric("completed"), nullptr);
  EXPECT_EQ(a.Metric("scenario"), nullptr);

  const RunData b = LoadRunFolder(kData + "run_b");
  EXPECT_FALSE(b.completed);
  EXPECT_NE(b.error.find("CVODE failed"), std::string::npos);
  EXPECT_EQ(b.event_count, 0u);
  ASSERT_NE(b.Metric("clutch.CB26.friction_work_J"), nullptr);  // nested objects → dotted keys
  EXPECT_DOUBLE_EQ(*b.Metric("clutch.CB26.friction_work_J"), 2177.5867636844337);
}

TEST(Report, WellFormedWithOneSeriesPerRunAndColumn) {
  const std::string html = RenderHtmlReport(Fixtures(), ReportOptions{});
  std::map<std::string, int> counts;
  EXPECT_EQ(CheckTags(html, &counts), "");
  // a current, b θ_m, c θ̇_wb, d Ṡ_wb, e F_n, f slip, g output torque, h pressure.
  EXPECT_EQ(counts["svg"], 8);
  EXPECT_EQ(Count(html, "<div class=\"panel\">"), 8u);
  // Nothing is loaded from elsewhere: scripts and styles are inline (the only URLs left are the
  // SVG namespace and the licence notes in dygraphs' comments).
  std::size_t library_urls = 0;
  for (const char* text : {report_scripts::kDygraphsJs, report_scripts::kDygraphsCss,
                           report_scripts::kSynchronizerJs, report_scripts::kChartsJs})
    library_urls += Count(text, "http://") + Count(text, "https://");
  EXPECT_EQ(Count(html, "http://") + Count(html, "https://"),
            Count(html, "xmlns=\"http://www.w3.org/2000/svg\"") + library_urls)
      << "no links other than the SVG namespace and the libraries' licence notes";
  EXPECT_EQ(Count(html, "<script src"), 0u);
  EXPECT_EQ(Count(html, "<link"), 0u);
  EXPECT_EQ(Count(html, "@import"), 0u);

  const std::set<std::pair<std::string, std::string>> expected = {
      {"fixture_bench", "current_A"},          {"fixture_bench", "theta_m_rad"},
      {"fixture_bench", "theta_wb_dot_rad_s"}, {"fixture_bench", "S_wb_dot_m_s"},
      {"fixture_bench", "F_n_N"},              {"fixture_shift", "CB26_current_A"},
      {"fixture_shift", "CB26_theta_m_rad"},   {"fixture_shift", "CB26_theta_wb_dot_rad_s"},
      {"fixture_shift", "CB26_S_wb_dot_m_s"},  {"fixture_shift", "CB26_F_n_N"},
      {"fixture_shift", "CB1R_F_n_N"},         {"fixture_shift", "CB26_slip_rpm"},
      {"fixture_shift", "CB1R_slip_rpm"},      {"fixture_shift", "output_torque_Nm"},
      {"fixture_shift", "CB1R_pressure_bar"}};
  const std::vector<SeriesTag> tags = SeriesTags(html);
  EXPECT_EQ(counts["path"], static_cast<int>(tags.size()));
  std::multiset<std::pair<std::string, std::string>> got;
  for (const SeriesTag& t : tags) {
    got.insert({t.run, t.signal});
    EXPECT_GT(t.points, 1) << t.run << ": " << t.signal;
  }
  // Exactly once each; commanded current/pressure, plate speed and the open clutch C35R are out.
  EXPECT_EQ(got, (std::multiset<std::pair<std::string, std::string>>(expected.begin(),
                                                                      expected.end())));
  // Legends say "run: column"; axes carry units.
  EXPECT_NE(html.find(">fixture_shift: CB1R_F_n_N</text>"), std::string::npos);
  EXPECT_NE(html.find(">time [s]</text>"), std::string::npos);
  EXPECT_NE(html.find(">F_n [N]</text>"), std::string::npos);
  EXPECT_NE(html.find(">p [bar]</text>"), std::string::npos);
  // Tick numbers with the decimals their step needs.
  EXPECT_NE(html.find("text-anchor=\"end\">8000</text>"), std::string::npos);   // F_n, step 2000
  EXPECT_NE(html.find("text-anchor=\"end\">12.5</text>"), std::string::npos);   // p, step 2.5
  EXPECT_NE(html.find("text-anchor=\"end\">-0.15</text>"), std::string::npos);  // Ṡ_wb, step 0.05
  EXPECT_NE(html.find("text-anchor=\"middle\">0.4</text>"), std::string::npos); // time, step 0.1
  EXPECT_EQ(html.find("text-anchor=\"end\">-0</text>"), std::string::npos);
}

TEST(Report, SkipsPanelsNoRunHas) {
  const std::string html = RenderHtmlReport({LoadRunFolder(kData + "run_a")}, ReportOptions{});
  EXPECT_EQ(Count(html, "<div class=\"panel\">"), 5u);  // no slip, output torque, pressure
  EXPECT_EQ(html.find("Output torque"), std::string::npos);
  EXPECT_EQ(html.find("pressure"), std::string::npos);
  EXPECT_EQ(SeriesTags(html).size(), 5u);
}

TEST(Report, RunListAndMetricsTable) {
  const std::string html = RenderHtmlReport(Fixtures(), ReportOptions{});
  // Run list: the failed run shows its error.
  EXPECT_NE(html.find("not completed: CVODE failed at t = 0.4 s"), std::string::npos);
  const std::size_t table = html.find("<table id=\"metrics\"");
  ASSERT_NE(table, std::string::npos);
  const std::string metrics = html.substr(table, html.find("</table>", table) - table);
  EXPECT_NE(metrics.find("<th>fixture_bench</th><th>fixture_shift</th>"), std::string::npos);
  EXPECT_NE(metrics.find("<tr data-key=\"completed\"><td class=\"key\">completed</td>"
                         "<td class=\"ok\">yes</td><td class=\"fail\">no</td></tr>"),
            std::string::npos);
  // 4 significant digits; a metric one run lacks shows a dash.
  EXPECT_NE(metrics.find("<td class=\"key\">clutch.friction_work_J</td><td class=\"num\">2589</td>"
                         "<td class=\"num\">—</td>"),
            std::string::npos);
  EXPECT_NE(metrics.find("<td class=\"key\">solver.steps</td><td class=\"num\">1005</td>"
                         "<td class=\"num\">2371</td>"),
            std::string::npos);
  EXPECT_NE(metrics.find("<td class=\"key\">wall_time_s</td><td class=\"num\">0.00504</td>"
                         "<td class=\"num\">0.01387</td>"),
            std::string::npos);
  EXPECT_NE(metrics.find("shift.time_s</td><td class=\"num\">—</td><td class=\"num\">0.4123</td>"),
            std::string::npos);
  EXPECT_NE(metrics.find("clutch.CB26.electrical_energy_J"), std::string::npos);
  // solver.jac_evals is common but not a key scalar: it is in the folded table.
  EXPECT_EQ(metrics.find("solver.jac_evals"), std::string::npos);
  const std::size_t common = html.find("<table id=\"metrics-common\"");
  ASSERT_NE(common, std::string::npos);
  EXPECT_NE(html.find("solver.jac_evals</td><td class=\"num\">37</td><td class=\"num\">75</td>",
                      common),
            std::string::npos);
}

TEST(Report, SameScenarioTwiceIsToldApartByFolder) {
  const std::string dir = FreshDir("same_scenario");
  fs::copy(kData + "run_a", dir + "/before");
  fs::copy(kData + "run_a", dir + "/after");
  const std::string html = RenderHtmlReport({LoadRunFolder(dir + "/before"),
                                             LoadRunFolder(dir + "/after")},
                                            ReportOptions{});
  std::set<std::string> runs;
  for (const SeriesTag& t : SeriesTags(html)) runs.insert(t.run);
  EXPECT_EQ(runs, (std::set<std::string>{"fixture_bench (before)", "fixture_bench (after)"}));
}

TEST(Report, DownsampleKeepsPeaksAndEnds) {
  std::vector<double> y(100000);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = std::sin(1e-3 * static_cast<double>(i));
  y[12345] = 50.0;
  y[77777] = -40.0;
  const std::vector<std::size_t> keep = DownsampleMinMax(y, 2000);
  EXPECT_LE(keep.size(), 2000u);
  EXPECT_GT(keep.size(), 1900u);
  EXPECT_EQ(keep.front(), 0u);
  EXPECT_EQ(keep.back(), y.size() - 1);
  for (std::size_t i = 1; i < keep.size(); ++i) ASSERT_LT(keep[i - 1], keep[i]);
  EXPECT_NE(std::find(keep.begin(), keep.end(), 12345u), keep.end());
  EXPECT_NE(std::find(keep.begin(), keep.end(), 77777u), keep.end());
  EXPECT_EQ(DownsampleMinMax({1, 2, 3}, 2000), (std::vector<std::size_t>{0, 1, 2}));
}

TEST(Report, LongRunIsDownsampledInTheSvg) {
  const std::string dir = FreshDir("long_run");
  {
    std::ofstream csv(dir + "/trajectory.csv");
    csv << "time_s,F_n_N\n";
    for (int i = 0; i < 10000; ++i) csv << 1e-4 * i << "," << (i == 4321 ? 9999.0 : 100.0) << "\n";
  }
  WriteText(dir + "/metrics.json", R"({"scenario": "long", "completed": true})");
  const std::string html = RenderHtmlReport({LoadRunFolder(dir)}, ReportOptions{});
  const std::vector<SeriesTag> tags = SeriesTags(html);
  ASSERT_EQ(tags.size(), 1u);
  EXPECT_LE(tags[0].points, 2000);
  EXPECT_GT(tags[0].points, 1);
  EXPECT_NE(html.find(">10000</text>"), std::string::npos) << "the peak sets the y axis";
}

TEST(Report, ExtraSignals) {
  ReportOptions options;
  options.extra_signals = {"plate_speed_rpm", "pressure_cmd_bar"};
  const std::string html = RenderHtmlReport(Fixtures(), options);
  std::set<std::pair<std::string, std::string>> got;
  for (const SeriesTag& t : SeriesTags(html)) got.insert({t.run, t.signal});
  EXPECT_TRUE(got.count({"fixture_bench", "plate_speed_rpm"}));
  EXPECT_TRUE(got.count({"fixture_shift", "CB1R_pressure_cmd_bar"}));
  EXPECT_NE(html.find(">plate_speed_rpm [rpm]</text>"), std::string::npos);

  options.extra_signals = {"no_such_N"};
  try {
    RenderHtmlReport(Fixtures(), options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("signal 'no_such_N': no run has a column named so or "
                                         "ending in '_no_such_N'; columns of "),
              std::string::npos)
        << e.what();
  }
}

TEST(Report, BadRunFoldersGiveClearErrors) {
  EXPECT_EQ(LoadError(kData + "does_not_exist"),
            kData + "does_not_exist: run folder does not exist (a run folder is written by "
                    "`wedgeshift simulate ... --out DIR`)");
  EXPECT_EQ(LoadError(kData + "run_a/trajectory.csv"),
            kData + "run_a/trajectory.csv: is not a run folder (expected a folder holding "
                    "trajectory.csv and metrics.json)");
  EXPECT_EQ(LoadError(kData + "no_trajectory"),
            kData + "no_trajectory: no trajectory.csv in the run folder (expected trajectory.csv "
                    "and metrics.json, as written by `wedgeshift simulate`)");
  const std::string not_json = LoadError(kData + "not_json");
  EXPECT_EQ(not_json.rfind(kData + "not_json/metrics.json: not valid JSON: parse error at line 1",
                           0),
            0u)
      << not_json;

  const std::string dir = FreshDir("bad");
  fs::create_directories(dir + "/no_metrics");
  fs::copy(kData + "run_a/trajectory.csv", dir + "/no_metrics/trajectory.csv");
  EXPECT_NE(LoadError(dir + "/no_metrics").find("no_metrics: no metrics.json in the run folder"),
            std::string::npos);

  fs::create_directories(dir + "/array");
  fs::copy(kData + "run_a/trajectory.csv", dir + "/array/trajectory.csv");
  WriteText(dir + "/array/metrics.json", "[1, 2]");
  EXPECT_EQ(LoadError(dir + "/array"),
            dir + "/array/metrics.json: expected a JSON object of metrics, got array");
  WriteText(dir + "/array/metrics.json", R"({"scenario": "x", "completed": "yes"})");
  EXPECT_EQ(LoadError(dir + "/array"),
            dir + "/array/metrics.json: key 'completed' must be true or false, got string");
  WriteText(dir + "/array/metrics.json", R"({"completed": true})");
  EXPECT_EQ(LoadError(dir + "/array"),
            dir + "/array/metrics.json: key 'scenario' must be a string (the scenario name), "
                  "missing");

  fs::create_directories(dir + "/no_time");
  WriteText(dir + "/no_time/trajectory.csv", "t,F_n_N\n0,1\n");
  WriteText(dir + "/no_time/metrics.json", R"({"scenario": "x", "completed": true})");
  EXPECT_EQ(LoadError(dir + "/no_time"),
            dir + "/no_time/trajectory.csv: no column 'time_s'; a trajectory's time column is "
                  "time_s; columns: t, F_n_N");
  WriteText(dir + "/no_time/trajectory.csv", "time_s,F_n_N\n0,abc\n");
  EXPECT_NE(LoadError(dir + "/no_time").find("no_time/trajectory.csv: line 2: column F_n_N"),
            std::string::npos);
}

TEST(Report, WriteErrors) {
  try {
    WriteHtmlReport({}, "x.html", ReportOptions{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "report: no run folders given");
  }
  const std::string out = FreshDir("write") + "/no/such/folder/report.html";
  try {
    WriteHtmlReport({kData + "run_a"}, out, ReportOptions{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), out + ": cannot write the report");
  }
  const std::string good = FreshDir("write") + "/report.html";
  EXPECT_EQ(WriteHtmlReport({kData + "run_a", kData + "run_b"}, good, ReportOptions{}), 8u);
  EXPECT_EQ(SeriesTags(ReadText(good)).size(), 15u);
}

// The built tool's `report` subcommand.
TEST(Report, CommandLine) {
  const std::string dir = FreshDir("cli");
  const std::string help = dir + "/help.txt";
  std::system((std::string("\"") + WEDGESHIFT_CLI + "\" --help > \"" + help + "\" 2>&1").c_str());
  ASSERT_NE(ReadText(help).find("report"), std::string::npos) << ReadText(help);
  const std::string log = dir + "/out.txt";
  const std::string cmd = "cd \"" + dir + "\" && \"" + WEDGESHIFT_CLI + "\" report \"" + kData +
                          "run_a\" \"" + kData + "run_b\" > \"" + log + "\" 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << ReadText(log);
  EXPECT_EQ(SeriesTags(ReadText(dir + "/report.html")).size(), 15u) << "default out: report.html";
  const std::string bad = "\"" + std::string(WEDGESHIFT_CLI) + "\" report \"" + kData +
                          "not_json\" --out \"" + dir + "/bad.html\" > \"" + log + "\" 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_NE(ReadText(log).find("not_json/metrics.json: not valid JSON"), std::string::npos)
      << ReadText(log);
}

// The report opens in a real browser offline: the DOM Chromium builds holds every series, and a
// screenshot is drawn.
TEST(Report, RendersInHeadlessChromium) {
  ASSERT_TRUE(chromium::Available()) << chromium::Missing();
  const std::string dir = FreshDir("chromium");
  const std::string report = dir + "/report.html";
  WriteHtmlReport({kData + "run_a", kData + "run_b"}, report, ReportOptions{});
  const chromium::Page page = chromium::DumpDom(report, dir, "", /*log_console=*/false);
  ASSERT_EQ(page.exit_code, 0) << page.log;
  const std::string& text = page.dom;
  EXPECT_EQ(Count(text, "class=\"series\""), 15u) << text.substr(0, 2000);
  EXPECT_EQ(Count(text, "<svg"), 8u);
  EXPECT_NE(text.find("data-signal=\"CB1R_pressure_bar\""), std::string::npos);

  const std::string png = dir + "/report.png";
  ASSERT_EQ(chromium::Screenshot(report, png, dir), 0) << ReadText(dir + "/chromium.log");
  const std::string image = ReadText(png);
  ASSERT_GT(image.size(), 1000u) << ReadText(dir + "/chromium.log");
  EXPECT_EQ(image.substr(1, 3), "PNG");
}

}  // namespace
}  // namespace wedgeshift
