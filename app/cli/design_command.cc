#include "app/cli/design_command.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/cli/design_output.h"
#include "app/io/atomic_dir.h"
#include "app/io/input_file.h"
#include "app/io/progress.h"
#include "core/common/error.h"
#include "optim/design/design_engine.h"
#include "optim/design/design_model.h"
#include "optim/design/design_mpi.h"
#include "optim/design/design_store.h"
#include "optim/shift_problem.h"
#include "studies/mpi_runner.h"
#include "studies/study_store.h"

namespace wedgeshift {
namespace {

std::string Bytes(const std::string& path) { return ReadInputFile(path, "a design input file"); }

// The problem's identity for the store: its bytes and those of every file it names.
std::string ProblemHash(const DesignProblemFile& pf, const std::string& file) {
  std::string text = Bytes(file);
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  for (const DesignShift& s : pf.shifts) {
    text += "\n---\n" + Bytes((dir / s.problem).string());
    if (!s.scenario.empty()) text += "\n---\n" + Bytes((dir / s.scenario).string());
  }
  return HashText(text);
}

// Evaluations, rate and ETA against the search's budget, through the common progress line
// (app/io/progress.h): refreshed in place on a terminal, a plain line every 10 s otherwise.
class DesignProgressLine {
 public:
  DesignProgressLine(std::size_t budget, std::size_t stored) : progress_(&std::cerr, Options(budget, stored)) {}
  void Update(std::size_t designs, std::size_t from_store, const std::string& stage, bool final) {
    const std::string detail = stage + ", " + std::to_string(from_store) + " from the store";
    if (final) progress_.Finish(static_cast<long>(designs), detail);
    else progress_.Update(static_cast<long>(designs), detail);
  }

 private:
  static ProgressOptions Options(std::size_t budget, std::size_t stored) {
    ProgressOptions o;
    o.label = "design";
    o.unit = "designs";
    o.total = static_cast<long>(budget);  // the search's budget: an upper bound
    o.done_before = static_cast<long>(stored);
    o.tty = StderrIsTerminal();
    o.plain_interval_s = 10.0;
    return o;
  }
  Progress progress_;
};

}  // namespace

std::function<int()> AddDesignCommand(CLI::App& app) {
  auto args = std::make_shared<DesignArgs>();
  CLI::App* sub = app.add_subcommand(
      "design", "Optimise the actuator design (alpha, n, ...; problem file: data/design/*.yaml), "
                "each design judged with its own robust calibrations; write design.yaml, "
                "calibrations/, pareto.csv, summary.json, report.html to --out");
  sub->add_option("PROBLEM", args->problem, "design problem YAML (e.g. data/design/actuator_alpha_n.yaml)")
      ->required()->check(CLI::ExistingFile);
  sub->add_option("--out", args->out_dir, "output folder (default runs/design/<problem name>)");
  sub->add_option("--jobs", args->jobs, "threads (the designs of a sampled batch and the shifts of a design in parallel; "
                  "default: every core; under mpirun: per rank, default 1)")
      ->check(CLI::Range(1, 1024));
  sub->add_flag("--restart", args->restart,
                "discard the stored designs of a different problem (DIR.designs.sqlite)");
  return [sub, args]() {
    if (!*sub) return -1;
    if (!LaunchedByMpirun()) return RunDesign(*args, std::cout);
    // Under mpirun: rank 0 searches, every rank evaluates the sampled batches (design_mpi.h);
    // one thread per rank for those unless --jobs says otherwise.
    DesignArgs a = *args;
    if (a.jobs <= 0) a.jobs = 1;
    return RunDesignMpi(
        [a](const DesignBatchRunner& runner, int ranks) { return RunDesign(a, std::cout, &runner, ranks); },
        [a]() -> std::unique_ptr<DesignModel> {
          return std::make_unique<ActuatorDesignModel>(LoadDesignProblemFile(a.problem), a.problem);
        },
        static_cast<std::size_t>(a.jobs));
  };
}

int RunDesign(const DesignArgs& args, std::ostream& out, const DesignBatchRunner* runner, int ranks) {
  TuneAllocatorForManyRuns();
  const DesignProblemFile pf = LoadDesignProblemFile(args.problem);
  const std::string dir = args.out_dir.empty() ? "runs/design/" + pf.name : args.out_dir;
  const std::size_t jobs = args.jobs > 0 ? static_cast<std::size_t>(args.jobs)
                                         : std::max(1u, std::thread::hardware_concurrency());
  ActuatorDesignModel model(pf, args.problem);
  // Lock and stage the output first (a second run on DIR is refused before any work).
  AtomicDir outdir(dir, {});
  std::string norm = dir;
  while (norm.size() > 1 && norm.back() == '/') norm.pop_back();
  const std::string store_path = norm + ".designs.sqlite";
  DesignStore store(store_path, ProblemHash(pf, args.problem), args.restart);
  const DesignSettings settings = DesignSettings::From(pf);
  DesignEvaluator ev(&model, settings, &store, jobs);
  if (runner != nullptr) ev.set_batch_runner(*runner);
  if (ranks > 1)
    out << pf.name << ": " << ranks << " MPI ranks"
        << (settings.global == "sampled" ? " share the sampled designs" : " (only global: sampled uses them)")
        << "\n";
  const std::size_t stored = ev.Records().size();
  if (stored > 0) out << pf.name << ": resuming with " << stored << " designs from " << store_path << "\n";
  const std::size_t budget = 1 + settings.global_evaluations + settings.local_evaluations +
                             static_cast<std::size_t>(std::max(1, pf.pareto.energy_levels) *
                                                      pf.pareto.margin_levels *
                                                      pf.pareto.polish_evaluations);
  DesignProgressLine progress(budget, stored);
  std::string stage = "paper design";
  ev.set_progress([&](std::size_t n, std::size_t fs, const std::string& st) {
    progress.Update(n, fs, st, false);
  }, "search");
  const DesignResult r = SolveDesign(&ev);
  progress.Update(ev.Records().size(), ev.from_store(), "done", true);

  WriteDesignOutputs(outdir, model, ev, r, args.problem, store_path, jobs);
  outdir.Commit();

  std::ostringstream line;
  line.precision(6);
  line << pf.name << ": ";
  if (r.best != nullptr)
    line << "optimum objective " << ev.Objective(*r.best) << " (paper design "
         << (ev.Feasible(*r.paper) ? "" : "INFEASIBLE, ") << ev.Objective(*r.paper) << ")";
  else
    line << "NO FEASIBLE DESIGN";
  line << ", " << ev.Records().size() << " designs (" << ev.evaluated() << " evaluated now, "
       << ev.from_store() << " from the store), " << r.wall_time_s << " s -> " << dir << "/\n";
  out << line.str();
  return r.best != nullptr ? 0 : 2;
}

}  // namespace wedgeshift
