// Issue 22: the calibration benchmark (data/optim/benchmark/references.csv): each problem with
// its solver section reset to the defaults (what a user gets with no `solver:` section: auto),
// 2 threads, one run; counters: the objective reached, the reference's, their ratio (1 = the
// reference; the target is <= 1.005), the 3000-evaluation differential evolution's objective
// and the ratio to it (target <= 1), evaluations, process CPU time, feasibility.
// Run: build/tests/wedgeshift_bench --benchmark_filter=BM_OptimiseBenchmark
// The references are measured by docs/scripts/optim_references.sh (how and with which budget:
// there and in optim/README.md); rerun it when the model's metrics change.
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>
#include <utility>
#include <string>
#include <vector>

#include "optim/shift_problem.h"
#include "optim/solver.h"

namespace wedgeshift {
namespace {

const std::string kSource = WEDGESHIFT_SOURCE_DIR;

struct Reference {
  std::string file;        // relative to the source tree
  double reference = 0.0;  // best feasible objective of the long global run
  double de_3000 = 0.0;    // SciPy differential evolution, 3000 evaluations (0: not measured)
};

// references.csv (the benchmark) and heldout_references.csv (all-shifts problems the defaults
// were not tuned on, issue 22 session 9): problem,reference_objective,de_3000_objective,...
// (further columns say how; de_3000 nan: not measured).
std::vector<Reference> References(const std::string& csv) {
  std::ifstream in(kSource + "/data/optim/benchmark/" + csv);
  std::vector<Reference> out;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Reference r;
    std::string ref, de;
    std::getline(s, r.file, ',');
    std::getline(s, ref, ',');
    std::getline(s, de, ',');
    r.reference = std::stod(ref);
    r.de_3000 = de.empty() ? 0.0 : std::stod(de);
    out.push_back(r);
  }
  return out;
}

void BM_OptimiseBenchmark(benchmark::State& state, const Reference& ref) {
  TuneAllocatorForManyRuns();
  const std::string path = kSource + "/" + ref.file;
  ProblemFile pf = LoadProblemFile(path);
  pf.solver = SolverSection{};  // no `solver:` section
  OptimResult r;
  for (auto _ : state) {
    ShiftProblem p(pf, path, 2);
    OptimOptions o;  // the defaults: solver auto
    r = Optimise(&p, o);
  }
  state.counters["objective"] = r.value.f;
  state.counters["reference"] = ref.reference;
  state.counters["ratio"] = r.value.f / ref.reference;
  if (ref.de_3000 > 0) state.counters["ratio_to_de3000"] = r.value.f / ref.de_3000;
  state.counters["objective_before"] = r.value0.f;
  state.counters["feasible"] = r.feasible ? 1 : 0;
  state.counters["evaluations"] = static_cast<double>(r.evaluations);
  state.counters["exact_gradients"] = static_cast<double>(r.exact_gradients);
  state.counters["cpu_s"] = r.cpu_time_s;
}

const bool kRegistered = [] {
  for (const auto& [csv, prefix] : {std::pair<std::string, std::string>{"references.csv", "BM_OptimiseBenchmark/"},
                                     {"heldout_references.csv", "BM_OptimiseHeldOut/"}})
    for (const Reference& r : References(csv)) {
      std::string name = r.file.substr(r.file.rfind('/') + 1);
      name = name.substr(0, name.rfind('.'));
      benchmark::RegisterBenchmark((prefix + name).c_str(), BM_OptimiseBenchmark, r)
          ->Unit(benchmark::kSecond)
          ->Iterations(1)
          ->UseRealTime();
    }
  return true;
}();

}  // namespace
}  // namespace wedgeshift
