#pragma once
// What `wedgeshift fit` leaves in its output folder:
//   fitted.yaml   a derived scenario (base: + set:) with the fitted shared model parameters,
//                 which `simulate` (and anything that loads scenarios) accepts;
//   summary.json  values, σ, 95 % intervals, correlations, costs, iterations, status, warnings;
//   residuals.csv one row per residual: log, signal, time_s, measured, fitted, residual,
//                 weighted residual;
//   report.html   calib/fit_report.h.
#include <string>
#include <vector>

#include "io/atomic_dir.h"

#include "calib/fit.h"
#include "calib/fit_model.h"

namespace wedgeshift {

std::string FittedYaml(const PreparedFit& fit, const FitResult& result, const std::string& out_dir);
std::string SummaryJson(const PreparedFit& fit, const FitResult& result);
// Writes all four files into out_dir as one folder (io/atomic_dir.h: all or nothing).
// Throws InputError when it cannot write.
void WriteFitOutputs(const PreparedFit& fit, const FitResult& result, const std::string& out_dir);
// The same into a folder the caller locked and staged before the fit began (the `fit` command
// does, so an identical concurrent fit is refused before it does any work); commits it.
void WriteFitOutputs(const PreparedFit& fit, const FitResult& result, AtomicDir* dir);
// The entries of a fit folder written before AtomicDir (it may be replaced).
const std::vector<std::string>& FitFolderFiles();

}  // namespace wedgeshift
