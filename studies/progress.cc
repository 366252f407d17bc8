#include "studies/progress.h"

namespace wedgeshift {

ProgressOptions StudyProgressOptions(const StudyOptions& opt, const StudySummary& s) {
  ProgressOptions o;
  o.label = "study";
  o.unit = "points";
  o.total = s.total;
  o.done_before = s.done_before;
  o.tty = opt.tty;
  o.plain_interval_s = opt.progress_interval_s;
  return o;
}

std::string StudyProgressDetail(const StudySummary& s) {
  return std::to_string(s.failed) + " failed, " + std::to_string(s.infeasible) + " infeasible";
}

}  // namespace wedgeshift
