#pragma once
// `wedgeshift optimise BATCH.yaml`: several problem files (data/optim/all_shifts.yaml), each
// with its own calibration, optimised in parallel (one problem per thread, --jobs threads),
// each into DIR/<problem name>/ as a single problem would be; then DIR/calibration.dcm with
// every calibration plus, per `map` group, KENNFELD maps over throttle_pct, and DIR/report.html
// with the table of all problems linking each one's report.
//
//   name: all_shifts
//   problems:
//     - {file: upshift_1_2_15pct.yaml, map: upshift_1_2, throttle_pct: 15}
//     - {file: upshift_5_6.yaml}
#include <ostream>
#include <string>
#include <vector>

#include "app/cli/optimise_command.h"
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
// Exit code 0 when every problem ended feasible, 2 otherwise.
int RunOptimiseBatch(const OptimiseArgs& args, std::ostream& out);

}  // namespace wedgeshift
