#include "app/cli/paper_command.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iomanip>
#include <map>
#include <sstream>
#include <vector>

#include "app/cli/report_command.h"
#include "io/run_output.h"
#include "io/csv_writer.h"
#include "io/progress.h"
#include "io/scenario_file.h"
#include "core/common/error.h"
#include "core/sim/simulate.h"

namespace wedgeshift {
namespace {

// The scenarios of issue 3 / paper §5–6, by file stem under data/scenarios.
const std::vector<std::pair<std::string, std::string>> kScenarios = {
    {"a", "a_upshift_1_2_slope_a"},         {"b", "b_upshift_1_2_slope_b"},
    {"c", "c_upshift_1_2_hydraulic"},       {"d", "d_downshift_2_1_slope_a"},
    {"d'", "d_downshift_2_1_wrong_slope"},  {"e", "e_upshift_5_6_slope_b"},
    {"e'", "e_upshift_5_6_wrong_slope"},    {"fA", "f_bench_slope_a"},
    {"fB", "f_bench_slope_b"},              {"g", "g_dyno_1_2_15pct"}};

// One report per figure of the paper, overlaying the runs it compares.
const std::vector<std::pair<std::string, std::vector<std::string>>> kFigures = {
    {"fig11_upshift_1_2", {"a", "b", "c"}},
    {"fig12_downshift_2_1", {"d", "d'"}},
    {"fig13_upshift_5_6", {"e", "e'"}},
    {"fig15_bench", {"fA", "fB"}},
    {"fig16_dyno", {"g"}}};

struct Row {
  std::string what;
  double paper;   // NaN: the paper gives no number
  double ours;    // NaN: we have none (the run did not reach that point)
  std::string unit;
};

double MetricOrNan(const SimResult& r, const std::string& key) {
  for (const auto& m : r.metrics)
    if (m.key == key) return m.value;
  return std::nan("");
}

std::string Num(double v) {
  if (std::isnan(v)) return "-";
  std::ostringstream o;
  o << std::setprecision(4) << v;
  return o.str();
}

}  // namespace

std::string PaperDataDir(const std::string& given, const char* argv0) {
  namespace fs = std::filesystem;
  if (!given.empty()) return given;
  std::vector<std::string> tried = {"data"};
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);  // the binary, wherever it was called
  if (ec && argv0) exe = fs::weakly_canonical(fs::path(argv0), ec);
  if (!ec) tried.push_back((exe.parent_path().parent_path() / "share/wedgeshift/data").string());
#ifdef WEDGESHIFT_SOURCE_DATA_DIR
  tried.push_back(WEDGESHIFT_SOURCE_DATA_DIR);
#endif
  for (const std::string& d : tried)
    if (fs::is_directory(fs::path(d) / "scenarios", ec)) return d;
  std::string list;
  for (const std::string& d : tried) list += (list.empty() ? "" : ", ") + d;
  throw InputError("wedgeshift paper --data: no data folder with scenarios/ found (tried " + list +
                   "): pass --data DIR");
}

int RunPaper(const std::string& data_dir, const std::string& out_dir, std::ostream& out) {
  std::map<std::string, SimResult> runs;
  std::map<std::string, std::string> dir_of;
  std::vector<std::string> dirs;
  ProgressOptions po;
  po.label = "paper";
  po.unit = "scenarios";
  po.total = static_cast<long>(kScenarios.size());
  po.tty = StderrIsTerminal();
  Progress progress(&std::cerr, po);
  for (const auto& [id, stem] : kScenarios) {
    const std::string file = data_dir + "/scenarios/" + stem + ".yaml";
    Scenario sc;
    LoadScenarioFile(file, &sc);
    SimulateOutcome r;
    try {
      r = Simulate(sc);
    } catch (const InputError& e) {
      throw InputError(file + ": " + e.what());
    }
    const std::string dir = out_dir + "/" + sc.name;
    WriteRunFolder(dir, sc, r);
    dirs.push_back(dir);
    dir_of[id] = dir;
    out << "(" << id << ") " << sc.name << ": " << (r.ok() ? "done" : "FAILED: " + r.error)
        << ", " << r.result.stats.steps << " steps, " << std::setprecision(3)
        << r.result.wall_time_s * 1e3 << " ms\n";
    runs[id] = r.result;
    progress.Update(static_cast<long>(runs.size()), "last: " + sc.name);
  }
  progress.Finish(static_cast<long>(runs.size()));

  const double nan = std::nan("");
  const SimResult &a = runs["a"], &b = runs["b"], &c = runs["c"], &d = runs["d"], &e = runs["e"],
                  &fA = runs["fA"], &fB = runs["fB"], &g = runs["g"];
  const double t_cmd = MetricOrNan(a, "shift.command_time_s");
  const double t_a = MetricOrNan(a, "shift.shift_time_s");
  const double window_end = t_cmd + (std::isnan(t_a) ? 0.78 : t_a);
  std::vector<Row> rows = {
      {"(a) 1-2 Slope A: shift time", 0.78, t_a, "s"},
      {"(a) end phase: F_n at its start", 1508, MetricOrNan(a, "shift.end_phase.F_n_start_N"), "N"},
      {"(a) end phase: F_n peak", 3314, MetricOrNan(a, "shift.end_phase.F_n_peak_N"), "N"},
      {"(a) end phase: time to the peak", 0.12, MetricOrNan(a, "shift.end_phase.time_to_peak_s"), "s"},
      {"(b) 1-2 Slope B: locks (1 yes, 0 no)", 0, MetricOrNan(b, "shift.completed"), ""},
      {"(b)/(a) mean output torque over (a)'s shift", 0.5,
       b.trajectory.MeanOver("output_torque_Nm", t_cmd, window_end) /
           a.trajectory.MeanOver("output_torque_Nm", t_cmd, window_end),
       ""},
      {"(c) hydraulic 1-2: shift time (paper: close to (a))", nan, MetricOrNan(c, "shift.shift_time_s"), "s"},
      {"(d) 2-1 Slope A: shift time", 0.81, MetricOrNan(d, "shift.shift_time_s"), "s"},
      {"(d) on-coming F_n peak", 4350, MetricOrNan(d, "shift.oncoming_peak_F_n_N"), "N"},
      {"(d) end phase: time to the peak", 0.08, MetricOrNan(d, "shift.end_phase.time_to_peak_s"), "s"},
      {"(d) peak current", 4, MetricOrNan(d, "shift.peak_current_A"), "A"},
      {"(d') 2-1 wrong slope: locks (1 yes, 0 no)", 0,
       MetricOrNan(runs["d'"], "shift.completed"), ""},
      {"(e) 5-6 Slope B: shift time", 1.0, MetricOrNan(e, "shift.shift_time_s"), "s"},
      {"(e) on-coming slope W (paper: B = -1)", -1, MetricOrNan(e, "shift.oncoming_slope_W"), ""},
      {"(e) end phase: F_n at its start", 842, MetricOrNan(e, "shift.end_phase.F_n_start_N"), "N"},
      {"(e) end phase: F_n peak", 4853, MetricOrNan(e, "shift.end_phase.F_n_peak_N"), "N"},
      {"(e) end phase: time to the peak", 0.12, MetricOrNan(e, "shift.end_phase.time_to_peak_s"), "s"},
      {"(e) peak current", 4, MetricOrNan(e, "shift.peak_current_A"), "A"},
      {"(e') 5-6 wrong slope: shift time (paper: degrades)", nan,
       MetricOrNan(runs["e'"], "shift.shift_time_s"), "s"},
      {"(f) bench: mean F_n Slope A / Slope B", 2.74,
       fA.trajectory.MeanOver("F_n_N", 0.3, 1.2) / fB.trajectory.MeanOver("F_n_N", 0.3, 1.2), ""},
      {"(g) dyno 1-2 15 %: shift time", 1.04, MetricOrNan(g, "shift.shift_time_s"), "s"},
      {"(g) on-coming F_n peak", 5000, MetricOrNan(g, "shift.oncoming_peak_F_n_N"), "N"},
      {"(g) end phase: time to the peak", 0.14, MetricOrNan(g, "shift.end_phase.time_to_peak_s"), "s"},
  };

  std::ostringstream table;
  table << "\n" << std::left << std::setw(52) << "quantity" << std::right << std::setw(10)
        << "paper" << std::setw(10) << "ours" << std::setw(9) << "ratio" << "  unit\n";
  // Written whole (renamed into place on Close): never a half table.
  CsvWriter csv(out_dir + "/paper_comparison.csv", {"quantity", "paper", "ours", "ratio", "unit"},
                "", /*replace_atomically=*/true);
  for (const Row& r : rows) {
    const double ratio = (std::isnan(r.paper) || r.paper == 0 || std::isnan(r.ours))
                             ? nan
                             : r.ours / r.paper;
    table << std::left << std::setw(52) << r.what << std::right << std::setw(10) << Num(r.paper)
          << std::setw(10) << Num(r.ours) << std::setw(9) << Num(ratio) << "  " << r.unit << "\n";
    csv.MixedRow(std::vector<CsvCell>{r.what, r.paper, r.ours, ratio, r.unit});
  }
  csv.Close();
  out << table.str();
  out << "\nWhy we differ: docs/paper.md.\n";
  RunReport(dirs, out_dir + "/report.html", out);
  for (const auto& [fig, ids] : kFigures) {
    std::vector<std::string> fig_dirs;
    for (const auto& id : ids) fig_dirs.push_back(dir_of[id]);
    RunReport(fig_dirs, out_dir + "/" + fig + ".html", out);
  }
  out << "tables: " << out_dir << "/paper_comparison.csv\n";
  return 0;
}

}  // namespace wedgeshift
