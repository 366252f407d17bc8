#pragma once
// report.html of a fit: per log and fitted signal the measured trace against the initial and
// the fitted model, the residuals over time and their histogram (with the normal density of
// the residual variance), the parameter table with 95 % intervals, the correlation matrix as a
// heat map, and the warnings. Inline SVG only (the style of io/html_report.h): opens offline.
#include <string>

#include "calib/fit.h"
#include "calib/fit_model.h"

namespace wedgeshift {

std::string RenderFitReport(const PreparedFit& fit, const FitResult& result);

}  // namespace wedgeshift
