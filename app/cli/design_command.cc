#include "app/cli/design_command.h"

#include <iostream>
#include <memory>

#include "app/cli/job_options.h"
#include "design/design_job.h"
#include "design/design_model.h"
#include "design/design_mpi.h"
#include "io/progress.h"
#include "studies/mpi_runner.h"

namespace wedgeshift {
namespace {

JobObserver Observer() { return TerminalObserver("design", "designs", &std::cout, 10.0); }

int Report(const DesignSummary& s) {
  std::cout << s.BriefReport();
  return s.feasible ? 0 : 2;
}

}  // namespace

std::function<int()> AddDesignCommand(CLI::App& app) {
  auto args = std::make_shared<DesignOptions>();
  CLI::App* sub = app.add_subcommand(
      "design", "Optimise the actuator design (alpha, n, ...; problem file: data/design/*.yaml), "
                "each design judged with its own robust calibrations; write design.yaml, "
                "calibrations/, pareto.csv, summary.json, report.html to --out");
  AddInputAndOut(sub, "PROBLEM", &args->problem,
                 "design problem YAML (e.g. data/design/actuator_alpha_n.yaml)", &args->out_dir,
                 "output folder (default runs/design/<problem name>)");
  AddJobs(sub, &args->jobs, "threads (the designs of a sampled batch and the shifts of a design in parallel; "
          "default: every core; under mpirun: per rank, default 1)");
  sub->add_flag("--restart", args->restart,
                "discard the stored designs of a different problem (DIR.designs.sqlite)");
  return [sub, args]() {
    if (!*sub) return -1;
    if (!LaunchedByMpirun()) return Report(RunDesign(*args, Observer()));
    // Under mpirun: rank 0 searches, every rank evaluates the sampled batches (design_mpi.h);
    // one thread per rank for those unless --jobs says otherwise.
    DesignOptions a = *args;
    if (a.jobs <= 0) a.jobs = 1;
    return RunDesignMpi(
        [a](const DesignBatchRunner& runner, int ranks) {
          DesignOptions o = a;
          o.runner = &runner;
          o.ranks = ranks;
          return Report(RunDesign(o, Observer()));
        },
        [a]() -> std::unique_ptr<DesignModel> {
          return std::make_unique<ActuatorDesignModel>(LoadDesignProblemFile(a.problem), a.problem);
        },
        static_cast<std::size_t>(a.jobs));
  };
}

}  // namespace wedgeshift
