#include "studies/progress.h"

#include <cstdio>
#include <string>

namespace wedgeshift {

StudyProgress::StudyProgress(std::ostream* out, bool tty, long total, long done_before, double plain_interval_s)
    : out_(out), tty_(tty), total_(total), done_before_(done_before), interval_(plain_interval_s),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void StudyProgress::Update(long done, long failed, long infeasible, bool final) {
  if (out_ == nullptr) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (!final && since < (tty_ ? 0.1 : interval_)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const long fresh = done - done_before_;
  const double rate = elapsed > 0 ? fresh / elapsed : 0.0;
  char eta[32] = "-";
  if (rate > 0 && done < total_) {
    const double s = (total_ - done) / rate;
    if (s < 120) std::snprintf(eta, sizeof eta, "%.0f s", s);
    else if (s < 7200) std::snprintf(eta, sizeof eta, "%.1f min", s / 60);
    else std::snprintf(eta, sizeof eta, "%.1f h", s / 3600);
  }
  char line[200];
  std::snprintf(line, sizeof line, "study: %ld/%ld points (%.1f %%), %.1f points/s, ETA %s, %ld failed, %ld infeasible",
                done, total_, total_ > 0 ? 100.0 * done / total_ : 100.0, rate, eta, failed, infeasible);
  if (tty_) {
    *out_ << "\r\033[K" << line << (final ? "\n" : "") << std::flush;
  } else {
    *out_ << line << "\n" << std::flush;
  }
  printed_ = true;
}

}  // namespace wedgeshift
