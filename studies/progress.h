#pragma once
// A study's progress line: the common Progress (io/progress.h) counting points, with the
// failed / infeasible counts as its detail. Shared by the thread and the MPI runner.
#include <string>

#include "io/progress.h"
#include "studies/study_runner.h"

namespace wedgeshift {

ProgressOptions StudyProgressOptions(const StudyOptions& opt, const StudySummary& s);
std::string StudyProgressDetail(const StudySummary& s);  // "1 failed, 2 infeasible"

}  // namespace wedgeshift
