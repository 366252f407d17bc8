#include <unistd.h>

#include <chrono>
#include <iomanip>
#include <iostream>

#include "app/cli/commands.h"
#include "io/run_output.h"
#include "io/overrides.h"
#include "io/scenario_file.h"
#include "io/yaml_archive.h"
#include "core/common/parameter_path.h"
#include "core/sim/scenario.h"
#include "core/sim/simulate.h"
#include "core/common/error.h"

namespace wedgeshift {

namespace {

// Forwards the rows to the run folder and, for runs longer than a few seconds of wall time,
// shows how far the run is: a refreshing line on a terminal, a plain line every 10 s else.
//
// Before the first row it estimates trajectory.csv and refuses a run above the limit
// (issue 21 §3): the columns are known only to the model, so the check sits here; refused()
// then holds the message and the run folder is not published.
class ProgressSink : public RowSink {
 public:
  // About 12 bytes a value in trajectory.csv (a sign, up to 9 digits, a separator).
  static constexpr double kBytesPerValue = 12.0;

  ProgressSink(RowSink* next, const Scenario& sc, double max_output_GB)
      : next_(next), t_end_(sc.t_end), rate_(sc.sample_rate), max_bytes_(max_output_GB * 1e9),
        tty_(::isatty(2) != 0) {}
  ~ProgressSink() override {
    if (shown_ && tty_) std::cerr << "\n";
  }
  void Begin(const std::vector<std::string>& columns) override {
    const double rows = t_end_ * rate_ + 1.0;
    const double bytes = rows * static_cast<double>(columns.size()) * kBytesPerValue;
    if (bytes > max_bytes_) {
      refused_ = "t_end_s = " + FormatNumber(t_end_) + " s at sample_rate_Hz = " +
                 FormatNumber(rate_) + " is " + FormatRounded(rows) + " rows of " +
                 std::to_string(columns.size()) + " columns, about " + FormatRounded(bytes / 1e9) +
                 " GB of trajectory.csv, above the limit of " + FormatRounded(max_bytes_ / 1e9) +
                 " GB; lower t_end_s or sample_rate_Hz, or raise --max-output-GB";
      throw InputError(refused_);
    }
    next_->Begin(columns);
  }
  const std::string& refused() const { return refused_; }
  void Row(const std::vector<double>& row) override {
    next_->Row(row);
    if ((++rows_ & 255) != 0) return;  // the clock every 256 rows
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::seconds(shown_ ? (tty_ ? 1 : 10) : 3)) return;
    last_ = now;
    shown_ = true;
    std::cerr << (tty_ ? "\r" : "") << "simulate: t = " << std::setprecision(4) << row[0]
              << " of " << t_end_ << " s (" << std::setprecision(3) << 100.0 * row[0] / t_end_
              << " %), " << rows_ << " rows" << (tty_ ? "   " : "\n") << std::flush;
  }

 private:
  RowSink* next_;
  double t_end_, rate_, max_bytes_;
  bool tty_;
  std::string refused_;
  bool shown_ = false;
  std::size_t rows_ = 0;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

int RunSimulate(const SimulateArgs& args, std::ostream& out) {
  Scenario sc;
  LoadScenarioFile(args.scenario, &sc, Overrides::Parse(args.sets));
  const std::string dir = args.out_dir.empty() ? "runs/" + sc.name : args.out_dir;
  // Locks the folder before the run: a second writer is refused at once, not after the run.
  RunFolderWriter writer(dir);
  ProgressSink progress(&writer, sc, args.max_output_GB);
  SimulateOptions options;
  options.keep_rows = false;  // streamed to trajectory.csv: memory does not grow with t_end_s
  options.sink = &progress;
  SimulateOutcome r;
  try {
    r = Simulate(sc, options);
  } catch (const InputError& e) {
    throw InputError(args.scenario + ": " + e.what());
  }
  if (!progress.refused().empty())  // nothing written: the folder stays as it was
    throw InputError(args.scenario + ": " + progress.refused());
  // Published whether or not the run finished: a partial trajectory is kept, not lost.
  try {
    writer.Finish(sc, r);
  } catch (const InputError& e) {
    if (r.ok()) throw;
    // e.g. a full disk stopped the run and now the folder: say both, keep the old folder.
    throw SimulationError(r.error + "; the run folder was not replaced (" + e.what() + ")");
  }
  const SolverStats& s = r.result.stats;
  out << sc.name << ": " << (r.ok() ? "done" : "FAILED") << ", " << writer.rows()
      << " samples, " << s.steps << " steps, " << s.rhs_evals << " RHS, " << s.jac_evals
      << " Jacobians, " << s.events << " events, " << std::setprecision(3)
      << r.result.wall_time_s * 1e3 << " ms -> " << dir << "/\n";
  if (!r.ok()) throw SimulationError(r.error + " (partial results in " + dir + "/)");
  return 0;
}

int RunParams(const std::string& scenario_file, std::ostream& out) {
  Scenario sc;
  LoadScenarioFile(scenario_file, &sc);
  // Every real parameter (profile knots and named phases included), then the integer counts.
  std::vector<std::pair<std::string, int>> counts;
  for (const std::string& path : ListAllParameters(&sc, &counts)) {
    const ParameterRef p = ResolveParameter(&sc, path);
    out << path << " = " << std::setprecision(10) << p.GetInKeyUnits() << "\n";
  }
  for (const auto& [path, value] : counts) out << path << " = " << value << "  (integer)\n";
  return 0;
}

}  // namespace wedgeshift
