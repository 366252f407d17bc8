#pragma once
// The problem interface every solver of optim/ works on (Ipopt, NLopt, multi-start), and the
// toy problems of tests/optim use: minimise f(x) over lower <= x <= upper subject to
// g_j(x) <= 0. Points are evaluated in batches so that finite-difference stencils and
// space-filling samples run in parallel; a point that cannot be evaluated (the simulation
// failed, the shift did not complete, a set broke a table) comes back with ok = false and the
// reason: it is infeasible, never a number posing as a feasible value.
//
// Exact gradients (issue 7) are optional: a problem that can differentiate itself (the shift
// problem through CVODES forward sensitivities, core/sim/gradient.h) says so in HasGradients()
// and answers GradientMany(); the solvers then use them instead of central differences (option
// `gradients`, optim/solver.h). A point it cannot differentiate exactly (a metric that is not
// differentiable there, the sensitivity run failed) comes back with exact = false and the
// reason, and the solvers difference that point instead.
#include <cstddef>
#include <string>
#include <vector>

namespace wedgeshift {

struct PointValue {
  bool ok = false;
  std::string reason;      // why not ok (one line)
  double f = 0.0;          // objective (valid when ok)
  std::vector<double> g;   // constraints, feasible when <= 0 (valid when ok)
  double MaxViolation() const;  // max(0, g_j); +inf when !ok
};

// The value at a point and, when exact, its derivatives per unit of x (not of the scaled x the
// solvers see): df[i] = df/dx_i, dg[j * n + i] = dg_j/dx_i (m x n, row-major).
struct PointGradient {
  PointValue value;         // from the same run (ok = false: the point itself failed)
  bool exact = false;       // df, dg valid; false: difference this point instead
  std::string reason;       // why not exact (one line), e.g. a metric not differentiable there
  std::vector<double> df;   // n
  std::vector<double> dg;   // m x n
  // Which rows hold a derivative (1 + m: f, then each g_j), also when !exact (diagnostics,
  // tests); empty: every row as `exact` says. The solvers use a point only when exact.
  std::vector<bool> rows_exact;
};

class NlpProblem {
 public:
  virtual ~NlpProblem() = default;
  virtual std::size_t num_variables() const = 0;
  virtual std::vector<std::string> variable_names() const = 0;
  virtual std::vector<std::string> constraint_names() const = 0;
  virtual std::vector<double> lower() const = 0;
  virtual std::vector<double> upper() const = 0;
  virtual std::vector<double> initial() const = 0;
  // Typical size of each variable: the solvers work on x / scale.
  virtual std::vector<double> scale() const = 0;
  // Evaluates every point (in parallel where the problem can); results in input order.
  virtual std::vector<PointValue> EvaluateMany(const std::vector<std::vector<double>>& xs) = 0;
  std::size_t num_constraints() const { return constraint_names().size(); }
  // How many threads may call EvaluateMany / GradientMany at once (each then gets a share of
  // the problem's workers): auto polishes that many basins in parallel. 1: calls must not
  // overlap (the default; a problem with shared unguarded state).
  virtual std::size_t concurrency() const { return 1; }
  // x projected onto the problem's simple constraints, so a start point (a space-filling
  // sample, a multi-start point, a user's initial value) is one the solvers accept: the
  // default clamps to the bounds; the shift problem also restores the knot order.
  virtual std::vector<double> Repair(const std::vector<double>& x) const;

  // Exact gradients: true when GradientMany() can answer (then it is called instead of 2n
  // finite-difference evaluations per gradient). Each point of GradientMany costs the problem
  // about one evaluation (one sensitivity run per operating point for the shift problem).
  virtual bool HasGradients() const { return false; }
  // Results in input order. Default: every point not exact ("no exact gradients").
  virtual std::vector<PointGradient> GradientMany(const std::vector<std::vector<double>>& xs);
};

}  // namespace wedgeshift
