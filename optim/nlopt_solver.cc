// NLopt (2.7, C++ API) on the NlpProblem, the algorithm chosen by name. Derivative-based ones
// (LD_*) get the Tracker's gradients (exact where the problem has them, else central finite
// differences); algorithms without inequality
// constraints (BOBYQA, DIRECT_L, ...) run inside AUGLAG. A point that cannot be evaluated is
// handed to NLopt as f = 1e6 with every g_j = +1e3 (clearly infeasible; the Tracker never
// reports it as an answer).
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>

#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "optim/solver_internal.h"

namespace wedgeshift {
namespace optim_internal {
namespace {

constexpr double kFailF = 1e6;
constexpr double kFailG = 1e3;

// Algorithms with inequality-constraint support in NLopt 2.7.
bool HandlesInequalities(nlopt_algorithm a) {
  switch (a) {
    case NLOPT_LN_COBYLA: case NLOPT_LD_MMA: case NLOPT_LD_CCSAQ: case NLOPT_LD_SLSQP:
    case NLOPT_GN_ISRES: case NLOPT_GN_ORIG_DIRECT: case NLOPT_GN_ORIG_DIRECT_L:
    case NLOPT_GN_AGS: case NLOPT_AUGLAG: case NLOPT_LN_AUGLAG: case NLOPT_LD_AUGLAG:
      return true;
    default:
      return false;
  }
}

bool NeedsGradient(const std::string& name) { return name.rfind("LD_", 0) == 0 || name.rfind("GD_", 0) == 0; }

struct Ctx {
  Tracker* t = nullptr;
  bool gradient = false;
  std::size_t calls = 0;
  std::vector<double> df, dg;
  std::vector<double> grad_at;
  bool grad_ok = false;
};

void Grad(Ctx* c, const double* y) {
  const std::vector<double> yy(y, y + c->t->n());
  if (yy == c->grad_at) return;
  c->grad_at = yy;
  c->grad_ok = c->t->Gradients(y, &c->df, &c->dg);
}

double Objective(unsigned n, const double* y, double* grad, void* data) {
  Ctx* c = static_cast<Ctx*>(data);
  if (!c->t->budget_left()) throw nlopt::forced_stop();
  const PointValue v = c->t->Value(y);
  ++c->calls;
  c->t->Iterate(y, c->calls);
  if (grad) {
    Grad(c, y);
    for (unsigned i = 0; i < n; ++i) grad[i] = c->grad_ok ? c->df[i] : 0.0;
  }
  return v.ok ? v.f : kFailF;
}

void Constraints(unsigned m, double* result, unsigned n, const double* y, double* grad,
                 void* data) {
  Ctx* c = static_cast<Ctx*>(data);
  const PointValue v = c->t->Value(y);
  for (unsigned j = 0; j < m; ++j) result[j] = v.ok ? v.g[j] : kFailG;
  if (grad) {
    Grad(c, y);
    for (unsigned k = 0; k < m * n; ++k) grad[k] = c->grad_ok ? c->dg[k] : 0.0;
  }
}

std::string ResultName(nlopt::result r) {
  const char* s = nlopt_result_to_string(static_cast<nlopt_result>(r));
  return s ? s : "UNKNOWN";
}

}  // namespace

void CheckNloptAlgorithm(const std::string& algorithm) {
  const std::vector<std::string> names = NloptAlgorithmNames();
  if (std::find(names.begin(), names.end(), algorithm) == names.end())
    throw InputError("--solver nlopt:" + algorithm + ": unknown NLopt algorithm" +
                     DidYouMean(algorithm, names) + "; allowed: " + JoinList(names));
}

std::string RunNlopt(Tracker* t, const std::vector<double>& y0, const OptimOptions& o,
                     const std::string& algorithm, std::size_t* iterations) {
  CheckNloptAlgorithm(algorithm);
  const nlopt_algorithm a = nlopt_algorithm_from_string(algorithm.c_str());
  const unsigned n = static_cast<unsigned>(t->n());
  const unsigned m = static_cast<unsigned>(t->m());
  const bool wrap = m > 0 && !HandlesInequalities(a);
  Ctx ctx;
  ctx.t = t;
  ctx.gradient = NeedsGradient(algorithm);
  // The stochastic algorithms (GN_ISRES, GN_CRS2_LM, MLSL, ESCH, STOGO_RAND) seed from the
  // clock unless told: seed them from solver.seed, so a rerun (and a killed run's replay from
  // the cache) takes the same path. Only them: NLopt's generator is shared by the thread, and a
  // caller's own stochastic search around this one (design's outer stage) keeps its stream.
  for (const char* r : {"ISRES", "CRS", "MLSL", "ESCH", "STOGO_RAND"})
    if (algorithm.find(r) != std::string::npos) {
      nlopt::srand(o.seed);
      break;
    }
  nlopt::opt sub(static_cast<nlopt::algorithm>(a), n);
  nlopt::opt outer(wrap ? nlopt::AUGLAG : static_cast<nlopt::algorithm>(a), n);
  nlopt::opt& opt = outer;
  const auto setup = [&](nlopt::opt& x) {
    x.set_lower_bounds(t->ylo());
    x.set_upper_bounds(t->yhi());
    x.set_ftol_rel(o.tol);
    x.set_xtol_rel(o.tol);
    x.set_maxeval(static_cast<int>(o.max_evaluations));
  };
  setup(outer);
  if (o.initial_step > 0) {
    std::vector<double> dy(n);
    for (unsigned i = 0; i < n; ++i) dy[i] = o.initial_step * (t->yhi()[i] - t->ylo()[i]);
    (wrap ? sub : outer).set_initial_step(dy);
  }
  if (wrap) {
    setup(sub);
    outer.set_local_optimizer(sub);
  }
  outer.set_min_objective(Objective, &ctx);
  if (m > 0) outer.add_inequality_mconstraint(Constraints, &ctx, std::vector<double>(m, o.constraint_tol * 0.1));
  std::vector<double> y = y0;
  double f = 0.0;
  std::string status;
  // NLopt 2.7.1's AUGLAG(BOBYQA) can stop with "invalid argument" in mid-run, from a start
  // inside the bounds (seen on the generated 2->1 kick-down problems after ~100 evaluations:
  // the subsidiary BOBYQA restarted next to a bound with its default step). Then go on once
  // from where it stopped with an explicit step of 5 % of each range; a start NLopt refuses
  // outright (no evaluation yet) is the caller's error.
  for (int attempt = 0;; ++attempt) {
    try {
      status = ResultName(opt.optimize(y, f));
    } catch (const nlopt::forced_stop&) {
      status = "MAXEVAL_REACHED (evaluation budget)";
    } catch (const nlopt::roundoff_limited&) {
      status = "ROUNDOFF_LIMITED";  // COBYLA after reaching the optimum (TOOLCHAIN.md)
    } catch (const std::invalid_argument& e) {
      if (ctx.calls == 0 || attempt > 0) throw InputError("nlopt:" + algorithm + ": " + e.what());
      std::vector<double> dy(n);
      for (unsigned i = 0; i < n; ++i) {
        y[i] = std::min(t->yhi()[i], std::max(t->ylo()[i], y[i]));
        dy[i] = 0.05 * (t->yhi()[i] - t->ylo()[i]);
      }
      (wrap ? sub : outer).set_initial_step(dy);
      if (wrap) outer.set_local_optimizer(sub);
      continue;
    } catch (const std::runtime_error& e) {
      status = std::string("FAILURE (") + e.what() + ")";
    }
    if (attempt > 0) status += " (restarted once after NLopt's invalid argument)";
    break;
  }
  *iterations = ctx.calls;
  return (wrap ? "AUGLAG(" + algorithm + "): " : "") + status;
}

}  // namespace optim_internal

std::vector<std::string> NloptAlgorithmNames() {
  // The ones that fit: bound-constrained, no equality-only or Hessian-based algorithms.
  return {"LN_BOBYQA", "LN_COBYLA", "LN_NELDERMEAD", "LN_SBPLX", "LN_NEWUOA_BOUND",
          "LD_SLSQP",  "LD_MMA",    "LD_CCSAQ",      "LD_LBFGS", "GN_ISRES",
          "GN_DIRECT_L", "GN_DIRECT", "GN_CRS2_LM",  "GN_ESCH", "GN_ORIG_DIRECT_L"};
}

}  // namespace wedgeshift
