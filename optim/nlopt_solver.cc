// NLopt (2.7, C++ API): the one back end (optim/nlopt_solver.h), and optim's solver
// `nlopt:ALGORITHM` on it, over the NlpProblem, the algorithm chosen by name. Derivative-based ones
// (LD_*) get the Tracker's gradients (exact where the problem has them, else central finite
// differences); algorithms without inequality
// constraints (BOBYQA, DIRECT_L, ...) run inside AUGLAG. A point that cannot be evaluated is
// handed to NLopt as f = 1e6 with every g_j = +1e3 (clearly infeasible; the Tracker never
// reports it as an answer).
#include "optim/nlopt_solver.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>

#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "optim/solver_backend.h"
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

// NLopt's C callbacks on the NloptProblem (exceptions go through nlopt.hpp's own handling:
// forced_stop ends the run, anything else is rethrown by optimize()).
struct BackendData {
  const NloptProblem* problem = nullptr;
  std::size_t calls = 0;
};

double BackendObjective(unsigned, const double* y, double* grad, void* data) {
  auto* d = static_cast<BackendData*>(data);
  const double f = d->problem->objective(y, grad);
  ++d->calls;
  return f;
}

void BackendConstraints(unsigned, double* result, unsigned, const double* y, double* grad,
                        void* data) {
  static_cast<BackendData*>(data)->problem->constraints(y, result, grad);
}

std::string ResultName(nlopt::result r) {
  const char* s = nlopt_result_to_string(static_cast<nlopt_result>(r));
  return s ? s : "UNKNOWN";
}

struct Ctx {
  Tracker* t = nullptr;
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
  const unsigned n = static_cast<unsigned>(t->n());
  const unsigned m = static_cast<unsigned>(t->m());
  Ctx ctx;
  ctx.t = t;
  NloptProblem p;
  p.lower = t->ylo();
  p.upper = t->yhi();
  p.num_constraints = m;
  p.objective = [&](const double* y, double* grad) {
    if (!t->budget_left()) throw nlopt::forced_stop();
    const PointValue v = t->Value(y);
    ++ctx.calls;
    t->Iterate(y, ctx.calls);
    if (grad) {
      Grad(&ctx, y);
      for (unsigned i = 0; i < n; ++i) grad[i] = ctx.grad_ok ? ctx.df[i] : 0.0;
    }
    return v.ok ? v.f : kFailF;
  };
  p.constraints = [&](const double* y, double* result, double* grad) {
    const PointValue v = t->Value(y);
    for (unsigned j = 0; j < m; ++j) result[j] = v.ok ? v.g[j] : kFailG;
    if (grad) {
      Grad(&ctx, y);
      for (unsigned k = 0; k < m * n; ++k) grad[k] = ctx.grad_ok ? ctx.dg[k] : 0.0;
    }
  };
  NloptSettings s;
  s.algorithm = algorithm;
  s.max_evaluations = o.max_evaluations;
  s.xtol_rel = o.tol;
  s.ftol_rel = o.tol;
  s.constraint_tol = o.constraint_tol * 0.1;
  if (o.initial_step > 0) {
    s.initial_step.resize(n);
    for (unsigned i = 0; i < n; ++i) s.initial_step[i] = o.initial_step * (t->yhi()[i] - t->ylo()[i]);
  }
  s.seed = o.seed;
  s.forced_stop_status = "MAXEVAL_REACHED (evaluation budget)";
  std::vector<double> y = y0;
  const NloptOutcome out = RunNloptBackend(p, s, &y);
  *iterations = ctx.calls;
  return out.status;
}

// The back end `nlopt:<ALGORITHM>` (registered in solver_registry.cc): one run per start.
const SolverBackend& NloptBackend() {
  static const SolverBackend b = [] {
    SolverBackend s;
    s.name = "nlopt:";
    s.pattern = "nlopt:<ALGORITHM>";
    s.example = "nlopt:LN_BOBYQA";
    s.summary = "NLopt, AUGLAG around an algorithm without constraint support, gradients for LD_";
    s.arguments = NloptAlgorithmNames;
    s.argument_kind = "NLopt algorithm";
    s.takes_gradients = [](const std::string& algorithm) {
      return algorithm.rfind("LD_", 0) == 0 || algorithm.rfind("GD_", 0) == 0;
    };
    s.budget = MultiStartBudget;
    s.run = [](const BackendRun& run, OptimResult* r) {
      return RunStarts(
          run, "nlopt:" + run.argument,
          [&](const std::vector<double>& y0, std::size_t* it) {
            return RunNlopt(run.t, y0, *run.o, run.argument, it);
          },
          r);
    };
    return s;
  }();
  return b;
}

}  // namespace optim_internal

bool NloptHandlesInequalities(const std::string& algorithm) {
  return optim_internal::HandlesInequalities(nlopt_algorithm_from_string(algorithm.c_str()));
}

NloptOutcome RunNloptBackend(const NloptProblem& problem, const NloptSettings& settings,
                             std::vector<double>* y) {
  using optim_internal::BackendData;
  const std::string& algorithm = settings.algorithm;
  optim_internal::CheckNloptAlgorithm(algorithm);
  const nlopt_algorithm a = nlopt_algorithm_from_string(algorithm.c_str());
  const unsigned n = static_cast<unsigned>(problem.lower.size());
  const unsigned m = static_cast<unsigned>(problem.num_constraints);
  const bool native = optim_internal::HandlesInequalities(a);
  const bool wrap = m > 0 && !native && settings.auglag_for_constraints;
  const bool constrain = m > 0 && (native || wrap);
  BackendData data;
  data.problem = &problem;
  // The stochastic algorithms (GN_ISRES, GN_CRS2_LM, MLSL, ESCH, STOGO_RAND) seed from the
  // clock unless told: seed them, so a rerun (and a killed run's replay from a cache or a
  // store) takes the same path. Only them: NLopt's generator is shared by the thread, and a
  // caller's own stochastic search around this one keeps its stream.
  for (const char* r : {"ISRES", "CRS", "MLSL", "ESCH", "STOGO_RAND"})
    if (algorithm.find(r) != std::string::npos) {
      nlopt::srand(settings.seed);
      break;
    }
  nlopt::opt sub(static_cast<nlopt::algorithm>(a), n);
  nlopt::opt outer(wrap ? nlopt::AUGLAG : static_cast<nlopt::algorithm>(a), n);
  nlopt::opt& opt = outer;
  const auto setup = [&](nlopt::opt& x) {
    x.set_lower_bounds(problem.lower);
    x.set_upper_bounds(problem.upper);
    x.set_ftol_rel(settings.ftol_rel);
    x.set_xtol_rel(settings.xtol_rel);
    x.set_maxeval(static_cast<int>(settings.max_evaluations));
  };
  setup(outer);
  if (!settings.initial_step.empty()) (wrap ? sub : outer).set_initial_step(settings.initial_step);
  if (wrap) {
    setup(sub);
    outer.set_local_optimizer(sub);
  }
  outer.set_min_objective(optim_internal::BackendObjective, &data);
  if (constrain)
    outer.add_inequality_mconstraint(optim_internal::BackendConstraints, &data,
                                     std::vector<double>(m, settings.constraint_tol));
  double f = 0.0;
  std::string status;
  // NLopt 2.7.1's AUGLAG(BOBYQA) can stop with "invalid argument" in mid-run, from a start
  // inside the bounds (seen on the generated 2->1 kick-down problems after ~100 evaluations:
  // the subsidiary BOBYQA restarted next to a bound with its default step). Then go on once
  // from where it stopped with an explicit step of 5 % of each range; a start NLopt refuses
  // outright (no evaluation yet) is the caller's error.
  for (int attempt = 0;; ++attempt) {
    try {
      status = optim_internal::ResultName(opt.optimize(*y, f));
    } catch (const nlopt::forced_stop&) {
      status = settings.forced_stop_status;
    } catch (const nlopt::roundoff_limited&) {
      status = "ROUNDOFF_LIMITED";  // COBYLA after reaching the optimum (TOOLCHAIN.md)
    } catch (const std::invalid_argument& e) {
      if (data.calls == 0 || attempt > 0) throw InputError("nlopt:" + algorithm + ": " + e.what());
      std::vector<double> dy(n);
      for (unsigned i = 0; i < n; ++i) {
        (*y)[i] = std::min(problem.upper[i], std::max(problem.lower[i], (*y)[i]));
        dy[i] = 0.05 * (problem.upper[i] - problem.lower[i]);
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
  return {(wrap ? "AUGLAG(" + algorithm + "): " : "") + status, data.calls};
}

std::vector<std::string> NloptAlgorithmNames() {
  // The ones that fit: bound-constrained, no equality-only or Hessian-based algorithms.
  return {"LN_BOBYQA", "LN_COBYLA", "LN_NELDERMEAD", "LN_SBPLX", "LN_NEWUOA_BOUND",
          "LD_SLSQP",  "LD_MMA",    "LD_CCSAQ",      "LD_LBFGS", "GN_ISRES",
          "GN_DIRECT_L", "GN_DIRECT", "GN_CRS2_LM",  "GN_ESCH", "GN_ORIG_DIRECT_L"};
}

}  // namespace wedgeshift
