// Study throughput pieces (issue 9): one study evaluation of the shift-only 1->2 (variables set
// through ParameterRefs on the worker's scenario copy, simulation, outputs) against the
// store's cost per evaluation (one SQLite row in a WAL store, in batches of 1 and 16 rows per
// transaction). The issue asks the store to stay <= 5 % of a shift simulation.
#include <filesystem>
#include <string>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include "studies/design.h"
#include "studies/evaluator.h"
#include "studies/study_spec.h"
#include "studies/study_store.h"

namespace wedgeshift {
namespace {

const std::string kStudy = std::string(WEDGESHIFT_SOURCE_DIR) + "/data/studies/alpha_n_shift_only_1_2.yaml";

void BM_StudyEvaluateShift1to2(benchmark::State& state) {
  const StudySpec spec = LoadStudyFile(kStudy);
  const StudyEvaluator ev(spec, false);
  const StudyDesign design = BuildDesign(spec);
  EvalContext ctx(ev);
  long i = 0;
  for (auto _ : state) {
    EvalResult r = ctx.Evaluate(i, design.values[i % design.size()]);
    benchmark::DoNotOptimize(r.outputs.data());
    ++i;
  }
}
BENCHMARK(BM_StudyEvaluateShift1to2)->Unit(benchmark::kMillisecond);

void BM_StudyStoreWrite(benchmark::State& state) {
  const long batch = state.range(0);
  const StudySpec spec = LoadStudyFile(kStudy);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("wedgeshift_store_bench_" + std::to_string(::getpid()) + ".sqlite")).string();
  std::filesystem::remove(path);
  long point = 0;
  {
    StudyStore store(path);
    store.Initialise("bench", kStudy, spec.text, spec.InputColumns(), spec.OutputColumns(), 1 << 30);
    std::vector<EvalResult> rows(batch);
    std::vector<std::vector<double>> inputs(batch, std::vector<double>{10.0, 164.0});
    for (EvalResult& r : rows) {
      r.outputs.assign(spec.OutputColumns().size(), 0.123456789);
      r.wall_time_s = 0.01;
    }
    for (auto _ : state) {
      for (EvalResult& r : rows) r.point = point++;
      store.Write(rows, inputs);
    }
  }
  state.SetItemsProcessed(point);
  state.counters["us_per_row"] =
      benchmark::Counter(static_cast<double>(point), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
}
BENCHMARK(BM_StudyStoreWrite)->Arg(1)->Arg(16)->Unit(benchmark::kMicrosecond);

// Opening a results store of state.range(0) rows (a resumed study): the checks on opening
// (io/sqlite_store.h: PRAGMA quick_check, the kind's tables) and the meta read.
void BM_StudyStoreOpen(benchmark::State& state) {
  const long n = state.range(0);
  const StudySpec spec = LoadStudyFile(kStudy);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("wedgeshift_store_open_bench_" + std::to_string(::getpid()) + ".sqlite")).string();
  std::filesystem::remove(path);
  {
    StudyStore store(path);
    store.Initialise("bench", kStudy, spec.text, spec.InputColumns(), spec.OutputColumns(), n);
    std::vector<EvalResult> rows(n);
    std::vector<std::vector<double>> inputs(n, std::vector<double>{10.0, 164.0});
    for (long i = 0; i < n; ++i) {
      rows[i].point = i;
      rows[i].outputs.assign(spec.OutputColumns().size(), 0.123456789 * i);
    }
    store.Write(rows, inputs);
  }
  for (auto _ : state) {
    StudyStore store(path);
    benchmark::DoNotOptimize(store.initialised());
  }
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
}
BENCHMARK(BM_StudyStoreOpen)->Arg(1000)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wedgeshift
