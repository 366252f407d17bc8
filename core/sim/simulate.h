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
#include <memory>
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

// A run saved part-way: everything a run carries at the model's snapshot root
// (Model::IsSnapshotRoot; the powertrain: the shift command), just before its switch — the
// CVODE state and quadratures, the counters, where the sample loop stands, the model's modes
// and events (Model::SaveRunState), the metric accumulators (extremes, the shift window's
// rows) and, if the saving run kept them, the rows so far. Read only once saved: any number
// of runs, on any threads, may go on from one snapshot at once.
//
// A run from a snapshot is bit-identical to the full run of its scenario (rows, events,
// metrics; tests/optim/launch_snapshot_test.cc) when that scenario differs from the saved one
// only in what acts from the snapshot's switch on (for the powertrain: the shift's phases).
// That is the caller's rule to keep (optim/shift_problem.cc); Simulate checks what it can —
// the same model structure, columns, x(0), stops, sample grid, t_end, solver options and
// metric window — and throws std::invalid_argument where the scenario does not fit.
class RunSnapshot {
 public:
  struct Data;  // core/sim/simulate.cc
  explicit RunSnapshot(std::unique_ptr<Data> data);
  ~RunSnapshot();
  double time_s() const;              // the saved root's time
  double wall_time_s() const;         // what the saving run had spent to get there
  bool has_rows() const;              // the rows before time_s() are in it
  const Data& data() const { return *data_; }

 private:
  std::unique_ptr<Data> data_;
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
  // Not null: save the run at the model's snapshot root into *save_snapshot (RunSnapshot).
  // It stays null where there is nothing to save: no such root before t_end, a model or
  // actuator that saves no run state, or solver.restart_at_kinks = false (a switch there
  // would not restart CVODE, so its history would cross the snapshot).
  std::shared_ptr<const RunSnapshot>* save_snapshot = nullptr;
  // Not null: go on from this snapshot instead of simulating from t = 0 (RunSnapshot for the
  // scenarios that fit). With keep_rows or a sink the snapshot must have its rows.
  const RunSnapshot* resume = nullptr;
};

// Throws InputError for an inconsistent scenario (before any integration), e.g. a shift
// commanded at or after t_end_s, or more rows than max_stored_bytes; integration failures
// (CVODE, the step budget solver.max_steps, out of memory, a sink that throws) are reported
// in the outcome, with the solver counters up to the failure, not thrown.
SimulateOutcome Simulate(const Scenario& scenario, const SimulateOptions& options);
// All rows kept, no sink.
SimulateOutcome Simulate(const Scenario& scenario);

}  // namespace wedgeshift
