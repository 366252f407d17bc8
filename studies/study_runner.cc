#include "studies/study_runner.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <set>
#include <sstream>

#include "core/common/error.h"
#include "core/common/batch_runner.h"
#include "studies/progress.h"
#include "studies/study_report.h"

namespace wedgeshift {

PreparedStudy::Lock& PreparedStudy::Lock::operator=(Lock&& o) noexcept {
  if (this != &o) {
    if (fd >= 0) ::close(fd);
    fd = o.fd;
    o.fd = -1;
  }
  return *this;
}

PreparedStudy::Lock::~Lock() {
  if (fd >= 0) ::close(fd);
}

PreparedStudy::Lock LockStudyFolder(const std::string& dir) {
  const std::string lock = (std::filesystem::path(dir) / "results.lock").string();
  PreparedStudy::Lock l;
  l.fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (l.fd < 0) throw InputError(lock + ": cannot create the lock file of the results store");
  if (::flock(l.fd, LOCK_EX | LOCK_NB) != 0)
    throw InputError((std::filesystem::path(dir) / "results.sqlite").string() +
                     ": another `wedgeshift study` run is using this folder; wait for it or "
                     "use another --out folder");
  return l;
}

PreparedStudy PrepareStudy(const StudyOptions& opt, bool open_store) {
  PreparedStudy p;
  p.spec = LoadStudyFile(opt.study_file);
  p.evaluator = std::make_unique<StudyEvaluator>(p.spec, open_store, opt.calibration, opt.run_folder);
  p.design = BuildDesign(p.spec);
  p.hash = HashText(p.spec.text + "\n---\n" + p.evaluator->CanonicalText());
  if (!open_store) return p;
  const std::string db = (std::filesystem::path(opt.out_dir) / "results.sqlite").string();
  std::error_code ec;
  std::filesystem::create_directories(opt.out_dir, ec);
  p.lock = LockStudyFolder(opt.out_dir);
  p.store = std::make_unique<StudyStore>(db);
  const std::vector<std::string> in = p.spec.InputColumns(), out = p.spec.OutputColumns();
  if (p.store->initialised()) {
    const std::string old = p.store->Meta("study_hash");
    if (old != p.hash && !opt.restart)
      throw InputError(db + ": holds results of a different study (hash " + old + "; " +
                       opt.study_file + " now gives " + p.hash +
                       "): rerun with --restart to discard them, or use another --out folder");
  }
  if (!p.store->initialised() || opt.restart)
    p.store->Initialise(p.hash, opt.study_file, p.spec.text, in, out, p.design.size());
  const std::vector<long> done = p.store->DonePoints();
  std::set<long> have(done.begin(), done.end());
  for (long i = 0; i < p.design.size(); ++i)
    if (!have.count(i)) p.pending.push_back(i);
  p.done_before = static_cast<long>(done.size());
  return p;
}

void CountStored(const StudyStore& store, long* failed, long* infeasible) {
  *failed = *infeasible = 0;
  for (const StoredRow& r : store.ReadAll()) {
    if (r.status == "failed") ++*failed;
    if (r.status == "infeasible") ++*infeasible;
  }
}

StudySummary StartSummary(const PreparedStudy& study) {
  StudySummary s;
  s.total = study.design.size();
  s.done_before = study.done_before;
  CountStored(*study.store, &s.failed, &s.infeasible);
  return s;
}

void StoreBatch(PreparedStudy* study, const std::vector<EvalResult>& batch, StudySummary* s,
                long* done) {
  std::vector<std::vector<double>> inputs;
  for (const EvalResult& r : batch) {
    inputs.push_back(study->design.values[r.point]);
    if (r.status == EvalStatus::kFailed) ++s->failed;
    if (r.status == EvalStatus::kInfeasible) ++s->infeasible;
  }
  study->store->Write(batch, inputs);
  *done += static_cast<long>(batch.size());
  s->evaluated += static_cast<long>(batch.size());
}

StudySummary RunStudyThreads(PreparedStudy* study, const StudyOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  StudySummary s = StartSummary(*study);
  ReportStudyProgress(opt, s, s.done_before, false);

  const std::vector<long>& pending = study->pending;
  const std::size_t jobs = static_cast<std::size_t>(std::max(1, opt.jobs));
  // The evaluations on the shared pool, the finished batches stored on this thread
  // (core/common/batch_runner.h); one EvalContext per worker.
  std::vector<std::unique_ptr<EvalContext>> contexts(jobs);
  long done = s.done_before;
  RunInBatches<EvalResult>(
      pending.size(), jobs,
      [&](std::size_t k, std::size_t worker, const std::function<void(EvalResult)>& emit) {
        if (!contexts[worker]) contexts[worker] = std::make_unique<EvalContext>(*study->evaluator);
        const long point = pending[k];
        try {
          emit(contexts[worker]->Evaluate(point, study->design.values[point]));
        } catch (const std::exception& e) {
          throw InputError(e.what());  // as the study reported a failed evaluation before
        }
      },
      [&](std::vector<EvalResult>& batch) {
        if (!batch.empty()) StoreBatch(study, batch, &s, &done);
        ReportStudyProgress(opt, s, done, false);
      });
  ReportStudyProgress(opt, s, done, true);
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

void FinishStudy(const PreparedStudy& study, const StudyOptions& opt, const StudySummary& s) {
  const std::filesystem::path dir(opt.out_dir);
  const std::vector<std::string> files =
      PublishStudyExports(study.spec, study.design, *study.store, opt.out_dir);
  if (opt.observer.message) {
    std::ostringstream line;
    line << "study " << study.spec.name << ": " << s.total << " points, " << s.evaluated
         << " evaluated now (" << s.done_before << " from before), " << s.failed << " failed, "
         << s.infeasible << " infeasible, " << FormatRounded(s.wall_s) << " s -> "
         << (dir / "results.sqlite").string();
    for (const std::string& f : files) line << ", " << f;
    line << "\n";
    opt.observer.message(line.str());
  }
}

StudySummary RunStudy(const StudyOptions& opt) {
  PreparedStudy p = PrepareStudy(opt, true);
  if (opt.observer.message)
    opt.observer.message("study " + p.spec.name + ": " + std::to_string(p.design.size()) +
                         " points, " + std::to_string(p.pending.size()) + " to evaluate on " +
                         std::to_string(opt.jobs) + " thread" + (opt.jobs > 1 ? "s" : "") + "\n");
  StudySummary s = RunStudyThreads(&p, opt);
  s.name = p.spec.name;
  FinishStudy(p, opt, s);
  return s;
}

}  // namespace wedgeshift
