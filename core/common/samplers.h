#pragma once
// The toolkit's one sampler family (studies, design, the optimiser's and the fit's multistart):
// space-filling and screening designs on the unit hypercube [0, 1]^d. Every function is
// deterministic for a given seed (std::mt19937_64 with our own integer-to-real maps, so the
// same points come out on every platform and every MPI rank).
#include <cstdint>
#include <random>
#include <vector>

namespace wedgeshift {

using UnitPoints = std::vector<std::vector<double>>;  // [point][dimension]

// Uniform double in [0, 1) from 53 random bits.
double UnitRandom(std::mt19937_64* rng);

// Full-factorial grid: counts[k] values per dimension, first dimension slowest. Dimension k's
// coordinate is i / (counts[k] - 1) when endpoints[k] (ranges: both bounds included), else
// (i + 0.5) / counts[k] (levels, distributions: cell centres). counts[k] >= 1.
UnitPoints FullFactorial(const std::vector<int>& counts, const std::vector<bool>& endpoints);

// Latin hypercube: each dimension's n strata [j/n, (j+1)/n) hold exactly one point, at a random
// place. With candidates > 1 the design with the largest minimum pairwise distance of that
// many (maximin, Morris & Mitchell 1995) is kept.
UnitPoints LatinHypercube(int dims, long n, std::uint64_t seed, int candidates);
double MinPairDistance(const UnitPoints& p);

// Sobol' sequence with the Joe–Kuo direction numbers (new-joe-kuo-6.21201, first 21
// dimensions), point i = XOR of the direction numbers of the bits of gray(i), i = 0, 1, ...
// (the first point is the origin unless scrambled). Scrambled: random linear matrix
// scramble plus digital shift (Matoušek 1998; as scipy.stats.qmc.Sobol), which keeps the
// (t, m, s)-net property. dims <= kSobolMaxDims.
constexpr int kSobolMaxDims = 21;
UnitPoints SobolPoints(int dims, long n, bool scramble, std::uint64_t seed);

// Morris (1991) trajectories: r trajectories of dims + 1 points on the p-level grid
// {0, 1/(p-1), ..., 1}; consecutive points differ in one coordinate by ±Δ, Δ = p / (2 (p-1)),
// each coordinate changes once per trajectory (in a random order). changed[t * dims + s] is
// the coordinate changed by step s of trajectory t.
UnitPoints MorrisTrajectories(int dims, long r, int p, std::uint64_t seed,
                              std::vector<int>* changed);

// Saltelli (2002, 2010) scheme for Sobol' indices: N base rows from a 2d-dimensional Sobol'
// sequence, A = its first d columns, B = the last d; the points come in blocks of d + 2 per
// base row i: A_i, B_i, then AB_i^k (A_i with coordinate k from B_i), k = 0..d-1.
UnitPoints SaltelliDesign(int dims, long N, bool scramble, std::uint64_t seed);

// Point `index` (0-based; index 0 is the sequence's first point, not the origin) of the
// d-dimensional Halton sequence in [0, 1)^d, bases the first d primes (d ≤ 32): the fit's
// multistart points (calib/multistart.h).
std::vector<double> HaltonPoint(long index, int d);

// The unit points mapped onto the box [lo, hi] (lo + u (hi − lo) per dimension).
std::vector<std::vector<double>> ScaleToBox(const UnitPoints& u, const std::vector<double>& lo,
                                            const std::vector<double>& hi);

// Standard normal quantile Φ⁻¹(p), 0 < p < 1 (Acklam's rational approximation refined by one
// Halley step on erfc: ~1e-15 relative).
double NormalQuantile(double p);
double NormalCdf(double x);

}  // namespace wedgeshift
