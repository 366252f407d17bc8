#pragma once
// The files of `wedgeshift design` (app/cli/design_command.h), written into the staging folder
// of an AtomicDir: design.yaml, calibrations/, pareto.csv, evaluations.csv, summary.json,
// report.html (Pareto plot, objective over α × n, per shift paper vs optimum in the paper's
// panels through io/html_report.h; runs/ and shifts/ hold their run folders and pages).
#include <cstddef>
#include <string>

#include "io/atomic_dir.h"
#include "design/design_engine.h"
#include "design/design_model.h"

namespace wedgeshift {

void WriteDesignOutputs(const AtomicDir& out, const ActuatorDesignModel& model,
                        const DesignEvaluator& ev, const DesignResult& r,
                        const std::string& problem_file, const std::string& store_path,
                        std::size_t jobs);

// design.yaml's text: a `set:` map of hardware keys (every wedge actuator of every shift).
std::string DesignOverlayYaml(const ActuatorDesignModel& model, const DesignRecord& d,
                              const std::string& comment);

}  // namespace wedgeshift
