#include "studies/progress.h"

namespace wedgeshift {

std::string StudyProgressDetail(const StudySummary& s) {
  return std::to_string(s.failed) + " failed, " + std::to_string(s.infeasible) + " infeasible";
}

void ReportStudyProgress(const StudyOptions& opt, const StudySummary& s, long done, bool final) {
  if (opt.observer.progress)
    opt.observer.progress({done, s.total, s.done_before, StudyProgressDetail(s), final});
}

}  // namespace wedgeshift
