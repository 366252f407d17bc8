#pragma once
// Progress of a long study: done/total, rate, ETA and failures. On a terminal one line
// refreshed in place (at most 10 times a second); otherwise a plain line every
// `plain_interval_s` and at the end.
#include <chrono>
#include <ostream>

namespace wedgeshift {

class StudyProgress {
 public:
  StudyProgress(std::ostream* out, bool tty, long total, long done_before, double plain_interval_s = 5.0);
  // `done` counts every stored point (including earlier sessions').
  void Update(long done, long failed, long infeasible, bool final = false);

 private:
  std::ostream* out_;
  bool tty_;
  long total_, done_before_;
  double interval_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

}  // namespace wedgeshift
