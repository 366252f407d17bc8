// The solver back-end registry (optim/solver_backend.h): the name check's exact messages built
// from the registered back ends, every registered name reaching its back end through
// Optimise(), the gradient question, and the docs that must list the registry's names.
#include "optim/solver_backend.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "optim/nlopt_solver.h"
#include "optim/solver.h"
#include "tests/optim/toy_problems.h"

namespace wedgeshift {
namespace {

using optim_internal::SolverBackend;
using optim_internal::SolverBackends;

std::string MessageOf(const std::string& solver, bool allow_auto = true) {
  try {
    CheckSolverNameAt("p.yaml: solver.name", solver, allow_auto);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string ReadSource(const std::string& rel) {
  std::ifstream in(std::string(WEDGESHIFT_SOURCE_DIR) + "/" + rel);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SolverRegistry, TheRegisteredBackEnds) {
  std::vector<std::string> names;
  for (const SolverBackend* b : SolverBackends()) names.push_back(b->name);
  EXPECT_EQ(names, (std::vector<std::string>{"auto", "ipopt", "nlopt:"}));
  for (const SolverBackend* b : SolverBackends()) {
    EXPECT_TRUE(b->run) << b->name;
    EXPECT_TRUE(b->takes_gradients) << b->name;
    EXPECT_FALSE(b->summary.empty()) << b->name;
  }
}

// The unknown-name message lists what is registered, in registry order, as one line.
TEST(SolverRegistry, UnknownNameListsTheRegisteredOnes) {
  EXPECT_EQ(MessageOf("cobyla"),
            "p.yaml: solver.name: 'cobyla' is not a solver; allowed: auto, ipopt, "
            "nlopt:<ALGORITHM> (e.g. nlopt:LN_BOBYQA)");
  EXPECT_EQ(MessageOf("auto", /*allow_auto=*/false),
            "p.yaml: solver.name: 'auto' is not a solver; allowed: ipopt, nlopt:<ALGORITHM> "
            "(e.g. nlopt:LN_BOBYQA)");
  // A family's prefix alone, or a name that only starts like a plain one.
  EXPECT_EQ(MessageOf("ipopt2").rfind("p.yaml: solver.name: 'ipopt2' is not a solver; allowed: ", 0), 0u);
  std::string all;
  for (const std::string& a : NloptAlgorithmNames()) all += (all.empty() ? "" : ", ") + a;
  EXPECT_EQ(MessageOf("nlopt:"),
            "p.yaml: solver.name: 'nlopt:' is not a solver: unknown NLopt algorithm; allowed: " +
                all);
  EXPECT_EQ(MessageOf("nlopt:LN_COBYLAA"),
            "p.yaml: solver.name: 'nlopt:LN_COBYLAA' is not a solver: unknown NLopt algorithm "
            "(did you mean LN_COBYLA?); allowed: " + all);
  EXPECT_EQ(MessageOf("nlopt:LN_COBYLAA").find('\n'), std::string::npos);
}

// SolverNames() is what the check accepts: every back end, every family argument.
TEST(SolverRegistry, EveryNameIsAccepted) {
  const std::vector<std::string> names = SolverNames();
  std::size_t expected = 0;
  for (const SolverBackend* b : SolverBackends()) expected += b->arguments ? b->arguments().size() : 1;
  EXPECT_EQ(names.size(), expected);
  EXPECT_EQ(names.size(), 2 + NloptAlgorithmNames().size());  // today: auto, ipopt, nlopt:*
  for (const std::string& n : names) EXPECT_EQ(MessageOf(n), "no error") << n;
  for (const std::string& n : SolverNames(/*nested_only=*/true)) {
    EXPECT_NE(n, "auto");
    EXPECT_EQ(MessageOf(n, /*allow_auto=*/false), "no error") << n;
  }
}

// Every registered name reaches its own back end through Optimise() on the toy disc (optimum
// (0.5, 1.5), f = 0.5): the stage methods name it, and the back end's answer is feasible.
TEST(SolverRegistry, EveryNameReachesItsBackEnd) {
  for (const std::string& name : SolverNames()) {
    toy::Disc disc(/*constrained=*/true, 1e9, 2.0, /*gradients=*/true);
    OptimOptions o;
    o.solver = name;
    o.max_evaluations = 60;
    o.samples = 8;
    o.starts = name == "auto" ? 2 : 1;
    const OptimResult r = Optimise(&disc, o);
    EXPECT_EQ(r.solver, name);
    ASSERT_FALSE(r.stages.empty()) << name;
    EXPECT_TRUE(r.feasible) << name << ": " << r.status;
    if (name == "auto") {
      EXPECT_EQ(r.stages.front().name, "sample") << name;
    } else {
      EXPECT_EQ(r.stages.front().method, name);
      EXPECT_EQ(r.stages.front().name, "start");
    }
  }
}

TEST(SolverRegistry, WhichSolversTakeGradients) {
  EXPECT_FALSE(SolverTakesGradients("auto"));
  EXPECT_TRUE(SolverTakesGradients("ipopt"));
  EXPECT_TRUE(SolverTakesGradients("nlopt:LD_SLSQP"));
  EXPECT_FALSE(SolverTakesGradients("nlopt:LN_BOBYQA"));
  EXPECT_FALSE(SolverTakesGradients("nonsense"));
}

// The ETA's total: per start for ipopt and nlopt:, per basin plus the samples for auto (the
// formula optimise_job.cc had before the registry).
TEST(SolverRegistry, BudgetAndNoteWithoutGradients) {
  OptimOptions o;
  o.max_evaluations = 100;
  o.solver = "ipopt";
  EXPECT_EQ(SolverBudget(o, 3), 100u);
  o.starts = 4;
  o.solver = "nlopt:LN_COBYLA";
  EXPECT_EQ(SolverBudget(o, 3), 400u);
  o.solver = "auto";
  EXPECT_EQ(SolverBudget(o, 3), 400u + kAutoSamplesPerVariable * 3);
  o.starts = 0;
  o.samples = 7;
  EXPECT_EQ(SolverBudget(o, 3), 100u * kAutoBasins + 7);
  EXPECT_NE(SolverNoteWithoutGradients("auto").find("skips its exact-gradient (ipopt) stage"),
            std::string::npos);
  EXPECT_EQ(SolverNoteWithoutGradients("ipopt"), "");
  for (const SolverBackend* b : SolverBackends()) EXPECT_TRUE(b->budget) << b->name;
}

// The help text of --solver and solver.name names every back end and every NLopt algorithm.
TEST(SolverRegistry, HelpListsEveryBackEnd) {
  const std::string help = SolverNamesHelp();
  EXPECT_EQ(help.rfind("auto (", 0), 0u) << help;
  EXPECT_NE(help.find(", ipopt ("), std::string::npos) << help;
  EXPECT_NE(help.find(" or nlopt:<ALGORITHM> ("), std::string::npos) << help;
  for (const std::string& a : NloptAlgorithmNames()) EXPECT_NE(help.find(a), std::string::npos) << a;
  EXPECT_EQ(SolverNamesHelp(true).find("auto"), std::string::npos);
}

// The docs list the registry: the key tables (generated by docs/scripts/gen_keys.sh and
// compared by .ci/docs) carry the registry's help for solver.name and solver.inner, and the
// optimise page's synopsis names every back end in registry order.
TEST(SolverRegistry, DocsListTheRegisteredNames) {
  EXPECT_NE(ReadSource("docs/keys/problem.md").find("| `solver.name` | text |  | `auto` | no | " +
                                                    SolverNamesHelp() + " |"),
            std::string::npos)
      << "regenerate with: bash docs/scripts/gen_keys.sh";
  EXPECT_NE(ReadSource("docs/keys/design.md").find(SolverNamesHelp(/*nested_only=*/true) + " |"),
            std::string::npos)
      << "regenerate with: bash docs/scripts/gen_keys.sh";
  std::string synopsis = "--solver ";
  for (const SolverBackend* b : SolverBackends()) {
    std::string written = b->pattern.empty() ? b->name : b->pattern;
    for (const char c : {'<', '>'})
      written.erase(std::remove(written.begin(), written.end(), c), written.end());
    synopsis += (b == SolverBackends().front() ? "" : " | ") + written;
  }
  EXPECT_NE(ReadSource("docs/commands/optimise.md").find("[" + synopsis + "]"), std::string::npos)
      << synopsis;
}

}  // namespace
}  // namespace wedgeshift
