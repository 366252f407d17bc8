#include "app/cli/optimise_batch.h"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "app/io/atomic_dir.h"
#include "app/io/input_file.h"
#include "app/io/yaml_archive.h"
#include "core/common/error.h"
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

int RunOptimiseBatch(const OptimiseArgs& args, std::ostream& out) {
  BatchFile b;
  LoadYamlFile(args.problem, &b);
  const std::filesystem::path base = std::filesystem::path(args.problem).parent_path();
  const std::string dir = args.out_dir.empty() ? "runs/optim/" + b.name : args.out_dir;
  for (std::size_t i = 0; i < b.problems.size(); ++i)
    if (!std::filesystem::is_regular_file(base / b.problems[i].file))
      throw InputError(args.problem + ": " + IndexKey("problems", i) + ".file: no such file '" +
                       (base / b.problems[i].file).string() + "'");
  std::vector<OptimiseArgs> each;
  for (const BatchEntry& e : b.problems) {
    OptimiseArgs a = args;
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
  const std::size_t threads =
      std::min<std::size_t>(each.size(), args.jobs > 0 ? args.jobs
                                                      : std::max(1u, std::thread::hardware_concurrency()));
  std::vector<OptimiseOutcome> results(each.size());
  std::vector<std::string> errors(each.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex out_mutex;
  const auto t0 = std::chrono::steady_clock::now();
  const auto work = [&]() {
    for (std::size_t i = next++; i < each.size(); i = next++) {
      std::ostringstream line;
      try {
        results[i] = OptimiseOne(each[i], line, false);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
      std::lock_guard<std::mutex> lock(out_mutex);
      out << "[" << ++done << "/" << each.size() << "] "
          << (errors[i].empty() ? line.str() : each[i].problem + ": error: " + errors[i] + "\n")
          << std::flush;
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(work);
  for (std::thread& t : pool) t.join();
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
    << "</title><style>body{font-family:sans-serif}td,th{padding:2px 8px;border-bottom:1px solid #ddd}"
    << "</style></head><body>\n<h1>wedgeshift optimise: " << b.name << "</h1>\n<p>"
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
  out << b.name << ": " << each.size() << " problems, " << FormatRounded(wall) << " s -> " << dir
      << "/ (calibration.dcm, report.html)\n";
  return all_feasible ? 0 : 2;
}

}  // namespace wedgeshift
