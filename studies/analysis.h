#pragma once
// Study analysis on plain vectors (so it can be checked on functions with known answers):
// Pareto filter, main effects, Morris μ*/σ, Sobol' first and total indices with bootstrap
// intervals, Pearson and Spearman correlations.
#include <cstdint>
#include <vector>

#include "core/common/pareto.h"
#include "core/common/samplers.h"

namespace wedgeshift {


// Mean of y over the rows whose x falls in each bin: the distinct values when there are at
// most `max_levels` of them (levels, grids), else `bins` equal-count (quantile) bins.
struct MainEffect {
  std::vector<double> x;     // bin centre (mean x of its rows)
  std::vector<double> mean;  // mean y
  std::vector<long> count;
};
MainEffect ComputeMainEffect(const std::vector<double>& x, const std::vector<double>& y,
                             int bins = 5, int max_levels = 12);

// Morris (1991) elementary effects EE = Δy / Δu in unit coordinates, from trajectories of
// dims + 1 consecutive rows (changed[t * dims + s] = coordinate of step s). μ* = mean |EE|
// (Campolongo 2007), σ = sample standard deviation of EE. Steps with a NaN output are skipped.
struct MorrisIndices {
  std::vector<double> mu, mu_star, sigma;
  std::vector<long> effects;  // number of elementary effects used per variable
};
MorrisIndices ComputeMorris(const UnitPoints& u, const std::vector<int>& changed,
                            const std::vector<double>& y, int dims);

// Sobol' indices from a Saltelli design (blocks A, B, AB^0..AB^{d-1} per base row):
// first order S_k = mean((f_B − f̄) (f_ABk − f_A)) / V (Saltelli 2010, centred on the mean f̄
// of f_A and f_B as SALib does: the same expectation, far less variance when |f̄| >> σ), total ST_k = mean((f_A −
// f_ABk)²) / (2 V) (Jansen 1999), V the variance of f_A and f_B together. Intervals: the
// percentile bootstrap over base rows (`bootstrap` resamples, seeded), at `level`. Blocks with
// a NaN are dropped.
struct SobolIndices {
  std::vector<double> S1, S1_lo, S1_hi, ST, ST_lo, ST_hi;
  long blocks = 0;  // base rows used
};
SobolIndices ComputeSobol(const std::vector<double>& y, int dims, int bootstrap,
                          std::uint64_t seed, double level = 0.95);

// Over the pairs where both are finite; NaN with fewer than 3 pairs or no spread.
double PearsonCorrelation(const std::vector<double>& x, const std::vector<double>& y);
double SpearmanCorrelation(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace wedgeshift
