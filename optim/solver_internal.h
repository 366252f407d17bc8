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

// `ylo`, `yhi`: a box inside the problem's (auto's trust region around the incumbent); null:
// the problem's bounds.
std::string RunIpopt(Tracker* t, const std::vector<double>& y0, const OptimOptions& o,
                     std::size_t* iterations, std::string* checker_output,
                     const std::vector<double>* ylo = nullptr,
                     const std::vector<double>* yhi = nullptr);
// `algorithm` without the "nlopt:" prefix, e.g. "LN_BOBYQA"; throws InputError if unknown.
std::string RunNlopt(Tracker* t, const std::vector<double>& y0, const OptimOptions& o,
                     const std::string& algorithm, std::size_t* iterations);
// auto (optim/auto_solver.cc): the space-filling stage, local polish of the best `o.starts`
// distinct basins, Ipopt with exact gradients where differentiable; one StageResult per stage.
std::string RunAuto(Tracker* t, const std::vector<double>& y0, const OptimOptions& o,
                    std::size_t* iterations, std::vector<StageResult>* stages);
// Checks the name (InputError listing the allowed ones) without running.
void CheckNloptAlgorithm(const std::string& algorithm);

}  // namespace optim_internal
}  // namespace wedgeshift
