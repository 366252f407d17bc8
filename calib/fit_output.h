#pragma once
// What `wedgeshift fit` leaves in its output folder:
//   fitted.yaml   a derived scenario (base: + set:) with the fitted shared model parameters,
//                 which `simulate` (and anything that loads scenarios) accepts;
//   summary.json  values, σ, 95 % intervals, correlations, costs, iterations, status, warnings;
//   residuals.csv one row per residual: log, signal, time_s, measured, fitted, residual,
//                 weighted residual;
//   report.html   calib/fit_report.h.
#include <string>

#include "calib/fit.h"
#include "calib/fit_model.h"

namespace wedgeshift {

std::string FittedYaml(const PreparedFit& fit, const FitResult& result, const std::string& out_dir);
std::string SummaryJson(const PreparedFit& fit, const FitResult& result);
// Writes all four files into out_dir as one folder (io/atomic_dir.h: all or nothing).
// Throws InputError when it cannot write.
void WriteFitOutputs(const PreparedFit& fit, const FitResult& result, const std::string& out_dir);

}  // namespace wedgeshift
