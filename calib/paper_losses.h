#pragma once
// The paper's two bench numbers and the loss parameters that should explain them (issue 8,
// MODEL.md §2, §7): Slope A / Slope B mean F_n ratio 2.74 at the same current magnitude and
// 100 rpm plate (paper §6.1; the lossless model gives far more), and ≈ 20 % more motor current
// in one direction at constant speed (paper §4). Both are computed from the model:
//   force ratio   mean F_n over [0.3, 1.2] s of the Slope A and Slope B bench scenarios (f),
//                 as `wedgeshift paper` reports it;
//   current ratio the current that holds θ̈_wb = 0 while the block advances at +v against the
//                 spring pack at F_n, over the one while it retreats at −v (same position;
//                 DualWedgeDynamics, so it includes η_worm, T_c_m and the plate friction).
// FitPaperLosses() fits a chosen set of parameters to the two numbers (Ceres, central
// differences, both bench runs of a point on two threads).
#include <string>
#include <vector>

#include "core/actuator/dual_wedge.h"
#include "core/sim/scenario.h"

namespace wedgeshift {

struct PaperLossTargets {
  double force_ratio = 2.74, force_ratio_sigma = 0.03;      // paper §6.1
  double current_ratio = 1.20, current_ratio_sigma = 0.01;  // paper §4 (≈ 20 %)
  double F_n = 2000.0;        // N, the load of the current comparison
  double speed = 0.05;        // rad/s, |θ̇_wb| of the constant-speed motion
};

struct PaperLossParameter {
  std::string name;           // dotted path in the bench scenarios ("bench.actuator.eta_worm")
  double initial, lower, upper;  // key units
};

struct PaperLossFit {
  std::vector<std::string> names;
  std::vector<double> initial, value, sigma;
  double force_ratio0 = 0, current_ratio0 = 0;  // at the initial values
  double force_ratio = 0, current_ratio = 0;    // fitted
  double cost = 0;
  bool converged = false;
  std::string message;
};

// Mean F_n of Slope A over Slope B (the two scenarios as loaded, parameters already set).
double BenchForceRatio(const Scenario& slope_a, const Scenario& slope_b);
// Advancing over retreating current at F_n and |θ̇_wb| = speed on Slope A, plate at
// `plate_speed` (rad/s, actuator frame).
double ConstantSpeedCurrentRatio(const DualWedgeParams& p, double plate_speed, double F_n,
                                 double speed);

PaperLossFit FitPaperLosses(const Scenario& slope_a, const Scenario& slope_b,
                            const std::vector<PaperLossParameter>& params,
                            const PaperLossTargets& targets = {});

}  // namespace wedgeshift
