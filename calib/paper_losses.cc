#include "calib/paper_losses.h"
#include "core/common/eigen.h"

#include <cmath>
#include <thread>

#include <ceres/ceres.h>

#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "core/sim/simulate.h"

namespace wedgeshift {

namespace {

constexpr double kT0 = 0.3, kT1 = 1.2;  // s, the steady part of the step (as `paper`)

void Apply(Scenario* sc, const std::vector<PaperLossParameter>& params, const double* x) {
  for (std::size_t i = 0; i < params.size(); ++i)
    ResolveParameter(sc, params[i].name).SetInKeyUnits(x[i]);
}

struct Metrics {
  double force_ratio = NAN, current_ratio = NAN;
  bool ok = false;
};

Metrics Evaluate(const Scenario& a0, const Scenario& b0, const std::vector<PaperLossParameter>& ps,
                 const double* x, const PaperLossTargets& t) {
  Metrics m;
  Scenario a = a0, b = b0;
  try {
    Apply(&a, ps, x);
    Apply(&b, ps, x);
  } catch (const InputError&) {
    return m;
  }
  m.force_ratio = BenchForceRatio(a, b);
  m.current_ratio = ConstantSpeedCurrentRatio(a.bench.actuator, a.bench.orientation *
                                                  a.bench.plate_speed(kT0), t.F_n, t.speed);
  m.ok = std::isfinite(m.force_ratio) && std::isfinite(m.current_ratio);
  return m;
}

struct Residual {
  const Scenario* a;
  const Scenario* b;
  const std::vector<PaperLossParameter>* ps;
  PaperLossTargets t;
  bool operator()(double const* const* x, double* r) const {
    const Metrics m = Evaluate(*a, *b, *ps, x[0], t);
    if (!m.ok) return false;
    r[0] = (m.force_ratio - t.force_ratio) / t.force_ratio_sigma;
    r[1] = (m.current_ratio - t.current_ratio) / t.current_ratio_sigma;
    return true;
  }
};

}  // namespace

double BenchForceRatio(const Scenario& slope_a, const Scenario& slope_b) {
  SimulateOutcome ra, rb;
  // The two runs of one point in parallel (they share nothing).
  std::thread tb([&]() { rb = Simulate(slope_b); });
  ra = Simulate(slope_a);
  tb.join();
  if (!ra.ok() || !rb.ok()) return NAN;
  return ra.result.trajectory.MeanOver("F_n_N", kT0, kT1) /
         rb.result.trajectory.MeanOver("F_n_N", kT0, kT1);
}

double ConstantSpeedCurrentRatio(const DualWedgeParams& p, double plate_speed, double F_n,
                                 double speed) {
  // Position where the spring pack carries F_n (eq 18 at Ṡ = 0), Slope A in contact.
  const double lever = WedgeLever(p);
  const double theta = (p.S_wb0 + F_n / p.k_wp) / lever;
  DualWedgeMode mode;
  mode.W = +1;
  mode.contact = true;
  mode.pushing = true;
  auto current = [&](double rate) {
    // θ̈(I) is increasing in I: bisection for θ̈ = 0 on [−4 I_max, 4 I_max] (no clamp here).
    DualWedgeParams q = p;
    q.I_max = 1e6;
    double lo = -4 * p.I_max, hi = 4 * p.I_max;
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      const DualWedgeSignals<double> s =
          DualWedgeDynamics(q, mode, theta, rate, mid, plate_speed);
      (s.theta_wb_ddot > 0 ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
  };
  return current(+speed) / current(-speed);
}

PaperLossFit FitPaperLosses(const Scenario& slope_a, const Scenario& slope_b,
                            const std::vector<PaperLossParameter>& params,
                            const PaperLossTargets& targets) {
  const int n = int(params.size());
  PaperLossFit out;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) {
    out.names.push_back(params[i].name);
    out.initial.push_back(params[i].initial);
    x[i] = params[i].initial;
  }
  const Metrics m0 = Evaluate(slope_a, slope_b, params, x.data(), targets);
  out.force_ratio0 = m0.force_ratio;
  out.current_ratio0 = m0.current_ratio;

  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 1e-3;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<Residual, ceres::CENTRAL>(
      new Residual{&slope_a, &slope_b, &params, targets}, ceres::TAKE_OWNERSHIP, nd);
  cost->AddParameterBlock(n);
  cost->SetNumResiduals(2);
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, x.data());
  for (int i = 0; i < n; ++i) {
    problem.SetParameterLowerBound(x.data(), i, params[i].lower);
    problem.SetParameterUpperBound(x.data(), i, params[i].upper);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 40;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(so, &problem, &s);
  out.converged = s.termination_type == ceres::CONVERGENCE;
  out.message = s.message;
  out.cost = s.final_cost;
  out.value = x;
  const Metrics m = Evaluate(slope_a, slope_b, params, x.data(), targets);
  out.force_ratio = m.force_ratio;
  out.current_ratio = m.current_ratio;
  // σ from the Jacobian at the solution (the two numbers' σ as given; no residual scaling:
  // with as many numbers as unknowns there is no residual variance to estimate).
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  ceres::Covariance cov(co);
  std::vector<const double*> blocks{x.data()};
  std::vector<double> C(n * n, NAN);
  out.sigma.assign(n, NAN);
  if (cov.Compute(blocks, &problem) && cov.GetCovarianceMatrix(blocks, C.data()))
    for (int i = 0; i < n; ++i) out.sigma[i] = std::sqrt(std::max(0.0, C[i * n + i]));
  return out;
}

}  // namespace wedgeshift
