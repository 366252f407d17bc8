#include "core/common/samplers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/common/error.h"

namespace wedgeshift {
namespace {

// Joe & Kuo, new-joe-kuo-6.21201: dimension d >= 2 has degree s, coefficients a and initial
// direction numbers m_1..m_s. Dimension 1 is the van der Corput sequence (all m = 1).
struct JoeKuo {
  int s;
  unsigned a;
  unsigned m[8];
};
constexpr JoeKuo kJoeKuo[kSobolMaxDims - 1] = {
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
    {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},
    {6, 13, {1, 1, 1, 15, 21, 21}},
    {6, 16, {1, 3, 1, 13, 27, 49}},
    {6, 19, {1, 1, 1, 15, 7, 5}},
    {6, 22, {1, 3, 1, 15, 13, 25}},
    {6, 25, {1, 1, 5, 5, 19, 61}},
    {7, 1, {1, 3, 7, 11, 23, 15, 103}},
    {7, 4, {1, 3, 7, 13, 13, 15, 69}},
};

constexpr int kBits = 32;

// V[k], k = 0..31: direction number k+1 scaled to 32 bits (Bratley & Fox 1988 recurrence).
std::vector<std::uint32_t> Directions(int dim) {
  std::vector<std::uint32_t> V(kBits);
  if (dim == 0) {
    for (int k = 0; k < kBits; ++k) V[k] = 1u << (kBits - 1 - k);
    return V;
  }
  const JoeKuo& jk = kJoeKuo[dim - 1];
  const int s = jk.s;
  for (int k = 0; k < std::min(s, kBits); ++k) V[k] = jk.m[k] << (kBits - 1 - k);
  for (int k = s; k < kBits; ++k) {
    std::uint32_t v = V[k - s] ^ (V[k - s] >> s);
    for (int j = 1; j < s; ++j)
      if ((jk.a >> (s - 1 - j)) & 1u) v ^= V[k - j];
    V[k] = v;
  }
  return V;
}

int Parity(std::uint32_t x) { return __builtin_parity(x); }

}  // namespace

double UnitRandom(std::mt19937_64* rng) { return static_cast<double>((*rng)() >> 11) * 0x1.0p-53; }

namespace {
std::uint64_t Below(std::mt19937_64* rng, std::uint64_t n) { return (*rng)() % n; }

void Shuffle(std::vector<long>* v, std::mt19937_64* rng) {
  for (std::size_t i = v->size(); i > 1; --i) std::swap((*v)[i - 1], (*v)[Below(rng, i)]);
}
}  // namespace

UnitPoints FullFactorial(const std::vector<int>& counts, const std::vector<bool>& endpoints) {
  long total = 1;
  for (int c : counts) total *= c;
  UnitPoints out(total, std::vector<double>(counts.size()));
  for (long i = 0; i < total; ++i) {
    long rest = i;
    for (std::size_t k = counts.size(); k-- > 0;) {
      const long j = rest % counts[k];
      rest /= counts[k];
      out[i][k] = endpoints[k] ? (counts[k] == 1 ? 0.5 : double(j) / (counts[k] - 1))
                               : (j + 0.5) / counts[k];
    }
  }
  return out;
}

double MinPairDistance(const UnitPoints& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      double d2 = 0;
      for (std::size_t k = 0; k < p[i].size(); ++k) d2 += (p[i][k] - p[j][k]) * (p[i][k] - p[j][k]);
      best = std::min(best, d2);
    }
  return std::sqrt(best);
}

UnitPoints LatinHypercube(int dims, long n, std::uint64_t seed, int candidates) {
  std::mt19937_64 rng(seed);
  UnitPoints best;
  double best_d = -1;
  for (int c = 0; c < std::max(1, candidates); ++c) {
    UnitPoints p(n, std::vector<double>(dims));
    for (int k = 0; k < dims; ++k) {
      std::vector<long> perm(n);
      for (long i = 0; i < n; ++i) perm[i] = i;
      Shuffle(&perm, &rng);
      for (long i = 0; i < n; ++i) p[i][k] = (perm[i] + UnitRandom(&rng)) / double(n);
    }
    if (candidates <= 1) return p;
    const double d = MinPairDistance(p);
    if (d > best_d) {
      best_d = d;
      best = std::move(p);
    }
  }
  return best;
}

UnitPoints SobolPoints(int dims, long n, bool scramble, std::uint64_t seed) {
  if (dims < 1 || dims > kSobolMaxDims)
    throw InputError("Sobol' sequence: " + std::to_string(dims) + " dimensions; supported 1.." +
                     std::to_string(kSobolMaxDims));
  std::vector<std::vector<std::uint32_t>> V(dims);
  std::vector<std::uint32_t> shift(dims, 0);
  std::mt19937_64 rng(seed);
  for (int k = 0; k < dims; ++k) {
    V[k] = Directions(k);
    if (!scramble) continue;
    // Lower-triangular random binary matrix L (unit diagonal), in MSB-first bit positions:
    // output bit i = parity(row_i & v), row_i has bit i and random bits above it.
    std::uint32_t rows[kBits];
    for (int i = 0; i < kBits; ++i) {
      const std::uint32_t above = i == 0 ? 0u : static_cast<std::uint32_t>(rng()) & ~((1u << (kBits - i)) - 1u);
      rows[i] = above | (1u << (kBits - 1 - i));
    }
    for (int b = 0; b < kBits; ++b) {
      std::uint32_t v = 0;
      for (int i = 0; i < kBits; ++i)
        if (Parity(rows[i] & V[k][b])) v |= 1u << (kBits - 1 - i);
      V[k][b] = v;
    }
    shift[k] = static_cast<std::uint32_t>(rng());
  }
  UnitPoints out(n, std::vector<double>(dims));
  for (long i = 0; i < n; ++i) {
    const std::uint64_t g = static_cast<std::uint64_t>(i) ^ (static_cast<std::uint64_t>(i) >> 1);
    for (int k = 0; k < dims; ++k) {
      std::uint32_t x = shift[k];
      for (int b = 0; b < kBits; ++b)
        if ((g >> b) & 1u) x ^= V[k][b];
      out[i][k] = x * 0x1.0p-32;
    }
  }
  return out;
}

UnitPoints MorrisTrajectories(int dims, long r, int p, std::uint64_t seed, std::vector<int>* changed) {
  std::mt19937_64 rng(seed);
  const double delta = p / (2.0 * (p - 1));
  UnitPoints out;
  if (changed) changed->clear();
  for (long t = 0; t < r; ++t) {
    std::vector<double> x(dims);
    for (int k = 0; k < dims; ++k) x[k] = double(Below(&rng, p)) / (p - 1);
    std::vector<long> order(dims);
    for (int k = 0; k < dims; ++k) order[k] = k;
    Shuffle(&order, &rng);
    out.push_back(x);
    for (int s = 0; s < dims; ++s) {
      const long k = order[s];
      // Step up when the grid allows it, else down (the level stays on the grid either way).
      const double up = x[k] + delta;
      x[k] = up <= 1.0 + 1e-12 ? up : x[k] - delta;
      x[k] = std::round(x[k] * (p - 1)) / (p - 1);
      out.push_back(x);
      if (changed) changed->push_back(static_cast<int>(k));
    }
  }
  return out;
}

UnitPoints SaltelliDesign(int dims, long N, bool scramble, std::uint64_t seed) {
  const UnitPoints base = SobolPoints(2 * dims, N, scramble, seed);
  UnitPoints out;
  out.reserve(N * (dims + 2));
  for (long i = 0; i < N; ++i) {
    const std::vector<double> A(base[i].begin(), base[i].begin() + dims);
    const std::vector<double> B(base[i].begin() + dims, base[i].end());
    out.push_back(A);
    out.push_back(B);
    for (int k = 0; k < dims; ++k) {
      std::vector<double> AB = A;
      AB[k] = B[k];
      out.push_back(AB);
    }
  }
  return out;
}

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double NormalQuantile(double p) {
  // Acklam's coefficients.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00, 2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  const double plow = 0.02425;
  double x;
  if (p < plow) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - plow) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  const double e = NormalCdf(x) - p;
  const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

std::vector<double> HaltonPoint(long index, int d) {
  static const int kPrimes[32] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29, 31, 37,  41,  43,  47,  53,
                                  59, 61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131};
  if (d < 0 || d > 32) throw std::invalid_argument("HaltonPoint: dimension must be 0-32");
  std::vector<double> u(d);
  for (int j = 0; j < d; ++j) {
    // Radical inverse of index + 1 in base p (index + 1 skips the all-zero first point).
    const int p = kPrimes[j];
    double f = 1.0, r = 0.0;
    for (long i = index + 1; i > 0; i /= p) {
      f /= p;
      r += f * double(i % p);
    }
    u[j] = r;
  }
  return u;
}

std::vector<std::vector<double>> ScaleToBox(const UnitPoints& u, const std::vector<double>& lo,
                                            const std::vector<double>& hi) {
  std::vector<std::vector<double>> x = u;
  for (std::vector<double>& p : x)
    for (std::size_t j = 0; j < p.size() && j < lo.size(); ++j) p[j] = lo[j] + p[j] * (hi[j] - lo[j]);
  return x;
}

}  // namespace wedgeshift
