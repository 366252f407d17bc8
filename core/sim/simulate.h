#pragma once
// Run a scenario: assemble the model its `kind` names, integrate it with CVODE, sample the
// signals and compute the metrics. A failure inside the run keeps what was computed:
// the partial trajectory and the metrics so far come back with `error` set.
//
// Where the rows go (SimulateOptions): kept in memory (result.trajectory.rows, the default),
// handed to a RowSink as they are produced (the CLI streams them into trajectory.csv), or
// both, or neither (an optimiser that wants only the metrics). The metrics do not depend on
// that choice: they are accumulated row by row (max / min / final of every signal) and the
// shift metrics are computed from the rows of the shift window only, from the last sample
// before the command to command + time_limit_s + ShiftMetricInputs::after_lock (or the end of
// the run, if earlier), which is all a shift that completes within its limit can use.
#include <cstddef>
#include <string>
#include <vector>

#include "core/sim/scenario.h"
#include "core/sim/sim_result.h"

namespace wedgeshift {

struct SimulateOutcome {
  SimResult result;
  std::string error;  // empty on success
  bool ok() const { return error.empty(); }
};

// Receives the trajectory while the run produces it (e.g. a CSV writer).
class RowSink {
 public:
  virtual ~RowSink() = default;
  // Once, before the first row: the unit-suffixed column names, time_s first.
  virtual void Begin(const std::vector<std::string>& columns) = 0;
  // Every row in time order (a row at an event repeats the time: the state after the
  // switch). May throw (e.g. a full disk): the run stops there and the outcome reports the
  // error with the counters and metrics so far.
  virtual void Row(const std::vector<double>& row) = 0;
};

struct SimulateOptions {
  // Store every row in result.trajectory.rows. Off: the trajectory comes back with its
  // columns and no rows; the metrics are the same.
  bool keep_rows = true;
  // Also hand every row to this sink as it comes (not owned; nullptr: none).
  RowSink* sink = nullptr;
  // Memory the run may hold for rows (the kept rows plus the shift window), estimated up
  // front as rows × (8 bytes × columns + 40 bytes per row). A scenario that needs more is
  // refused with an InputError naming t_end_s and sample_rate_Hz (and time_limit_s).
  std::size_t max_stored_bytes = std::size_t(2) << 30;  // 2 GiB
};

// Throws InputError for an inconsistent scenario (before any integration), e.g. a shift
// commanded at or after t_end_s, or more rows than max_stored_bytes; integration failures
// (CVODE, the step budget solver.max_steps, out of memory, a sink that throws) are reported
// in the outcome, with the solver counters up to the failure, not thrown.
SimulateOutcome Simulate(const Scenario& scenario, const SimulateOptions& options);
// All rows kept, no sink.
SimulateOutcome Simulate(const Scenario& scenario);

}  // namespace wedgeshift
