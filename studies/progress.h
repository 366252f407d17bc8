#pragma once
// A study's progress: points done against the study's total, through the job's observer
// (io/progress.h), with the failed / infeasible counts as its detail. Shared by the thread and
// the MPI runner.
#include <string>

#include "io/progress.h"
#include "studies/study_runner.h"

namespace wedgeshift {

std::string StudyProgressDetail(const StudySummary& s);  // "1 failed, 2 infeasible"
// Reports `done` of the study's points through opt.observer (no-op without one).
void ReportStudyProgress(const StudyOptions& opt, const StudySummary& s, long done, bool final);

}  // namespace wedgeshift
