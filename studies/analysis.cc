#include "studies/analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>

namespace wedgeshift {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

MainEffect ComputeMainEffect(const std::vector<double>& x, const std::vector<double>& y, int bins,
                             int max_levels) {
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) rows.push_back(i);
  MainEffect me;
  if (rows.empty()) return me;
  std::map<double, std::vector<std::size_t>> distinct;
  for (std::size_t i : rows) {
    distinct[x[i]].push_back(i);
    if (static_cast<int>(distinct.size()) > max_levels) break;
  }
  std::vector<std::vector<std::size_t>> groups;
  if (static_cast<int>(distinct.size()) <= max_levels) {
    for (auto& kv : distinct) groups.push_back(kv.second);
  } else {
    std::sort(rows.begin(), rows.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
    for (int b = 0; b < bins; ++b) {
      const std::size_t lo = rows.size() * b / bins, hi = rows.size() * (b + 1) / bins;
      if (hi > lo) groups.emplace_back(rows.begin() + lo, rows.begin() + hi);
    }
  }
  for (const auto& g : groups) {
    double sx = 0, sy = 0;
    for (std::size_t i : g) sx += x[i], sy += y[i];
    me.x.push_back(sx / g.size());
    me.mean.push_back(sy / g.size());
    me.count.push_back(static_cast<long>(g.size()));
  }
  return me;
}

MorrisIndices ComputeMorris(const UnitPoints& u, const std::vector<int>& changed,
                            const std::vector<double>& y, int dims) {
  std::vector<std::vector<double>> ee(dims);
  const std::size_t traj = u.size() / (dims + 1);
  for (std::size_t t = 0; t < traj; ++t)
    for (int s = 0; s < dims; ++s) {
      const std::size_t a = t * (dims + 1) + s, b = a + 1;
      const int k = changed[t * dims + s];
      const double du = u[b][k] - u[a][k];
      if (!std::isfinite(y[a]) || !std::isfinite(y[b]) || du == 0) continue;
      ee[k].push_back((y[b] - y[a]) / du);
    }
  MorrisIndices m;
  for (int k = 0; k < dims; ++k) {
    const auto& e = ee[k];
    const double n = static_cast<double>(e.size());
    double mu = 0, mus = 0;
    for (double v : e) mu += v, mus += std::abs(v);
    mu = e.empty() ? kNaN : mu / n;
    mus = e.empty() ? kNaN : mus / n;
    double var = 0;
    for (double v : e) var += (v - mu) * (v - mu);
    m.mu.push_back(mu);
    m.mu_star.push_back(mus);
    m.sigma.push_back(e.size() > 1 ? std::sqrt(var / (n - 1)) : kNaN);
    m.effects.push_back(static_cast<long>(e.size()));
  }
  return m;
}

namespace {

void SobolEstimate(const std::vector<double>& y, int dims, const std::vector<std::size_t>& blocks,
                   std::vector<double>* S1, std::vector<double>* ST) {
  const std::size_t w = dims + 2;
  const double n = static_cast<double>(blocks.size());
  double mean = 0;
  for (std::size_t b : blocks) mean += y[b * w] + y[b * w + 1];
  mean /= 2 * n;
  double var = 0;
  for (std::size_t b : blocks) {
    var += (y[b * w] - mean) * (y[b * w] - mean);
    var += (y[b * w + 1] - mean) * (y[b * w + 1] - mean);
  }
  var /= 2 * n - 1;
  S1->assign(dims, kNaN);
  ST->assign(dims, kNaN);
  if (!(var > 0)) return;
  for (int k = 0; k < dims; ++k) {
    double s1 = 0, st = 0;
    for (std::size_t b : blocks) {
      const double fA = y[b * w], fB = y[b * w + 1], fAB = y[b * w + 2 + k];
      s1 += (fB - mean) * (fAB - fA);  // centred: same expectation, far less variance
      st += (fA - fAB) * (fA - fAB);
    }
    (*S1)[k] = s1 / n / var;
    (*ST)[k] = st / (2 * n) / var;
  }
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace

SobolIndices ComputeSobol(const std::vector<double>& y, int dims, int bootstrap, std::uint64_t seed,
                          double level) {
  const std::size_t w = dims + 2;
  std::vector<std::size_t> blocks;
  for (std::size_t b = 0; b < y.size() / w; ++b) {
    bool ok = true;
    for (std::size_t j = 0; j < w; ++j) ok = ok && std::isfinite(y[b * w + j]);
    if (ok) blocks.push_back(b);
  }
  SobolIndices s;
  s.blocks = static_cast<long>(blocks.size());
  if (blocks.size() < 2) {
    s.S1.assign(dims, kNaN);
    s.ST = s.S1_lo = s.S1_hi = s.ST_lo = s.ST_hi = s.S1;
    return s;
  }
  SobolEstimate(y, dims, blocks, &s.S1, &s.ST);
  std::mt19937_64 rng(seed);
  std::vector<std::vector<double>> b1(dims), bt(dims);
  std::vector<std::size_t> resample(blocks.size());
  std::vector<double> S1, ST;
  for (int r = 0; r < bootstrap; ++r) {
    for (std::size_t& i : resample) i = blocks[rng() % blocks.size()];
    SobolEstimate(y, dims, resample, &S1, &ST);
    for (int k = 0; k < dims; ++k) {
      if (std::isfinite(S1[k])) b1[k].push_back(S1[k]);
      if (std::isfinite(ST[k])) bt[k].push_back(ST[k]);
    }
  }
  const double lo = (1 - level) / 2, hi = 1 - lo;
  for (int k = 0; k < dims; ++k) {
    s.S1_lo.push_back(Percentile(b1[k], lo));
    s.S1_hi.push_back(Percentile(b1[k], hi));
    s.ST_lo.push_back(Percentile(bt[k], lo));
    s.ST_hi.push_back(Percentile(bt[k], hi));
  }
  return s;
}

namespace {
void FinitePairs(const std::vector<double>& x, const std::vector<double>& y, std::vector<double>* a,
                 std::vector<double>* b) {
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) a->push_back(x[i]), b->push_back(y[i]);
}
double Pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  if (a.size() < 3) return kNaN;
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n;
  const double mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  if (!(saa > 0) || !(sbb > 0)) return kNaN;
  return sab / std::sqrt(saa * sbb);
}
// Average ranks (ties share their mean rank).
std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<std::size_t> idx(v.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < idx.size();) {
    std::size_t j = i;
    while (j + 1 < idx.size() && v[idx[j + 1]] == v[idx[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) r[idx[k]] = 0.5 * (i + j);
    i = j + 1;
  }
  return r;
}
}  // namespace

double PearsonCorrelation(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> a, b;
  FinitePairs(x, y, &a, &b);
  return Pearson(a, b);
}

double SpearmanCorrelation(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> a, b;
  FinitePairs(x, y, &a, &b);
  return Pearson(Ranks(a), Ranks(b));
}

}  // namespace wedgeshift
