#pragma once
// The problem interface every solver of optim/ works on (Ipopt, NLopt, multi-start), and the
// toy problems of tests/optim use: minimise f(x) over lower <= x <= upper subject to
// g_j(x) <= 0. Points are evaluated in batches so that finite-difference stencils and
// space-filling samples run in parallel; a point that cannot be evaluated (the simulation
// failed, the shift did not complete, a set broke a table) comes back with ok = false and the
// reason: it is infeasible, never a number posing as a feasible value.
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
};

}  // namespace wedgeshift
