// Exact Jacobians of the fit's residuals from the forward sensitivities (calib/exact_jacobian.h)
// against central differences of whole simulations, and the shipped bench fit both ways.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "calib/exact_jacobian.h"
#include "calib/fit.h"
#include "calib/fit_model.h"
#include "calib/fit_problem.h"
#include "core/common/eigen.h"

namespace wedgeshift {
namespace {

const std::string kSrc = WEDGESHIFT_SOURCE_DIR;

double Col(const ResidualJacobian& r, int i, int c) { return r.J[std::size_t(i) * r.cols + c]; }

double ColumnNorm(const ResidualJacobian& r, int c) {
  double s = 0;
  for (int i = 0; i < r.rows; ++i) s += Col(r, i, c) * Col(r, i, c);
  return std::sqrt(s);
}

double ColumnDiff(const ResidualJacobian& a, const ResidualJacobian& b, int c) {
  double s = 0;
  for (int i = 0; i < a.rows; ++i) s += (Col(a, i, c) - Col(b, i, c)) * (Col(a, i, c) - Col(b, i, c));
  return std::sqrt(s);
}

std::vector<double> Initial(const PreparedFit& fit) {
  std::vector<double> x;
  for (const FitVariable& v : fit.vars) x.push_back(v.initial);
  return x;
}

// The shipped bench problem (4 logs: both slopes at 100 and 5 rpm, 10 shared parameters and a
// force offset per log), every run at rtol 1e-10 so that central differences are accurate enough
// to check against.
TEST(ExactJacobian, MatchesCentralDifferencesColumnByColumnOnTheShippedBenchLogs) {
  FitProblem p = LoadFitProblem(kSrc + "/data/fits/bench_fit.yaml");
  p.rtol = 1e-10;
  p.solver.fd_step = 1e-3;
  const PreparedFit fit = PrepareFit(p);
  FitProblem p2 = p;
  p2.solver.fd_step = 3e-4;
  const PreparedFit fit2 = PrepareFit(p2);
  const std::vector<double> x = Initial(fit);
  const ResidualJacobian e = EvaluateResidualJacobian(fit, x, "exact");
  const ResidualJacobian c = EvaluateResidualJacobian(fit, x, "central");
  const ResidualJacobian c2 = EvaluateResidualJacobian(fit2, x, "central");
  for (const FitLogJacobian& s : e.sources) EXPECT_EQ(s.jacobian, "exact") << s.log << ": " << s.reason;
  for (const FitLogJacobian& s : c.sources) EXPECT_EQ(s.jacobian, "central");
  // One per log (4 logs ≥ 2 threads: no split), plus one per log for the support check.
  EXPECT_EQ(e.sensitivity_runs, 2 * long(fit.logs.size()));
  EXPECT_EQ(c.sensitivity_runs, 0);
  ASSERT_EQ(e.rows, c.rows);
  ASSERT_EQ(e.cols, int(fit.vars.size()));
  // The same residuals (the nominal runs are the same runs).
  for (int i = 0; i < e.rows; ++i) ASSERT_EQ(e.residuals[i], c.residuals[i]);
  double largest = 0;
  for (int j = 0; j < e.cols; ++j) largest = std::max(largest, ColumnNorm(c, j));
  for (int j = 0; j < e.cols; ++j) {
    const double nc = ColumnNorm(c, j), d = ColumnDiff(e, c, j);
    if (fit.problem.parameters[fit.vars[j].param].is_offset()) {
      EXPECT_EQ(d, 0.0) << fit.vars[j].label;  // analytic in both
      continue;
    }
    // Central differences at h = 1e-3 (scaled variables) carry O(h²) truncation and, where a
    // sample sits within h·dτ/dp of a stick/slip or contact event, a jump the derivative does
    // not see (the 100 rpm logs); their own uncertainty is estimated by the step study
    // h = 1e-3 vs 3e-4 (`floor`). Agreement: 2e-3 of the column, or within twice that floor,
    // plus 1e-5 of the largest column for columns the logs hardly see (μ_s, ς, ξ at 100 rpm
    // are 0 in FD, ~1e-13 exact).
    const double floor = ColumnDiff(c, c2, j);
    EXPECT_LE(d, std::max(2e-3 * nc, 2.0 * floor) + 1e-5 * largest)
        << fit.vars[j].label << ": |Jc| " << nc << ", |Je − Jc| " << d << ", FD floor " << floor;
  }
}

// Which logs get exact Jacobians: the bench's, and not one whose parameter the sensitivities
// do not know or do not reach; the reason is one line naming the parameter.
TEST(ExactJacobian, SupportCheckNamesWhatTheSensitivitiesDoNotCover) {
  const PreparedFit fit = PrepareFit(LoadFitProblem(kSrc + "/data/fits/bench_fit.yaml"));
  const std::vector<double> x = Initial(fit);
  std::string why;
  for (std::size_t l = 0; l < fit.logs.size(); ++l)
    EXPECT_TRUE(ExactJacobianSupported(fit, int(l), x, 2, &why)) << why;
  // A parameter the model does not have.
  PreparedFit bad = fit;
  bad.problem.parameters[bad.vars[0].param].name = "bench.actuator.no_such_key";
  EXPECT_FALSE(ExactJacobianSupported(bad, 0, x, 2, &why));
  EXPECT_NE(why.find("no_such_key"), std::string::npos) << why;
  EXPECT_EQ(why.find('\n'), std::string::npos) << why;
}

// The dyno log's parameters all reach the sensitivities now (μ_s, μ_k, k_v, c_v, and since
// the reduced inertia M(p) and the converter's pchip read through Par also K_factor[12] and
// J_t). A parameter that ComputeGradient accepts but that does not reach the AutoDiff
// evaluation (read as a plain double: a converter table's knot position λ_0) keeps the log
// central, named. (Before 37431e7 the check also caught a wrong μ_s column: d CB26_F_n_N@8.832 s
// / d μ_s +69.9 exact vs −189.9 FD; now −189.87 both.)
TEST(ExactJacobian, DynoLogIsCoveredAndAKnotPositionIsNot) {
  const PreparedFit fit = PrepareFit(LoadFitProblem(kSrc + "/data/fits/dyno_fit.yaml"));
  const std::vector<double> x = Initial(fit);
  std::string why;
  EXPECT_TRUE(ExactJacobianSupported(fit, 0, x, 2, &why)) << why;
  PreparedFit knot = fit;
  int jt = -1;
  for (std::size_t j = 0; j < knot.problem.parameters.size(); ++j)
    if (knot.problem.parameters[j].name == "powertrain.converter.J_t_kgm2") jt = int(j);
  ASSERT_GE(jt, 0);
  knot.problem.parameters[jt].name = "powertrain.converter.lambda[0]";  // 0.06: still increasing
  EXPECT_FALSE(ExactJacobianSupported(knot, 0, x, 2, &why));
  EXPECT_NE(why.find("lambda[0]"), std::string::npos) << why;
  EXPECT_NE(why.find("read by no AutoDiff evaluation"), std::string::npos) << why;
  EXPECT_EQ(why.find("K_factor"), std::string::npos) << why;
  EXPECT_EQ(why.find("mu_s"), std::string::npos) << why;
  EXPECT_EQ(why.find('\n'), std::string::npos) << why;
}

// The shipped bench fit with exact Jacobians (the default) from its shipped start, then with
// central differences from that solution: central stays there (the same minimum, within the
// intervals), and the covariance is the one of the exact Jacobian at the solution. (Central from
// the shipped start too reaches the same solution, within 0.05 σ — calib/README.md — but both
// fits from there cost ≈ 20 s of CPU, too much for the suite.)
TEST(ExactJacobian, ShippedBenchFitReachesTheCentralSolutionAndItsCovarianceIsTheExactOne) {
  const FitProblem p = LoadFitProblem(kSrc + "/data/fits/bench_fit.yaml");
  ASSERT_EQ(p.solver.jacobian, "exact");  // the default
  FitProblem pc = p;
  pc.solver.jacobian = "central";
  const PreparedFit fe = PrepareFit(p);
  const FitResult re = SolveFit(fe);
  ASSERT_TRUE(re.converged) << re.message;
  ASSERT_TRUE(re.covariance_ok);
  EXPECT_LT(re.residual_variance, 1.2);
  PreparedFit fc = PrepareFit(pc);
  for (std::size_t v = 0; v < fc.vars.size(); ++v) fc.vars[v].initial = re.parameters[v].value;
  const FitResult rc = SolveFit(fc);
  ASSERT_TRUE(rc.converged) << rc.message;
  EXPECT_GT(re.sensitivity_runs, 0);
  EXPECT_EQ(rc.sensitivity_runs, 0);
  for (const FitLogJacobian& s : re.jacobians) EXPECT_EQ(s.jacobian, "exact") << s.log;
  for (const FitLogJacobian& s : rc.jacobians) EXPECT_EQ(s.jacobian, "central") << s.log;
  EXPECT_NEAR(re.cost_final, rc.cost_final, 1e-4 * rc.cost_final);
  for (std::size_t v = 0; v < re.parameters.size(); ++v) {
    const FitParameterResult& a = re.parameters[v];
    const FitParameterResult& b = rc.parameters[v];
    // Same solution: well inside each other's 95 % intervals (0.2 σ; measured ≤ 0.05 σ).
    EXPECT_LT(std::abs(a.value - b.value), 0.2 * std::min(a.sigma, b.sigma)) << a.label;
    EXPECT_GE(b.value, a.lo95) << a.label;
    EXPECT_LE(b.value, a.hi95) << a.label;
    // Intervals of the same size (the Jacobians differ by FD error, up to a few %).
    EXPECT_NEAR(a.sigma / b.sigma, 1.0, 0.1) << a.label;
  }

  // Covariance from the exact Jacobian at the solution: σ_noise,j = scale_j √(s² [(J̃ᵀJ̃)⁻¹]_jj)
  // with J̃ the exact, weighted, robustified Jacobian there (σ² = σ_noise² + σ_drive², fit.h).
  std::vector<double> x;
  for (const FitParameterResult& r : re.parameters) x.push_back(r.value);
  const int n = int(x.size());
  auto noise_sigma = [&](const std::string& source) {
    const ResidualJacobian J = EvaluateResidualJacobian(fe, x, source);
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
        M(J.J.data(), J.rows, J.cols);
    const Eigen::MatrixXd C = (M.transpose() * M).inverse();
    std::vector<double> s(n);
    for (int j = 0; j < n; ++j) s[j] = fe.vars[j].scale * std::sqrt(re.residual_variance * C(j, j));
    return s;
  };
  const std::vector<double> exact = noise_sigma("exact"), central = noise_sigma("central");
  double max_central_gap = 0;
  for (int j = 0; j < n; ++j) {
    const FitParameterResult& r = re.parameters[j];
    const double reported = std::sqrt(std::max(0.0, r.sigma * r.sigma - r.sigma_drive * r.sigma_drive));
    EXPECT_NEAR(reported / exact[j], 1.0, 1e-4) << r.label;
    max_central_gap = std::max(max_central_gap, std::abs(central[j] / exact[j] - 1.0));
  }
  // ... and not the central one (which differs by its FD error, measured 4 % on c_wp): the
  // check above can tell them apart.
  EXPECT_GT(max_central_gap, 1e-3);
}

}  // namespace
}  // namespace wedgeshift
