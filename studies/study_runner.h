#pragma once
// `wedgeshift study`: prepare (load, check, open or resume the store), evaluate the pending
// points on threads (here) or MPI ranks (studies/mpi_runner.h), then export results.csv and
// the analysis (report.html, pareto.csv, sensitivity.csv).
#include <memory>
#include <string>
#include <vector>

#include "io/progress.h"

#include "studies/design.h"
#include "studies/evaluator.h"
#include "studies/study_spec.h"
#include "studies/study_store.h"

namespace wedgeshift {

struct StudyOptions {
  std::string study_file;
  std::string out_dir;
  int jobs = 1;
  bool restart = false;
  JobObserver observer;          // progress and summary lines (a terminal bar in the CLI)
  CalibrationBinder calibration;  // per-point calibration (optim/), when linked
  RunFolderHook run_folder;      // per-point run folders, on request
};

struct PreparedStudy {
  StudySpec spec;
  std::unique_ptr<StudyEvaluator> evaluator;
  StudyDesign design;
  std::string hash;
  std::unique_ptr<StudyStore> store;  // rank 0 / the threaded run only
  std::vector<long> pending;          // points not in the store, increasing
  long done_before = 0;
  // DIR/results.lock, held (flock) while this run owns the store: a second run on the same
  // folder is refused instead of evaluating the same points twice. Released by the kernel
  // when the process ends, however it ends.
  struct Lock {
    int fd = -1;
    Lock() = default;
    Lock(Lock&& o) noexcept : fd(o.fd) { o.fd = -1; }
    Lock& operator=(Lock&& o) noexcept;
    ~Lock();
  } lock;
};

// Takes DIR/results.lock (non-blocking); throws InputError naming the store when another
// study or study-report holds it.
PreparedStudy::Lock LockStudyFolder(const std::string& dir);

// Loads and checks everything. With `open_store`: opens DIR/results.sqlite, refuses a store
// of a different study (hash) unless restart, and lists the pending points.
PreparedStudy PrepareStudy(const StudyOptions& opt, bool open_store);

struct StudySummary {
  std::string name;  // the study's
  long total = 0, done_before = 0, evaluated = 0, failed = 0, infeasible = 0;
  double wall_s = 0;
};

// Counts failed / infeasible rows already in the store.
void CountStored(const StudyStore& store, long* failed, long* infeasible);

// The summary of a run about to start: the design's size and what the store holds already.
StudySummary StartSummary(const PreparedStudy& study);

// Writes a batch of results in one transaction and counts it into *s (evaluated, failed,
// infeasible) and *done (the threaded and the MPI runner).
void StoreBatch(PreparedStudy* study, const std::vector<EvalResult>& batch, StudySummary* s,
                long* done);

// Evaluates the pending points on opt.jobs threads; results are written to the store as they
// arrive (one transaction per batch).
StudySummary RunStudyThreads(PreparedStudy* study, const StudyOptions& opt);

// results.csv, then the analysis files and report.html; names them through opt.observer.
void FinishStudy(const PreparedStudy& study, const StudyOptions& opt, const StudySummary& s);

// The study job on threads (Ceres' Solve shape; `wedgeshift study` and the Python module call
// it; under mpirun the CLI calls RunStudyMpi instead): opens or resumes DIR/results.sqlite,
// evaluates the pending points on opt.jobs threads, exports results.csv and the analysis.
// Throws InputError for a bad study file or a folder another run holds.
StudySummary RunStudy(const StudyOptions& opt);

}  // namespace wedgeshift
