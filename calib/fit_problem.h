#pragma once
// A fit problem (data/fits/*.yaml): which model, which logs, what drives the model, what is
// fitted, which parameters are free. Example (data/fits/bench_fit.yaml has the real one):
//
//   name: bench_fit
//   scenario: ../scenarios/f_bench_slope_a.yaml   # base scenario, relative to this file
//   sample_rate_Hz: 500          # model sample times where residuals are taken
//   logs:
//     - {file: ../logs/bench_a_100rpm.csv, mapping: ../logs/bench_mapping.yaml,
//        window_s: [0.0, 1.5], set: {bench.orientation: 1}}
//   drive:                       # logged signals fed into the model as profiles
//     - {signal: current_A, profile: bench.current, tolerance: 0.005}   # or auto; max_knots: 200
//     - {signal: plate_speed_rpm, profile: bench.plate_speed, tolerance: 2}
//   fit:                         # logged signals compared with the model's
//     - {signal: F_n_N, sigma: 20}           # noise σ in the signal's unit (or weight: w)
//   parameters:                  # dotted names (`wedgeshift params SCENARIO` lists them)
//     - {name: bench.actuator.clutch.mu_k, initial: 0.11, lower: 0.05, upper: 0.3}
//     - {name: offset.F_n_N, per_log: true, initial: 0, lower: -500, upper: 500}
//   loss: {kind: huber, scale: 3}           # squared | huber | cauchy | soft_l1; scale in σ
//   solver: {max_iterations: 50, threads: 2, fd_step: 1e-3, multistart: 8, screen_iterations: 15,
//            jacobian: exact, jacobian_rtol: 1e-9}   # jacobian: exact | central
//
// `offset.<signal>` is a sensor offset: the model's signal plus the offset is compared with
// the log. Parameters are shared across logs unless per_log. Bounds and initial values are in
// the parameter's key units (the suffix of its last key).
#include <string>
#include <vector>

namespace wedgeshift {

struct FitLogSpec {
  std::string file;         // resolved path
  std::string mapping;      // resolved path
  std::string name;         // default: file stem
  double t0 = 0.0;          // s, log time that is model time 0
  double window0 = 0.0;     // s (model time), residuals only inside [window0, window1]
  double window1 = -1.0;    // s; < 0: end of the log
  std::vector<std::pair<std::string, std::string>> set;  // per-log scenario overrides (YAML)
};

struct FitDriveSpec {
  std::string signal;        // mapped log signal, e.g. current_A
  std::string profile;       // scenario profile path, e.g. bench.current
  double tolerance = 0.0;    // signal units: a knot is kept where the line misses a sample by
                             // more; < 0 (`tolerance: auto`): 5× the signal's own scatter
  int max_knots = 200;       // knot budget per log: the tolerance grows until it is met (0: none)
  int median_samples = 1;    // odd window of the median filter (spikes), 1 = none
};

struct FitSignalSpec {
  std::string signal;        // model trajectory column and mapped log signal
  double weight = 1.0;       // 1/σ
  double sigma = 1.0;        // σ in signal units (1/weight)
};

struct FitParameterSpec {
  std::string name;          // dotted scenario path, or offset.<signal>
  double initial = 0.0, lower = 0.0, upper = 0.0;  // key units
  double scale = 0.0;        // key units per unit of the solver's variable; 0: |initial| or range
  bool per_log = false;
  bool is_offset() const { return name.rfind("offset.", 0) == 0; }
  std::string offset_signal() const { return name.substr(7); }
};

struct FitLossSpec {
  std::string kind = "squared";  // squared | huber | cauchy | soft_l1
  double scale = 3.0;            // in units of σ (residuals are weighted first)
};

struct FitSolverSpec {
  int max_iterations = 50;
  double function_tolerance = 1e-8;
  double parameter_tolerance = 1e-8;
  double gradient_tolerance = 1e-10;
  int threads = 0;               // 0: all cores
  double fd_step = 1e-3;         // central-difference step, in the solver's scaled variables
  bool progress = true;
  int multistart = 1;            // K starts: the initial values + K − 1 Halton points in the bounds
  int screen_iterations = 0;     // iterations of each start (0: max_iterations); the best is polished
  // Jacobians (calib/exact_jacobian.h): "exact" = forward sensitivities (one CVODES
  // sensitivity run per log and Jacobian, at jacobian_rtol), for every log whose model variables
  // the sensitivities support, central differences for the others; "central" = central
  // differences of whole simulations (fd_step) for every log.
  std::string jacobian = "exact";
  double jacobian_rtol = 1e-8;   // rtol of the sensitivity runs (the residual runs keep theirs)
  // Parameters the logs cannot see (calib/fit.h): a Jacobian column below this fraction of the
  // largest (weighted, in the solver's scaled variables) is held at its value.
  double unseen_fraction = 1e-6;
  // Continuation over the data (calib/fit.h): auto | on | off, and the window fractions of its
  // stages before the whole window (increasing, each in (0, 1)).
  std::string continuation = "auto";
  std::vector<double> continuation_windows = {0.2, 0.4, 0.7};
  // Basin test: s² above this with autocorrelated residuals is a wrong basin.
  double basin_s2 = 2.0;
};

struct FitProblem {
  std::string file;
  std::string name;
  std::string scenario;          // resolved path of the base scenario
  std::string scenario_ref;      // as written (relative to the problem file)
  double sample_rate = 500.0;    // Hz
  double rtol = 0.0;             // 0: the scenario's own solver.rtol
  std::vector<FitLogSpec> logs;
  std::vector<FitDriveSpec> drive;
  std::vector<FitSignalSpec> fit;
  std::vector<FitParameterSpec> parameters;
  FitLossSpec loss;
  FitSolverSpec solver;
  double correlation_warning = 0.95;
};

// Reads and checks the problem: keys, types, ranges, files exist, bounds ordered and the
// initial value inside. Model-side checks (parameter paths, profile paths, signal names) are
// made when the fit is prepared (PrepareFit), also one-line and naming the file and key.
FitProblem LoadFitProblem(const std::string& path);

}  // namespace wedgeshift
