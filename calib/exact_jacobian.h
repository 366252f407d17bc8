#pragma once
// Exact Jacobians of a log's fitted signals (issue 7's sensitivities used by issue 8's fits):
// one CVODES forward-sensitivity run (core/sim/gradient.h, keep_signal_gradients) gives
// d y_s(t_k) / d p_j for every fitted signal s, every model sample k and every model variable
// j of the log, instead of 2 plain runs per variable of central differences.
//
// The residual is r_k = w (y_s(t_k) + offset − m_k) (calib/fit.h), with y_s(t_k) the model's
// sample row k (SampleRows, calib/fit_model.h) and m_k the log resampled onto t_k — m does not
// depend on the parameters, so dr_k/dz_j = w · dy_s(t_k)/dp_j · scale_j: ComputeGradient gives
// dy/dp per KEY unit of p (d/d alpha_deg is per degree), the solver's variable is
// z_j = p_j / scale_j (key units per solver unit), hence the chain-rule factor scale_j (applied
// by the fit's cache, calib/fit.cc). The same SampleRows picks the rows of the sensitivity run
// that the residual run's rows are, so the Jacobian belongs to the residual the fit computes.
// Sensor offsets keep their analytic derivative, the drive profiles' knot covariance its
// central differences (calib/fit.cc).
//
// Tolerance: the sensitivity run uses its own rtol (solver.jacobian_rtol, default 1e-9; atol
// scaled by the same factor); the residual run keeps the problem's rtol. docs/gradients.md
// shows the exact gradient at the shipped rtol 1e-7 off by up to 7.7e-4 relative on the bench
// (median 1e-6) and ≤ 1e-4 against FD at rtol ≤ 1e-9; calib/README.md has what it costs.
#include <string>
#include <vector>

#include "calib/fit_model.h"
#include "core/sim/sensitivity_integrator.h"

namespace wedgeshift {

// Whether the sensitivities cover log `log`: its scenario's model kind and every one of its
// model variables. Two checks, so that it follows core (a model kind or a parameter that core
// learns to differentiate is picked up here without a change):
//  1. ComputeGradient on a two-sample run of the log's scenario accepts the kind and every
//     parameter (a few ms; *reason: its one-line error otherwise);
//  2. at `x` (key units, all variables), one sensitivity run and one forward difference per
//     model variable (p plain runs, on `threads`): a parameter that ComputeGradient accepts
//     but that does not reach the model's AutoDiff evaluation (read as a plain double, e.g. a
//     table entry or a precomputed inertia) has an exact column of zeros. A column counts as
//     not reached when ‖J_exact‖ < 1e-3 ‖J_FD‖ while ‖J_FD‖ > 1e-3 of the log's largest FD
//     column (FD noise on a column the log does not see stays below that); and a column whose
//     ‖J_exact − J_FD‖ exceeds 25 % of ‖J_FD‖ counts as wrong (the reference runs at the
//     sensitivity run's rtol; on the bench the columns agree to ≤ 2 %, the rest being FD's own
//     error at samples next to events, calib/README.md). Only these gross failures are tested.
//     *reason names the parameters.
bool ExactJacobianSupported(const PreparedFit& fit, int log, const std::vector<double>& x,
                            int threads, std::string* reason, long* simulations = nullptr,
                            long* sensitivity_runs = nullptr, bool zero_column_check = true);

// The signal gradients of log `log` at the variables `x` (key units, all variables) with
// respect to the log's model variables model_vars[i] for i in `subset`, from one sensitivity
// run: out[q][s][k] = d (signal problem.fit[s] at sample k) / d x[model_vars[subset[q]]], per
// key unit (NaN where the run has no row k). Returns false with *error set when the run fails.
struct LogJacobianRun {
  std::vector<std::vector<std::vector<double>>> d;  // [q][signal][sample]
  SensitivityStats stats;
  std::vector<std::string> unread;  // parameters no AutoDiff evaluation read (GradientResult)
};
bool LogSignalJacobian(const PreparedFit& fit, int log, const std::vector<double>& x,
                       const std::vector<int>& subset, double rtol, LogJacobianRun* out,
                       std::string* error);

}  // namespace wedgeshift
