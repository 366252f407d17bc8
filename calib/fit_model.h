#pragma once
// A fit problem prepared against the model: every log loaded through its mapping, resampled
// onto the model's sample times, its driving signals turned into profiles of its own copy of
// the base scenario, and the free parameters resolved to solver variables. PredictLog() runs
// one log's simulation at given parameter values; it shares nothing with other calls, so many
// run at once on many threads.
#include <string>
#include <vector>

#include "calib/fit_problem.h"
#include "calib/log_mapping.h"
#include "core/sim/scenario.h"
#include "core/sim/sim_result.h"

namespace wedgeshift {

// One solver variable: a free parameter, shared (log = -1) or one log's copy.
struct FitVariable {
  int param = 0;          // index into problem.parameters
  int log = -1;           // -1: shared by all logs
  std::string label;      // "bench.actuator.k_wp_N_per_m" or "offset.F_n_N@bench_a"
  double scale = 1.0;     // key units per solver unit
  double lower = 0.0, upper = 0.0, initial = 0.0;  // key units
};

// One residual block: one log × one fitted signal, the model sample rows it has data for.
struct FitBlock {
  int log = 0;
  int signal = 0;                 // index into problem.fit
  std::vector<int> rows;          // model sample index k (time k / sample_rate)
  std::vector<double> time;       // s, model time of each row
  std::vector<double> measured;   // log resampled onto those times (signal units)
  double weight = 1.0;            // 1/σ
  int offset_var = -1;            // variable of this block's sensor offset, or -1
};

// A driving signal's profile as fitted to its log (median filter, Douglas–Peucker knots,
// least-squares knot values) and the covariance of those values from the samples' scatter
// (PolylineValueCovariance; × π/2 after a median filter, the median's asymptotic efficiency
// loss). The fit propagates it into the parameters' σ (calib/fit.h).
struct DriveProfileFit {
  int drive = 0;                    // index into problem.drive
  std::vector<double> knot_value;   // SI, as set in the log's scenario
  std::vector<double> covariance;   // K × K row-major, SI²
};

// A changed knot value of one drive profile (for the sensitivity runs of the drive covariance).
struct DriveKnotChange {
  int drive = -1;                   // index into PreparedLog::drives; -1: none
  int knot = 0;
  double value = 0.0;               // SI
};

struct PreparedLog {
  std::string name;
  Scenario scenario;              // base + log's set + drive profiles; t_end, sample_rate set
  MappedLog log;
  int n_samples = 0;              // model sample rows 0..n_samples-1
  std::vector<int> model_vars;    // variables that change this log's simulation
  std::vector<int> drive_knots;   // knots of each drive profile (for the report)
  std::vector<DriveProfileFit> drives;  // one per problem.drive entry
};

// An order the model's own validity rules demand between two fitted variables (core's
// Validate(): μ_s ≥ μ_k, core/clutch/friction.cc, MODEL.md §3): value(lower) ≤ value(upper).
// While both are free, a step that breaks it is an invalid point (LogScenarioAt runs the
// scenario's CheckConfig); when one is held (the logs do not see it), it follows the free one
// where the rule needs it (TiedValues), so the held value never blocks the free one.
struct FitOrderRule {
  int lower = -1, upper = -1;   // variables
};

struct PreparedFit {
  FitProblem problem;
  std::vector<PreparedLog> logs;
  std::vector<FitBlock> blocks;
  std::vector<FitVariable> vars;
  std::vector<FitOrderRule> order_rules;
  std::vector<char> held;             // per variable: held at its value (set by SolveFit)
  std::vector<std::string> warnings;  // gaps, dead sensors, one line each
  std::size_t residual_count() const;
};

// x with the order rules applied to held variables (FitOrderRule): what the model is run at.
std::vector<double> TiedValues(const PreparedFit& fit, const std::vector<double>& x);

// The fit on the first `fraction` (0, 1] of each log's window [window0, end]: each log's run
// ends there (shorter runs), its residual blocks keep the rows up to it; blocks left without
// rows are dropped. The continuation stages of SolveFit (calib/fit.h).
PreparedFit WindowedFit(const PreparedFit& fit, double fraction);

// Throws InputError naming the problem file and key (or the log file, column and row).
PreparedFit PrepareFit(const FitProblem& problem);

// The model's fitted signals for log `log` at the variables `x` (key units, all variables):
// out[s][k] is signal problem.fit[s] at sample k (NaN where the run ended early). Returns
// false with *error set when a value is out of its range or the simulation fails. `change`
// moves one knot of one drive profile (the driving signal's uncertainty, calib/fit.h).
// `rtol` > 0 tightens the run's tolerances (rtol, and atol by the same factor; never looser
// than the problem's), for the exact Jacobian's support check (calib/exact_jacobian.h).
bool PredictLog(const PreparedFit& fit, int log, const std::vector<double>& x,
                std::vector<std::vector<double>>* out, std::string* error,
                const DriveKnotChange& change = DriveKnotChange{}, double rtol = 0.0);

// Tightens sc's solver tolerances to `rtol` (atol by the same factor); never loosens them.
void TightenTolerances(Scenario* sc, double rtol);

// The log's scenario with the model variables set to TiedValues(x) (key units) and `change`
// applied: what PredictLog simulates and the exact Jacobian differentiates. Throws InputError
// when a value is out of its range or the scenario breaks one of the model's validity rules
// (CheckConfig: μ_s ≥ μ_k, T_c_m < K_t I_max, …), so a fit never steps where `simulate`
// would refuse the fitted scenario.
Scenario LogScenarioAt(const PreparedFit& fit, int log, const std::vector<double>& x,
                       const DriveKnotChange& change = DriveKnotChange{});

// The trajectory row of each model sample k = 0 .. n_samples − 1: the first row at time
// k / sample_rate (within 1e-7 s; an event row at the same time comes after it), −1 where the
// run has none (it ended early). The one mapping of run rows onto residual rows, shared by the
// residuals (PredictLog) and the exact Jacobian (calib/exact_jacobian.h), so the Jacobian is the
// derivative of the residual the fit computes.
std::vector<int> SampleRows(const Trajectory& tr, double sample_rate, int n_samples);

}  // namespace wedgeshift
