#pragma once
// The Ceres fit of a prepared problem (calib/fit_model.h) and its uncertainty.
//
// Residuals: r = w (y_model + offset − y_log) per model sample, one Ceres residual block per
// log × fitted signal, robustified per sample by the problem's loss (its scale in units of σ,
// since r is already divided by σ; applied inside the block, as Ceres would apply it to the
// block's whole norm). Variables are the parameters divided by their scale (so the solver
// sees numbers of order 1), bounded. Jacobians (solver.jacobian): exact by default, one
// forward-sensitivity run per log (calib/exact_jacobian.h; dr/dz = w · dy/dp · scale), for
// every log the sensitivities cover; central differences of whole simulations for the others
// (or all with `jacobian: central`), all runs of one evaluation in parallel on std::threads
// (one-sided at a bound); sensor offsets enter linearly and get their exact derivative.
//
// Parameters the logs cannot see (issue 23): at the start point, a variable whose Jacobian
// column (weighted, scaled) is below solver.unseen_fraction (1e-6) of the largest column, and
// whose whole bound range would move the weighted residuals by less than one σ, is named ("no fitted signal depends on … in these logs: held at its initial value"), held
// constant, and reported with σ undefined (NaN); the same check at the solution names columns
// that vanished there. The identifiability and correlation warnings consider only the
// variables the data sees. Whether a column is small depends on the point (far from the truth
// a block in fast free travel can make the slip pass zero, and μ_s shows), so the check is
// repeated on the whole window at the end of every continuation stage, and what vanished is
// held from then on, back at its initial value. Held variables follow the model's order rules (μ_s ≥ μ_k,
// calib/fit_model.h: FitOrderRule), so fitted.yaml always simulates.
//
// Continuation over the data (solver.continuation: auto | on | off, windows
// solver.continuation_windows): a least-squares fit of a dynamic model from a rough start
// often ends in a wrong basin (the simulated response is out of phase with the log, and
// every local step makes it worse). Fitting the first 20 %, 40 %, 70 % of every log, each stage
// warm-started from the last, the final stage on everything, keeps the model close to the log
// while it is short. `auto` (default) runs it for a start whose single solve, with the full
// iteration budget, fails the basin test (s² > solver.basin_s2 with mean lag-1 residual
// autocorrelation > 0.5) and keeps the better end; `on` for every start. Multistart starts go
// through the same path (with `auto`, only when they are not screened: screening cuts a solve
// short on purpose). After each stage the whole window is checked again: what no signal
// depends on at the stage's end is held from then on.
//
// Status (FitResult::status): CONVERGENCE of Ceres is not a trustworthy fit; the verdict
// also asks whether a step was accepted, whether s² is near 1, whether a seen parameter
// sits at its bound. `wedgeshift fit` exits 0 only for CONVERGED.
//
// Uncertainty: ceres::Covariance with DENSE_SVD (a rank-deficient Jacobian gives the
// pseudo-inverse instead of failing), scaled by the residual variance s² = 2 cost / (m − n)
// (robust losses: s = 1.4826 MAD of the weighted residuals, so outliers do not inflate it);
// σ_j = scale_j √(C_jj s² + D_jj), 95 % interval value ± t(0.975, m − n) σ, where D is the
// share of the driving signals' noise (errors in variables): the drive profiles' knot values
// are estimates from noisy samples (covariance Σ_v, calib/fit_model.h), and D = G Σ_v Gᵀ with
// G = C J̃ᵀ J̃_v the solution's first-order response to them (central differences, 2 runs per
// knot with variance). Parameters the logs
// cannot identify are named in the warnings with their partner: a singular value of the
// scaled Jacobian below 1e-6 of the largest (the two variables that dominate its direction), or
// |correlation| above the problem's threshold (0.95; of C alone, i.e. what the fitted logs
// tell apart; `correlation` reports the total, drives included). Lag-1 residual autocorrelation is
// reported per block (white noise gives ≈ 0; a model error shows there first).
#include <functional>
#include <string>
#include <vector>

#include "calib/fit_model.h"

namespace wedgeshift {

struct FitParameterResult {
  std::string label;        // variable label (name, or name@log)
  std::string name;         // parameter name
  std::string log;          // "" when shared
  std::string unit;
  double initial = 0, value = 0, sigma = 0, lo95 = 0, hi95 = 0, lower = 0, upper = 0;
  double sigma_drive = 0;   // the driving signals' share of σ (σ² = σ_noise² + σ_drive²)
  bool at_bound = false;
  bool identifiable = true;
  bool held = false;        // no fitted signal depends on it: held, σ and interval undefined (NaN)
};

struct FitBlockResult {
  std::string log, signal;
  double sigma = 1.0;                // σ of the problem (signal units)
  std::vector<double> time, measured, initial, fitted;  // model times, signal units
  double rms = 0.0;                  // of measured − fitted, signal units
  double rho1 = 0.0;                 // lag-1 autocorrelation of the residuals
};

struct FitProgress {
  int start = 0;             // multistart: 0 the given initial values, −1 the polish of the best
  int starts = 1;
  int iteration = 0;
  double cost = 0.0;
  double step_norm = 0.0;
  long simulations = 0;
  double elapsed_s = 0.0;
  int stage = -1;            // continuation stage (−1: none; the last is the whole window)
};

// One stage of the continuation over the data (solver.continuation): the fit on the first
// `window_fraction` of every log's window, warm-started from the previous stage.
struct FitStageResult {
  int stage = 0;                  // 0, 1, …; the last is the whole window
  double window_fraction = 1.0;
  double cost_initial = 0.0, cost_final = 0.0;
  double residual_variance = 0.0; // s² of the stage (its own residuals)
  int iterations = 0;
  std::string status;             // Ceres' termination type
  std::vector<std::string> held;  // variables held in this stage (no signal in its window)
};

// One start of the multistart stage (solver.multistart), in key units.
struct FitStartResult {
  int index = 0;
  std::vector<double> start, end;   // per variable (order of `parameters`)
  double cost_initial = 0.0, cost_final = 0.0;
  int iterations = 0;
  std::string status;               // Ceres' termination type, or MODEL_FAILS
  double residual_variance = 0.0;   // s² at its end
  bool continued = false;           // ran through the continuation stages
  std::vector<FitStageResult> stages;  // the continuation's stages (empty: a single solve)
};

// The Jacobian source of one log (solver.jacobian and what the sensitivities cover).
struct FitLogJacobian {
  std::string log;
  std::string jacobian;   // "exact" | "central"
  std::string reason;     // why central ("" when exact)
};

struct FitResult {
  std::vector<FitParameterResult> parameters;
  std::vector<std::vector<double>> correlation;  // n × n, NaN where undefined
  std::vector<FitBlockResult> blocks;
  double cost_initial = 0.0, cost_final = 0.0;  // ½ Σ ρ(r²)
  double residual_variance = 0.0;                // s² (1 when the σ's are right)
  std::size_t residuals = 0;
  int dof = 0;
  int iterations = 0;
  std::string termination;     // Ceres' termination type
  std::string message;         // Ceres' message
  bool converged = false;      // Ceres' CONVERGENCE (says nothing about the basin: see status)
  // The fit's verdict (FitStatus): CONVERGED (trustworthy), NO_STEP_ACCEPTED, NO_CONVERGENCE,
  // WRONG_BASIN (s² ≫ 1 with autocorrelated residuals), S2_HIGH (white but s² ≫ 1: σ too
  // small), AT_BOUND (a seen parameter at its bound), FAILURE; status_message says it in words.
  std::string status;
  std::string status_message;
  bool trustworthy = false;    // status == CONVERGED
  std::vector<std::string> held;        // labels held because no fitted signal depends on them
  std::vector<FitStageResult> stages;   // the best start's continuation stages (may be empty)
  bool covariance_ok = false;
  std::vector<double> singular_values;  // of the scaled, weighted Jacobian
  std::vector<std::string> warnings;    // problem's + identifiability + autocorrelation
  long simulations = 0;
  long jacobian_evaluations = 0;
  long sensitivity_runs = 0;             // forward-sensitivity runs (exact Jacobians)
  double jacobian_rtol = 0.0;            // their rtol
  std::vector<FitLogJacobian> jacobians; // per log
  double wall_time_s = 0.0;
  std::vector<FitStartResult> starts;   // every start (one when solver.multistart is 1)
  int best_start = 0;
  bool polished = false;                // the best start was polished with max_iterations
  int starts_at_best = 1;               // starts whose final cost is within 1 % of the best
};

using FitProgressCallback = std::function<void(const FitProgress&)>;

// The fit of a prepared problem (the solver stage of RunFit, calib/fit_job.h, which most
// callers want: it also prepares the problem and writes the outputs). Throws SimulationError
// when the model cannot be run at the initial values.
FitResult SolveFit(const PreparedFit& fit, const FitProgressCallback& progress = nullptr);

// The fit's weighted, robustified residuals (as Ceres sees them) at x (key units, all
// variables) and their Jacobian with respect to the solver variables z = x / scale, dense
// row-major, from Jacobian source `jacobian` ("exact" where the sensitivities cover the log,
// or "central"), through the same cost functions and cache SolveFit uses. For checks and tests;
// `check_support` false skips the support check's second stage (the zero-column test, see
// calib/exact_jacobian.h), to look at the raw sensitivities where they fail it.
struct ResidualJacobian {
  int rows = 0, cols = 0;
  std::vector<double> residuals;   // rows
  std::vector<double> J;           // rows × cols, row-major
  std::vector<FitLogJacobian> sources;
  long simulations = 0, sensitivity_runs = 0;
};
ResidualJacobian EvaluateResidualJacobian(const PreparedFit& fit, const std::vector<double>& x,
                                          const std::string& jacobian, int threads = 2,
                                          bool check_support = true);

// Student-t quantile t(0.975, dof) (Cornish–Fisher expansion; 1.96 for large dof).
double StudentT975(int dof);

}  // namespace wedgeshift
