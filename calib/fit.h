#pragma once
// The Ceres fit of a prepared problem (calib/fit_model.h) and its uncertainty.
//
// Residuals: r = w (y_model + offset − y_log) per model sample, one Ceres residual block per
// log × fitted signal, robustified per sample by the problem's loss (its scale in units of σ,
// since r is already divided by σ; applied inside the block, as Ceres would apply it to the
// block's whole norm). Variables are the parameters divided by their scale (so the solver
// sees numbers of order 1), bounded. Jacobians: central differences of whole simulations, all
// perturbed runs of one evaluation in parallel on std::threads (one-sided at a bound); sensor
// offsets enter linearly and get their exact derivative.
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
};

struct FitBlockResult {
  std::string log, signal;
  double sigma = 1.0;                // σ of the problem (signal units)
  std::vector<double> time, measured, initial, fitted;  // model times, signal units
  double rms = 0.0;                  // of measured − fitted, signal units
  double rho1 = 0.0;                 // lag-1 autocorrelation of the residuals
};

struct FitProgress {
  int iteration = 0;
  double cost = 0.0;
  double step_norm = 0.0;
  long simulations = 0;
  double elapsed_s = 0.0;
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
  bool converged = false;
  bool covariance_ok = false;
  std::vector<double> singular_values;  // of the scaled, weighted Jacobian
  std::vector<std::string> warnings;    // problem's + identifiability + autocorrelation
  long simulations = 0;
  long jacobian_evaluations = 0;
  double wall_time_s = 0.0;
};

using FitProgressCallback = std::function<void(const FitProgress&)>;

// Throws SimulationError when the model cannot be run at the initial values.
FitResult RunFit(const PreparedFit& fit, const FitProgressCallback& progress = nullptr);

// Student-t quantile t(0.975, dof) (Cornish–Fisher expansion; 1.96 for large dof).
double StudentT975(int dof);

}  // namespace wedgeshift
