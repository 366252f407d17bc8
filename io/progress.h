#pragma once
// Progress of a long command (paper, optimise, fit, study, design): done/total, rate and ETA.
// On a terminal one line refreshed in place (at most every `tty_interval_s`); otherwise a
// plain line every `plain_interval_s` and at the end, so a log file or CI output stays
// readable. One Progress per job, updated from one thread.
//
//   ProgressOptions o;  o.label = "design"; o.unit = "points"; o.total = n; o.tty = StderrIsTerminal();
//   Progress p(&std::cerr, o);
//   for (...) p.Update(done, "3 failed");
//   p.Finish(done);
#include <chrono>
#include <functional>
#include <ostream>
#include <string>

namespace wedgeshift {

struct ProgressOptions {
  std::string label = "progress";  // the line's first word: "study", "optimise", ...
  std::string unit = "items";      // what is counted: "points", "evaluations", ...
  long total = 0;                  // <= 0: not known (no percentage, no ETA)
  long done_before = 0;            // done by an earlier session: counted, not in the rate
  bool tty = false;                // refresh one line in place (see StderrIsTerminal)
  double plain_interval_s = 5.0;   // not a terminal: one line at most this often
  double tty_interval_s = 0.1;     // terminal: redraw at most this often
};

// "12 s", "3.4 min", "2.1 h"; "-" for a negative or non-finite time.
std::string FormatDuration(double s);

// One progress line without the terminal codes, e.g.
// "study: 50/100 points (50.0 %), 3.2 points/s, ETA 16 s, 1 failed" (detail appended after a
// comma; without a total: "fit: 7 iterations, 2.0 iterations/s, cost 3.1"). The rate counts
// the done − done_before items of this session over `elapsed_s`.
std::string FormatProgressLine(const ProgressOptions& o, long done, double elapsed_s,
                               const std::string& detail = "");

// True when stderr (where progress goes) is a terminal.
bool StderrIsTerminal();

class Progress {
 public:
  // `out` == nullptr: silent.
  Progress(std::ostream* out, ProgressOptions o);
  ~Progress();  // ends a refreshed line that Finish() did not end
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Prints when the interval since the last line has passed (the first plain line after one
  // interval, so short jobs stay quiet on a log).
  void Update(long done, const std::string& detail = "");
  // Always prints the final line (and the newline that ends a refreshed one).
  void Finish(long done, const std::string& detail = "");

 private:
  void Print(long done, const std::string& detail, bool final);

  std::ostream* out_;
  ProgressOptions o_;
  std::chrono::steady_clock::time_point start_, last_;
  bool open_line_ = false;  // a refreshed line without its newline yet
};

// One progress report of a library job.
struct JobProgress {
  long done = 0;         // work done so far (evaluations, designs, points)
  long total = 0;        // the budget; <= 0: not known
  long done_before = 0;  // of `done`, taken from an earlier run's store (not in the rate)
  std::string detail;    // one-line detail ("start 1, iteration 4, objective ...")
  bool final = false;    // the job's last report
};

// What a library job (RunShiftOptimisation, RunDesign, ...) tells its caller while it runs:
// no ostream in a job's signature, so the CLI draws a bar, Python stays quiet, a test records
// the calls. Either member may be empty.
struct JobObserver {
  std::function<void(const JobProgress&)> progress;
  // A line the job has to say (resumed from a cache, one problem of a batch finished).
  std::function<void(const std::string& line)> message;
};

// The command line's observer: a Progress on stderr (a refreshed line on a terminal, else a
// plain line every `plain_interval_s`) labelled `label`, counting `unit`, created on the first
// report once the budget is known; the messages go to `messages`.
JobObserver TerminalObserver(const std::string& label, const std::string& unit,
                             std::ostream* messages, double plain_interval_s = 2.0);

}  // namespace wedgeshift
