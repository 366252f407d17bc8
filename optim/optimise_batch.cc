#include "optim/optimise_batch.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "io/atomic_dir.h"
#include "io/input_file.h"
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

std::string ShiftOptimisationBatchSummary::BriefReport() const {
  return name + ": " + std::to_string(problems.size()) + " problems, " +
         FormatRounded(wall_time_s) + " s -> " + dir + "/ (calibration.dcm, report.html)\n";
}

ShiftOptimisationBatchSummary RunShiftOptimisationBatch(const ShiftOptimisationOptions& args,
                                                        const JobObserver& observer) {
  BatchFile b;
  LoadYamlFile(args.problem, &b);
  const std::filesystem::path base = std::filesystem::path(args.problem).parent_path();
  const std::string dir = args.out_dir.empty() ? "runs/optim/" + b.name : args.out_dir;
  for (std::size_t i = 0; i < b.problems.size(); ++i)
    if (!std::filesystem::is_regular_file(base / b.problems[i].file))
      throw InputError(args.problem + ": " + IndexKey("problems", i) + ".file: no such file '" +
                       (base / b.problems[i].file).string() + "'");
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
  for (const auto& [name, m] : maps)
    if (m.first.size() >= 2) dcm += CalibrationMapsDcmBlocks(name, m.first, m.second);
  WriteFileAtomically(dir + "/calibration.dcm", dcm);
  // One report: the table of problems, each linking its own before/after report.
  bool all_feasible = true;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"/><title>" << b.name
    << "</title><style>" << ReportStyle() << "</style></head><body>\n<h1>wedgeshift optimise: " << b.name << "</h1>\n<p>"
    << each.size() << " problems on " << threads << " threads, " << FormatRounded(wall)
    << " s wall time.</p>\n<table id=\"batch\"><tr><th>problem</th><th>status</th>"
    << "<th>objective before</th><th>after</th><th>evaluations</th><th>wall time (s)</th></tr>\n";
  for (std::size_t i = 0; i < each.size(); ++i) {
    if (!errors[i].empty()) {
      all_feasible = false;
      h << "<tr><td>" << each[i].problem << "</td><td colspan=\"5\">error: " << errors[i]
        << "</td></tr>\n";
      continue;
    }
    const OptimResult& r = results[i].result;
    all_feasible = all_feasible && r.feasible;
    h << "<tr><td><a href=\"" << results[i].name << "/report.html\">" << results[i].name
      << "</a></td><td>" << (r.feasible ? "feasible" : "no feasible point") << "</td><td>"
      << (r.value0.ok ? FormatRounded(r.value0.f) : "failed") << "</td><td>"
      << (r.value.ok ? FormatRounded(r.value.f) : "failed") << "</td><td>" << r.evaluations
      << "</td><td>" << FormatRounded(r.wall_time_s) << "</td></tr>\n";
  }
  h << "</table>\n</body></html>\n";
  WriteFileAtomically(dir + "/report.html", h.str());
  ShiftOptimisationBatchSummary summary;
  summary.name = b.name;
  summary.dir = dir;
  summary.problems = std::move(results);
  summary.errors = std::move(errors);
  summary.all_feasible = all_feasible;
  summary.wall_time_s = wall;
  return summary;
}

}  // namespace wedgeshift
