#pragma once
// The Pareto filter, once for the toolkit: the study's pareto.csv and the design's
// epsilon-constraint front (design/design_engine.cc) both use it.
#include <cstddef>
#include <vector>

namespace wedgeshift {

// Indices of the non-dominated rows of objs[row][k]; minimise[k] false = maximise. Rows with a
// non-finite objective are skipped. A row dominates another when it is no worse in every
// objective and better in one; equal rows are all kept. Increasing order.
std::vector<std::size_t> ParetoFront(const std::vector<std::vector<double>>& objs,
                                     const std::vector<bool>& minimise);

}  // namespace wedgeshift
