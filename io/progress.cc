#include "io/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

namespace wedgeshift {

std::string FormatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "-";
  char b[32];
  if (s < 120) std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 7200) std::snprintf(b, sizeof b, "%.1f min", s / 60);
  else std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

std::string FormatProgressLine(const ProgressOptions& o, long done, double elapsed_s,
                               const std::string& detail) {
  const long fresh = done - o.done_before;
  const double rate = elapsed_s > 0 && fresh > 0 ? fresh / elapsed_s : 0.0;
  char b[256];
  std::string line = o.label + ": ";
  if (o.total > 0) {
    std::snprintf(b, sizeof b, "%ld/%ld %s (%.1f %%), %.1f %s/s, ETA %s", done, o.total,
                  o.unit.c_str(), 100.0 * static_cast<double>(done) / static_cast<double>(o.total),
                  rate, o.unit.c_str(),
                  done >= o.total ? "0 s"
                  : rate > 0      ? FormatDuration((o.total - done) / rate).c_str()
                                  : "-");
  } else {
    std::snprintf(b, sizeof b, "%ld %s, %.1f %s/s, %s", done, o.unit.c_str(), rate,
                  o.unit.c_str(), FormatDuration(elapsed_s).c_str());
  }
  line += b;
  if (!detail.empty()) line += ", " + detail;
  return line;
}

bool StderrIsTerminal() { return ::isatty(2) != 0; }

Progress::Progress(std::ostream* out, ProgressOptions o)
    : out_(out), o_(std::move(o)), start_(std::chrono::steady_clock::now()), last_(start_) {}

Progress::~Progress() {
  if (out_ != nullptr && open_line_) *out_ << "\n" << std::flush;
}

void Progress::Update(long done, const std::string& detail) {
  if (out_ == nullptr) return;
  const double since =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count();
  if (since < (o_.tty ? o_.tty_interval_s : o_.plain_interval_s)) return;
  Print(done, detail, false);
}

void Progress::Finish(long done, const std::string& detail) {
  if (out_ == nullptr) return;
  Print(done, detail, true);
}

void Progress::Print(long done, const std::string& detail, bool final) {
  const auto now = std::chrono::steady_clock::now();
  last_ = now;
  const std::string line =
      FormatProgressLine(o_, done, std::chrono::duration<double>(now - start_).count(), detail);
  if (o_.tty) {
    *out_ << "\r\033[K" << line << (final ? "\n" : "") << std::flush;
    open_line_ = !final;
  } else {
    *out_ << line << "\n" << std::flush;
  }
}

JobObserver TerminalObserver(const std::string& label, const std::string& unit,
                             std::ostream* messages, double plain_interval_s) {
  auto bar = std::make_shared<std::unique_ptr<Progress>>();
  JobObserver ob;
  ob.progress = [bar, label, unit, plain_interval_s](const JobProgress& p) {
    if (!*bar) {
      ProgressOptions po;
      po.label = label;
      po.unit = unit;
      po.total = p.total;  // the budget: the ETA is an upper bound
      po.done_before = p.done_before;
      po.tty = StderrIsTerminal();
      po.plain_interval_s = plain_interval_s;
      *bar = std::make_unique<Progress>(&std::cerr, po);
    }
    if (p.final)
      (*bar)->Finish(p.done, p.detail);
    else
      (*bar)->Update(p.done, p.detail);
  };
  if (messages)
    ob.message = [messages](const std::string& line) { *messages << line << std::flush; };
  return ob;
}

}  // namespace wedgeshift
