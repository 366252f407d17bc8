#pragma once
// The solver adapters behind Optimise() (internal to optim/). Each runs one start from y0 (scaled
// coordinates) against the Tracker's budget and returns the solver's status word.
#include <cstddef>
#include <string>
#include <vector>

#include "optim/solver.h"
#include "optim/tracker.h"

namespace wedgeshift {
namespace optim_internal {

std::string RunIpopt(Tracker* t, const std::vector<double>& y0, const OptimOptions& o,
                     std::size_t* iterations, std::string* checker_output);
// `algorithm` without the "nlopt:" prefix, e.g. "LN_BOBYQA"; throws InputError if unknown.
std::string RunNlopt(Tracker* t, const std::vector<double>& y0, const OptimOptions& o,
                     const std::string& algorithm, std::size_t* iterations);
// Checks the name (InputError listing the allowed ones) without running.
void CheckNloptAlgorithm(const std::string& algorithm);

}  // namespace optim_internal
}  // namespace wedgeshift
