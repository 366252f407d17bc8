#include "io/run_output.h"

#include <fstream>

#include <nlohmann/json.hpp>

#include "io/csv.h"
#include "io/output_files.h"
#include "io/yaml_archive.h"
#include "core/common/error.h"

namespace wedgeshift {

std::string MetricsJson(const SimulateOutcome& outcome) {
  using nlohmann::ordered_json;
  const SimResult& r = outcome.result;
  ordered_json j;
  j["scenario"] = r.scenario;
  j["completed"] = outcome.ok();
  if (!outcome.ok()) j["error"] = outcome.error;
  for (const Metric& m : r.metrics) {
    if (m.key == "completed") continue;
    // "clutch.CB26.friction_work_J" -> j["clutch"]["CB26"]["friction_work_J"]
    ordered_json* node = &j;
    std::size_t start = 0;
    while (true) {
      const std::size_t dot = m.key.find('.', start);
      if (dot == std::string::npos) {
        (*node)[m.key.substr(start)] = m.value;
        break;
      }
      node = &(*node)[m.key.substr(start, dot - start)];
      start = dot + 1;
    }
  }
  ordered_json events = ordered_json::array();
  for (const ModelEvent& e : r.events)
    events.push_back({{"time_s", e.time_s}, {"actuator", e.actuator}, {"what", e.what},
                      {"value", e.value}});
  j["events"] = events;
  return j.dump(2) + "\n";
}

const std::vector<std::string>& RunFolderFiles() {
  static const std::vector<std::string> kFiles = {"trajectory.csv", "metrics.json", "config.yaml"};
  return kFiles;
}

RunFolderWriter::RunFolderWriter(const std::string& dir) : out_(dir, RunFolderFiles()) {
  // What a reader of a stale staging folder (a killed writer) finds.
  WriteTextFile(out_.Path("metrics.json"),
            "{\n  \"completed\": false,\n  \"error\": \"incomplete: the run was still being "
            "written (or its writer was killed)\"\n}\n");
}

void RunFolderWriter::Begin(const std::vector<std::string>& columns) {
  csv_ = std::make_unique<CsvWriter>(out_.Path("trajectory.csv"), columns,
                                     out_.dir() + "/trajectory.csv");
}

void RunFolderWriter::Row(const std::vector<double>& row) { csv_->Row(row); }

void RunFolderWriter::Finish(const Scenario& resolved, const SimulateOutcome& outcome) {
  if (!csv_) Begin(outcome.result.trajectory.columns);
  try {
    csv_->Close();
  } catch (const InputError&) {
    if (outcome.ok()) throw;  // else the run's error already says what went wrong
  }
  WriteTextFile(out_.Path("metrics.json"), MetricsJson(outcome));
  WriteYamlFile(out_.Path("config.yaml"), resolved);
  out_.Commit();
}

void WriteRunFolder(const std::string& dir, const Scenario& resolved,
                    const SimulateOutcome& outcome) {
  RunFolderWriter w(dir);
  const Trajectory& tr = outcome.result.trajectory;
  w.Begin(tr.columns);
  for (const auto& row : tr.rows) w.Row(row);
  w.Finish(resolved, outcome);
}

}  // namespace wedgeshift
