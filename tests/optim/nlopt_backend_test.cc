// The one NLopt back end (optim/nlopt_solver.h) that optim's nlopt:ALGORITHM and design's
// outer stages share: analytic optima, the constraint handling either way, the seed, the
// forced stop and the name check.
#include "optim/nlopt_solver.h"

#include <gtest/gtest.h>
#include <nlopt.hpp>

#include <cmath>
#include <vector>

#include "core/common/error.h"
#include "optim/solver.h"

namespace wedgeshift {
namespace {

// min (y0 − 0.3)² + (y1 − 0.7)² s.t. y0 + y1 − 0.8 <= 0 on [0, 1]²: the projection of
// (0.3, 0.7) onto the line y0 + y1 = 0.8 is (0.2, 0.6), f* = 0.02.
NloptProblem Projection() {
  NloptProblem p;
  p.lower = {0.0, 0.0};
  p.upper = {1.0, 1.0};
  p.num_constraints = 1;
  p.objective = [](const double* y, double*) {
    return (y[0] - 0.3) * (y[0] - 0.3) + (y[1] - 0.7) * (y[1] - 0.7);
  };
  p.constraints = [](const double* y, double* g, double*) { g[0] = y[0] + y[1] - 0.8; };
  return p;
}

NloptSettings Settings(const char* algorithm) {
  NloptSettings s;
  s.algorithm = algorithm;
  s.max_evaluations = 2000;
  s.xtol_rel = 1e-8;
  return s;
}

TEST(NloptBackend, CobylaFindsTheConstrainedOptimumWithItsOwnConstraints) {
  std::vector<double> y = {0.9, 0.1};
  const NloptOutcome out = RunNloptBackend(Projection(), Settings("LN_COBYLA"), &y);
  EXPECT_EQ(out.status.find("AUGLAG"), std::string::npos) << out.status;
  EXPECT_GT(out.calls, 0u);
  EXPECT_NEAR(y[0], 0.2, 1e-4);
  EXPECT_NEAR(y[1], 0.6, 1e-4);
}

TEST(NloptBackend, BobyqaRunsInsideAuglagOrLeavesTheConstraintsToTheCaller) {
  EXPECT_TRUE(NloptHandlesInequalities("LN_COBYLA"));
  EXPECT_TRUE(NloptHandlesInequalities("GN_ISRES"));
  EXPECT_FALSE(NloptHandlesInequalities("LN_BOBYQA"));
  EXPECT_FALSE(NloptHandlesInequalities("GN_DIRECT_L"));

  std::vector<double> y = {0.9, 0.1};
  const NloptOutcome wrapped = RunNloptBackend(Projection(), Settings("LN_BOBYQA"), &y);
  EXPECT_EQ(wrapped.status.rfind("AUGLAG(LN_BOBYQA): ", 0), 0u) << wrapped.status;
  EXPECT_NEAR(y[0] + y[1], 0.8, 1e-3);  // the constraint is active at the optimum

  NloptSettings s = Settings("LN_BOBYQA");
  s.auglag_for_constraints = false;  // NLopt sees no constraint: the free optimum (0.3, 0.7)
  y = {0.9, 0.1};
  const NloptOutcome free = RunNloptBackend(Projection(), s, &y);
  EXPECT_EQ(free.status.find("AUGLAG"), std::string::npos) << free.status;
  EXPECT_NEAR(y[0], 0.3, 1e-4);
  EXPECT_NEAR(y[1], 0.7, 1e-4);
}

TEST(NloptBackend, AStochasticAlgorithmRepeatsItsPathFromTheSeed) {
  auto run = [](unsigned seed) {
    NloptSettings s = Settings("GN_ISRES");
    s.max_evaluations = 300;
    s.seed = seed;
    std::vector<double> y = {0.5, 0.5};
    RunNloptBackend(Projection(), s, &y);
    return y;
  };
  const std::vector<double> a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(NloptBackend, AForcedStopEndsTheRunWithTheCallersStatusAndTheNameIsChecked) {
  NloptProblem p = Projection();
  int calls = 0;
  const auto f = p.objective;
  p.objective = [&](const double* y, double* g) {
    if (++calls > 5) throw nlopt::forced_stop();
    return f(y, g);
  };
  NloptSettings s = Settings("LN_COBYLA");
  s.forced_stop_status = "MAXEVAL_REACHED (evaluation budget)";
  std::vector<double> y = {0.9, 0.1};
  const NloptOutcome out = RunNloptBackend(p, s, &y);
  EXPECT_EQ(out.status, "MAXEVAL_REACHED (evaluation budget)");
  EXPECT_EQ(out.calls, 5u);

  s.algorithm = "LN_BOBYQQA";
  try {
    RunNloptBackend(Projection(), s, &y);
    FAIL() << "no error for an unknown algorithm";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown NLopt algorithm"), std::string::npos) << e.what();
  }
}

// The one solver-name check of the files (optimise's solver.name, a design's solver.inner, a
// study's calibration solver).
TEST(SolverName, OneCheckForEveryFile) {
  EXPECT_NO_THROW(CheckSolverNameAt("p.yaml: solver.name", "auto"));
  EXPECT_NO_THROW(CheckSolverNameAt("p.yaml: solver.name", "ipopt"));
  EXPECT_NO_THROW(CheckSolverNameAt("p.yaml: solver.name", "nlopt:LN_COBYLA"));
  auto message = [](const std::string& solver, bool allow_auto) {
    try {
      CheckSolverNameAt("d.yaml: solver.inner", solver, allow_auto);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("auto", false),
            "d.yaml: solver.inner: 'auto' is not a solver; allowed: ipopt, nlopt:<ALGORITHM> "
            "(e.g. nlopt:LN_BOBYQA)");
  EXPECT_EQ(message("cobyla", true),
            "d.yaml: solver.inner: 'cobyla' is not a solver; allowed: auto, ipopt, "
            "nlopt:<ALGORITHM> (e.g. nlopt:LN_BOBYQA)");
  const std::string bad = message("nlopt:LN_BOBYQAX", true);
  EXPECT_EQ(bad.rfind("d.yaml: solver.inner: 'nlopt:LN_BOBYQAX' is not a solver: unknown NLopt "
                      "algorithm (did you mean LN_BOBYQA?); allowed: LN_BOBYQA, ", 0), 0u)
      << bad;
}

}  // namespace
}  // namespace wedgeshift
