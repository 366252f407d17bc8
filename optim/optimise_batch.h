#pragma once
// `wedgeshift optimise BATCH.yaml`: several problem files (data/optim/all_shifts.yaml), each
// with its own calibration, optimised in parallel (one problem per thread, --jobs threads),
// each into DIR/<problem name>/ as a single problem would be; then DIR/calibration.dcm with
// every calibration plus, per `map` group, KENNFELD maps over throttle_pct (a group of one
// throttle too: a one-row map), DIR/report.html with the table of all problems (a row each:
// status, why not feasible, objective and main metrics before/after, a link to its report) and
// the summary naming every problem without a feasible calibration and why, and DIR/summary.json
// with the same.
//
//   name: all_shifts
//   problems:
//     - {file: upshift_1_2_15pct.yaml, map: upshift_1_2, throttle_pct: 15}
//     - {file: upshift_5_6.yaml}
#include <string>
#include <vector>

#include "optim/optimise_job.h"
#include "core/common/field.h"

namespace wedgeshift {

struct BatchEntry {
  std::string file;
  std::string map;
  double throttle = 0.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"file", &file, "problem file, relative to the batch file"});
    a->Visit(Text{"map", &map, "group name: the group's calibrations become maps over throttle",
                  false});
    a->Visit(Quantity{"throttle_pct", &throttle, kUnit, 0.0, 100.0,
                      "throttle of this problem (Y axis of the map)", false});
  }
};

struct BatchFile {
  std::string name;
  std::vector<BatchEntry> problems;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"name", &name, "batch name"});
    a->Visit(NestedList<BatchEntry>{"problems", &problems, "problem files to optimise"});
  }
};

// True when the YAML file is a batch (has a top-level `problems` key).
bool IsBatchFile(const std::string& path);

struct ShiftOptimisationBatchSummary {
  std::string name, dir;
  std::vector<ShiftOptimisationSummary> problems;  // in the batch file's order
  std::vector<std::string> errors;                 // per problem; empty when it ran
  bool all_feasible = false;
  double wall_time_s = 0.0;
  // "<name>: why" for every problem that ended without a feasible point or with an error.
  std::vector<std::string> Infeasible() const;
  // "<name>: N problems, t s -> DIR/ (...)", then "every problem feasible" or one line per
  // Infeasible() entry.
  std::string BriefReport() const;
};

// Every problem of the batch file options.problem (one per thread), then the batch's DCM and
// report. A problem that fails is recorded in `errors`, the others go on; each finished problem
// is announced through observer.message ("[k/N] <its BriefReport>").
ShiftOptimisationBatchSummary RunShiftOptimisationBatch(const ShiftOptimisationOptions& options,
                                                        const JobObserver& observer = {});

}  // namespace wedgeshift
