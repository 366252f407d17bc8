#include "optim/optimise_batch.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "io/atomic_dir.h"
#include "io/input_file.h"
#include "io/output_files.h"
#include "io/report_charts.h"
#include "io/yaml_archive.h"
#include "core/common/error.h"
#include "core/common/parallel_for.h"
#include "core/common/parameter_path.h"
#include "optim/dcm.h"
#include "optim/shift_problem.h"

namespace wedgeshift {

bool IsBatchFile(const std::string& path) {
  CheckInputFile(path, "a problem or batch file (YAML)", kMaxConfigFileBytes);  // not /dev/zero
  try {
    const YAML::Node n = YAML::LoadFile(path);
    return n.IsMap() && n["problems"].IsDefined();
  } catch (const YAML::Exception&) {
    return false;  // the problem loader reports the YAML error with its file and line
  }
}

namespace {

// The metrics of the batch report's columns (before and after, first operating point).
const char* const kRowMetrics[] = {"shift.completed", "shift.shift_time_s", "shift.jerk_rms_m_s3",
                                   "shift.peak_current_A", "shift.output_torque_dip_Nm"};

// summary.json's before/after metrics of the problem's first operating point.
nlohmann::ordered_json PointMetrics(const std::string& summary_json, const char* which) {
  if (summary_json.empty()) return nlohmann::ordered_json::object();
  const auto s = nlohmann::ordered_json::parse(summary_json, nullptr, false);
  if (s.is_discarded() || !s.contains(which) || !s[which].contains("operating_points"))
    return nlohmann::ordered_json::object();
  for (const auto& [point, v] : s[which]["operating_points"].items())
    if (v.contains("metrics")) return v["metrics"];
  return nlohmann::ordered_json::object();
}

std::string Cell(const nlohmann::ordered_json& m, const char* key) {
  return m.contains(key) && m[key].is_number() ? FormatRounded(m[key].get<double>()) : "-";
}

}  // namespace

std::vector<std::string> ShiftOptimisationBatchSummary::Infeasible() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    if (i < errors.size() && !errors[i].empty())
      out.push_back(problems[i].name.empty() ? "problems[" + std::to_string(i) + "]: error: " + errors[i]
                                             : problems[i].name + ": error: " + errors[i]);
    else if (!problems[i].result.feasible)
      out.push_back(problems[i].name + ": " + problems[i].result.infeasible_reason);
  }
  return out;
}

std::string ShiftOptimisationBatchSummary::BriefReport() const {
  std::string s = name + ": " + std::to_string(problems.size()) + " problems, " +
                  FormatRounded(wall_time_s) + " s -> " + dir +
                  "/ (calibration.dcm, report.html, summary.json)\n";
  const std::vector<std::string> bad = Infeasible();
  if (bad.empty()) return s + "every problem feasible\n";
  s += std::to_string(bad.size()) + " of " + std::to_string(problems.size()) +
       " without a feasible calibration:\n";
  for (const std::string& b : bad) s += "  " + b + "\n";
  return s;
}

ShiftOptimisationBatchSummary RunShiftOptimisationBatch(const ShiftOptimisationOptions& args,
                                                        const JobObserver& observer) {
  BatchFile b;
  LoadYamlFile(args.problem, &b);
  const std::filesystem::path base = std::filesystem::path(args.problem).parent_path();
  const std::string dir = args.out_dir.empty() ? "runs/optim/" + b.name : args.out_dir;
  for (std::size_t i = 0; i < b.problems.size(); ++i)
    if (const std::string why = InputFileProblem((base / b.problems[i].file).string(),
                                                 "an optimiser problem file", kMaxConfigFileBytes);
        !why.empty())
      throw InputError(args.problem + ": " + IndexKey("problems", i) + ".file: '" +
                       (base / b.problems[i].file).string() + "': " + why);
  std::map<std::string, std::map<double, std::size_t>> group_throttles;  // map -> throttle -> index
  for (std::size_t i = 0; i < b.problems.size(); ++i) {
    const BatchEntry& e = b.problems[i];
    if (e.map.empty()) continue;
    auto [it, fresh] = group_throttles[e.map].emplace(e.throttle, i);
    if (!fresh)
      throw InputError(args.problem + ": " + IndexKey("problems", i) + ".throttle_pct: " +
                       FormatRounded(e.throttle) + " % is already problems[" +
                       std::to_string(it->second) + "] of map '" + e.map +
                       "'; a map needs one problem per throttle");
  }
  std::vector<ShiftOptimisationOptions> each;
  for (const BatchEntry& e : b.problems) {
    ShiftOptimisationOptions a = args;
    a.problem = (base / e.file).lexically_normal().string();
    a.jobs = 1;  // parallel over problems
    ProblemFile pf = LoadProblemFile(a.problem);  // errors before anything runs
    a.out_dir = dir + "/" + pf.name;
    for (std::size_t j = 0; j < each.size(); ++j)
      if (each[j].out_dir == a.out_dir)  // two runs would write one folder
        throw InputError(args.problem + ": " + IndexKey("problems", each.size()) +
                         ".file: problem '" + pf.name + "' is already problems[" +
                         std::to_string(j) + "]; each problem needs its own name");
    each.push_back(a);
  }
  // A map's DCM labels are "<map>.<phase>...", a calibration's "<problem name>.<phase>...":
  // a map named like a problem would write its labels twice.
  for (std::size_t i = 0; i < b.problems.size(); ++i)
    for (std::size_t j = 0; j < each.size(); ++j)
      if (!b.problems[i].map.empty() &&
          std::filesystem::path(each[j].out_dir).filename().string() == b.problems[i].map)
        throw InputError(args.problem + ": " + IndexKey("problems", i) + ".map: '" +
                         b.problems[i].map + "' is the name of problems[" + std::to_string(j) +
                         "]; a map needs a name of its own (its DCM labels would repeat the problem's)");
  // One batch writer at a time (each problem's folder has its own AtomicDir and lock inside).
  std::filesystem::path norm = std::filesystem::path(dir).lexically_normal();
  if (norm.filename().empty()) norm = norm.parent_path();
  std::error_code ec;
  std::filesystem::create_directories(norm, ec);
  if (ec) throw InputError(dir + ": cannot create the output folder: " + ec.message());
  const FolderLock batch_lock(
      dir, (norm.parent_path() / ("." + norm.filename().string() + ".lock")).string());
  const std::size_t threads = std::min<std::size_t>(each.size(), ThreadCount(args.jobs));
  std::vector<ShiftOptimisationSummary> results(each.size());
  std::vector<std::string> errors(each.size());
  std::size_t done = 0;  // under out_mutex
  std::mutex out_mutex;
  const auto t0 = std::chrono::steady_clock::now();
  ParallelFor(each.size(), threads, [&](std::size_t i, std::size_t) {
      std::string said;  // its "resuming from ..." line, printed with its result
      JobObserver quiet;
      quiet.message = [&said](const std::string& m) { said += m; };
      try {
        results[i] = RunShiftOptimisation(each[i], quiet);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
      std::lock_guard<std::mutex> lock(out_mutex);
      const std::string line =
          "[" + std::to_string(++done) + "/" + std::to_string(each.size()) + "] " +
          (errors[i].empty() ? said + results[i].BriefReport()
                             : each[i].problem + ": error: " + errors[i] + "\n");
      if (observer.message) observer.message(line);
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // One DCM: every calibration, then the maps over throttle of each group.
  DcmOptions dopt;
  dopt.comment = "wedgeshift optimise " + args.problem + ": " + std::to_string(each.size()) +
                 " shift calibrations";
  std::string dcm = DcmHeader(dopt);
  std::map<std::string, std::pair<std::vector<ShiftCalibration>, std::vector<double>>> maps;
  for (std::size_t i = 0; i < each.size(); ++i) {
    if (!errors[i].empty()) continue;
    // Labels by problem name: two problems may start from one calibration file (1->2 at 30 and
    // 50 %), and a DCM label must be unique.
    ShiftCalibration c = results[i].calibration;
    c.name = results[i].name;
    dcm += CalibrationDcmBlocks(c);
    if (!b.problems[i].map.empty()) {
      maps[b.problems[i].map].first.push_back(results[i].calibration);
      maps[b.problems[i].map].second.push_back(b.problems[i].throttle);
    }
  }
  for (auto& [name, m] : maps) {
    // The map's Y axis must increase: the group's calibrations in throttle order.
    std::vector<std::size_t> order(m.second.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return m.second[a] < m.second[b]; });
    std::vector<ShiftCalibration> cs;
    std::vector<double> th;
    for (std::size_t k : order) {
      cs.push_back(m.first[k]);
      th.push_back(m.second[k]);
    }
    dcm += CalibrationMapsDcmBlocks(name, cs, th);  // one throttle: a one-row map
  }
  WriteFileAtomically(dir + "/calibration.dcm", dcm);
  // One report: the table of problems (a row each: status, why not feasible, objective and
  // the main metrics before/after, linking its own before/after report), then the summary.
  ShiftOptimisationBatchSummary summary;
  summary.name = b.name;
  summary.dir = dir;
  summary.problems = results;
  summary.errors = errors;
  summary.wall_time_s = wall;
  for (std::size_t i = 0; i < each.size(); ++i)
    if (summary.problems[i].name.empty())
      summary.problems[i].name = std::filesystem::path(each[i].out_dir).filename().string();
  const std::vector<std::string> infeasible = summary.Infeasible();
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"/><title>" << HtmlEscape(b.name)
    << "</title><style>" << ReportStyle() << "</style></head><body>\n<h1>wedgeshift optimise: "
    << HtmlEscape(b.name) << "</h1>\n<p>" << each.size() << " problems on " << threads
    << " threads, " << FormatRounded(wall) << " s wall time.</p>\n";
  h << "<h2>Summary</h2>\n<p id=\"summary\">";
  if (infeasible.empty()) {
    h << "Every problem has a feasible calibration.</p>\n";
  } else {
    h << infeasible.size() << " of " << each.size()
      << " problems without a feasible calibration (the least-violation point is in the DCM):</p>\n"
      << "<ul id=\"infeasible\">\n";
    for (const std::string& w : infeasible) h << "<li>" << HtmlEscape(w) << "</li>\n";
    h << "</ul>\n";
  }
  h << "<table id=\"batch\"><tr><th>problem</th><th>map</th><th>throttle (%)</th><th>status</th>"
    << "<th>objective before</th><th>after</th>";
  for (const char* k : kRowMetrics) h << "<th>" << k << " before</th><th>after</th>";
  h << "<th>evaluations</th><th>wall time (s)</th></tr>\n";
  nlohmann::ordered_json js;
  js["name"] = b.name;
  js["batch_file"] = args.problem;
  js["threads"] = threads;
  js["wall_time_s"] = wall;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < each.size(); ++i) {
    const std::string pname = summary.problems[i].name;
    nlohmann::ordered_json row;
    row["name"] = pname;
    row["problem"] = each[i].problem;
    row["map"] = b.problems[i].map;
    row["throttle_pct"] = b.problems[i].throttle;
    h << "<tr><td>";
    if (!errors[i].empty()) {
      h << HtmlEscape(each[i].problem) << "</td><td>" << HtmlEscape(b.problems[i].map) << "</td><td>"
        << FormatRounded(b.problems[i].throttle) << "</td><td colspan=\""
        << 5 + 2 * std::size(kRowMetrics) << "\">error: " << HtmlEscape(errors[i]) << "</td></tr>\n";
      row["status"] = "error";
      row["error"] = errors[i];
      rows.push_back(row);
      continue;
    }
    const OptimResult& r = results[i].result;
    const auto mb = PointMetrics(results[i].summary_json, "before");
    const auto ma = PointMetrics(results[i].summary_json, "after");
    h << "<a href=\"" << HtmlEscape(pname) << "/report.html\">" << HtmlEscape(pname) << "</a></td><td>"
      << HtmlEscape(b.problems[i].map) << "</td><td>" << FormatRounded(b.problems[i].throttle)
      << "</td><td>"
      << (r.feasible ? std::string("feasible")
                     : "no feasible point: " + HtmlEscape(r.infeasible_reason))
      << "</td><td>" << (r.value0.ok ? FormatRounded(r.value0.f) : "failed") << "</td><td>"
      << (r.value.ok ? FormatRounded(r.value.f) : "failed") << "</td>";
    for (const char* k : kRowMetrics) h << "<td>" << Cell(mb, k) << "</td><td>" << Cell(ma, k) << "</td>";
    h << "<td>" << r.evaluations << "</td><td>" << FormatRounded(r.wall_time_s) << "</td></tr>\n";
    row["status"] = r.feasible ? "feasible" : "infeasible";
    if (!r.feasible) row["infeasible_reason"] = r.infeasible_reason;
    if (r.value0.ok) row["objective_before"] = r.value0.f;
    if (r.value.ok) row["objective_after"] = r.value.f;
    row["evaluations"] = r.evaluations;
    row["wall_time_s"] = r.wall_time_s;
    row["metrics_before"] = mb;
    row["metrics_after"] = ma;
    rows.push_back(row);
  }
  h << "</table>\n</body></html>\n";
  js["all_feasible"] = infeasible.empty();
  js["infeasible"] = infeasible;
  js["problems"] = rows;
  WriteFileAtomically(dir + "/report.html", h.str());
  WriteFileAtomically(dir + "/summary.json", js.dump(2) + "\n");
  summary.all_feasible = infeasible.empty();
  return summary;
}

}  // namespace wedgeshift
