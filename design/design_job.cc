#include "design/design_job.h"


#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "design/design_output.h"
#include "io/atomic_dir.h"
#include "io/input_file.h"
#include "io/progress.h"
#include "core/common/error.h"
#include "core/common/parallel_for.h"
#include "design/design_engine.h"
#include "design/design_model.h"
#include "design/design_store.h"
#include "optim/shift_problem.h"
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

}  // namespace

bool DesignOptions::Validate(std::string* error) const {
  const auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (problem.empty()) return fail("problem: no design problem file given");
  if (jobs < 0 || jobs > 1024) return fail("jobs " + std::to_string(jobs) + ": allowed 0 (every core) to 1024");
  if (ranks < 1) return fail("ranks " + std::to_string(ranks) + ": allowed 1 or more");
  return true;
}

std::string DesignSummary::BriefReport() const {
  std::ostringstream line;
  line.precision(6);
  line << name << ": ";
  if (feasible)
    line << "optimum objective " << objective << " (paper design "
         << (paper_feasible ? "" : "INFEASIBLE, ") << paper_objective << ")";
  else
    line << "NO FEASIBLE DESIGN";
  line << ", " << designs << " designs (" << evaluated << " evaluated now, " << from_store
       << " from the store), " << wall_time_s << " s -> " << dir << "/\n";
  return line.str();
}

DesignSummary RunDesign(const DesignOptions& args, const JobObserver& observer) {
  {
    std::string why;
    if (!args.Validate(&why)) throw InputError("design: " + why);
  }
  const DesignBatchRunner* runner = args.runner;
  const int ranks = args.ranks;
  const auto say = [&](const std::string& line) {
    if (observer.message) observer.message(line);
  };
  TuneAllocatorForManyRuns();
  const DesignProblemFile pf = LoadDesignProblemFile(args.problem);
  const std::string dir = args.out_dir.empty() ? "runs/design/" + pf.name : args.out_dir;
  const std::size_t jobs = ThreadCount(args.jobs);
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
    say(pf.name + ": " + std::to_string(ranks) + " MPI ranks" +
        (settings.global == "sampled" ? " share the sampled designs"
                                      : " (only global: sampled uses them)") +
        "\n");
  const std::size_t stored = ev.Records().size();
  if (stored > 0)
    say(pf.name + ": resuming with " + std::to_string(stored) + " designs from " + store_path +
        "\n");
  const std::size_t budget = 1 + settings.global_evaluations + settings.local_evaluations +
                             static_cast<std::size_t>(std::max(1, pf.pareto.energy_levels) *
                                                      pf.pareto.margin_levels *
                                                      pf.pareto.polish_evaluations);
  // Designs against the search's budget (an upper bound), the stage and the stored count.
  const auto report = [&](std::size_t n, std::size_t fs, const std::string& st, bool final) {
    if (observer.progress)
      observer.progress({static_cast<long>(n), static_cast<long>(budget),
                         static_cast<long>(stored), st + ", " + std::to_string(fs) + " from the store",
                         final});
  };
  report(stored, ev.from_store(), "paper design", false);
  ev.set_progress([&](std::size_t n, std::size_t fs, const std::string& st) { report(n, fs, st, false); },
                  "search");
  const DesignResult r = SolveDesign(&ev);
  report(ev.Records().size(), ev.from_store(), "done", true);

  WriteDesignOutputs(outdir, model, ev, r, args.problem, store_path, jobs);
  outdir.Commit();

  DesignSummary summary;
  summary.name = pf.name;
  summary.dir = dir;
  summary.feasible = r.best != nullptr;
  if (r.best != nullptr) summary.objective = ev.Objective(*r.best);
  if (r.paper != nullptr) {
    summary.paper_feasible = ev.Feasible(*r.paper);
    summary.paper_objective = ev.Objective(*r.paper);
  }
  summary.designs = ev.Records().size();
  summary.evaluated = ev.evaluated();
  summary.from_store = ev.from_store();
  summary.wall_time_s = r.wall_time_s;
  return summary;
}

}  // namespace wedgeshift
