#pragma once
// One self-contained HTML report over several run folders (`wedgeshift report`): the paper's
// Figs 11–13 as panels that overlay every run (motor current, θ_m, θ̇_wb, Ṡ_wb, F_n, clutch slip,
// output torque, plus pressure and any asked-for column), and a table of metrics. Inline SVG
// drawn here, and the same panels as interactive charts (dygraphs and io/report_charts.js,
// inlined: zoom and pan in time, values under the cursor, runs toggled, all panels zoomed
// together), shown when scripts run; nothing is loaded from elsewhere: the file opens offline.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "io/csv.h"

namespace wedgeshift {

// A run folder as written by `wedgeshift simulate` (io/run_output.h).
struct RunData {
  std::string dir;                   // as given, for messages
  std::string scenario;              // metrics.json "scenario"
  bool completed = false;            // metrics.json "completed"
  std::string error;                 // metrics.json "error" (empty when absent)
  std::size_t event_count = 0;       // length of metrics.json "events"
  CsvTable trajectory;               // trajectory.csv; has a time_s column
  // metrics.json flattened to dotted keys in file order ("clutch.CB26.friction_work_J"), numbers
  // only; "completed" is not repeated here.
  std::vector<std::pair<std::string, double>> metrics;

  const double* Metric(const std::string& key) const;  // nullptr when absent
};

struct ReportOptions {
  std::string title = "wedgeshift report";
  // Extra panels, one per name: the columns named exactly so, or ending in "_<name>"
  // (e.g. "clutch_torque_Nm" takes CB26_clutch_torque_Nm). A name no run has is an InputError.
  std::vector<std::string> extra_signals;
  // Each plotted series keeps at most this many points (min and max of each bucket, so peaks
  // survive). At least 4.
  std::size_t max_points = 2000;
};

// Reads DIR/trajectory.csv and DIR/metrics.json. Throws InputError naming the folder or file:
// missing folder, missing file, CSV errors (from ReadCsv), no time_s column, metrics.json that
// is not JSON, not an object, or whose "scenario" / "completed" are missing or of the wrong type.
RunData LoadRunFolder(const std::string& dir);

// The whole HTML document (well-formed: every element closed, void elements written "<x/>").
// Each plotted series is `<path class="series" data-run="<label>" data-signal="<column>"
// data-points="<n>" .../>`; the run label is the scenario name, with the folder appended when two
// runs share a scenario. Panels that no run has are left out. Throws InputError for an empty run
// list or an extra signal that no run has.
std::string RenderHtmlReport(const std::vector<RunData>& runs, const ReportOptions& options);

// The interactive charts' default view, the shift window: from the earliest shift command
// − 0.2 s to the latest lock + 0.5 s over the runs with a shift (metrics shift.command_time_s
// and shift.shift_time_s; a shift that did not lock ends at shift.window_end_s), clipped to the
// runs' time span. False (view the whole run) when no run has a shift.
bool ShiftWindow(const std::vector<RunData>& runs, double* t0, double* t1);

// Loads every folder, renders, writes `out_file` (InputError when it cannot be written).
// Returns the number of plotted panels.
std::size_t WriteHtmlReport(const std::vector<std::string>& run_dirs, const std::string& out_file,
                            const ReportOptions& options);

// Keeps at most max_points (>= 4) of the samples: all of them when there are few enough, else
// the first and last sample and, for each of (max_points - 2) / 2 buckets of the samples in
// between, the minimum and the maximum of y (one index when they coincide). Returns the kept
// indices, increasing.
std::vector<std::size_t> DownsampleMinMax(const std::vector<double>& y, std::size_t max_points);

}  // namespace wedgeshift
