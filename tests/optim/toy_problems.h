#pragma once
// Toy problems with known optima on the NlpProblem interface (optim/nlp.h), shared by the
// solver tests (toy_problems_test.cc) and the exact-gradient tests (exact_gradients_test.cc).
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "optim/nlp.h"

namespace wedgeshift {
namespace toy {

// min (x-1)^2 + (y-2)^2  s.t.  x + y <= limit,  0 <= x, y <= 3: with limit 2 the optimum is
// (0.5, 1.5), f = 0.5. fail_above: points with x above it cannot be evaluated (like a failed
// simulation). gradients: answers GradientMany exactly (not at a failing point).
class Disc : public NlpProblem {
 public:
  explicit Disc(bool constrained = true, double fail_above = 1e9, double limit = 2.0,
                bool gradients = false)
      : constrained_(constrained), fail_above_(fail_above), limit_(limit), gradients_(gradients) {}
  std::size_t num_variables() const override { return 2; }
  std::vector<std::string> variable_names() const override { return {"x", "y"}; }
  std::vector<std::string> constraint_names() const override {
    if (!constrained_) return {};
    return {"x + y <= " + std::to_string(limit_)};
  }
  std::vector<double> lower() const override { return {0.0, 0.0}; }
  std::vector<double> upper() const override { return {3.0, 3.0}; }
  std::vector<double> initial() const override { return {0.2, 0.3}; }
  std::vector<double> scale() const override { return {1.0, 2.0}; }
  std::vector<PointValue> EvaluateMany(const std::vector<std::vector<double>>& xs) override {
    std::vector<PointValue> out;
    for (const auto& x : xs) {
      ++evaluations;
      points.push_back(x);
      out.push_back(Value(x));
    }
    return out;
  }
  bool HasGradients() const override { return gradients_; }
  std::vector<PointGradient> GradientMany(const std::vector<std::vector<double>>& xs) override {
    if (!gradients_) return NlpProblem::GradientMany(xs);
    std::vector<PointGradient> out;
    for (const auto& x : xs) {
      PointGradient pg;
      pg.value = Value(x);
      pg.exact = pg.value.ok;
      if (!pg.exact) pg.reason = pg.value.reason;
      pg.df = {2 * (x[0] - 1), 2 * (x[1] - 2)};
      if (constrained_) pg.dg = {1.0, 1.0};
      out.push_back(pg);
    }
    return out;
  }
  std::size_t evaluations = 0;              // plain evaluations
  std::vector<std::vector<double>> points;  // every plainly evaluated point, in order

 private:
  PointValue Value(const std::vector<double>& x) const {
    PointValue v;
    if (x[0] > fail_above_) {
      v.reason = "x too large to evaluate";
      v.g.assign(num_constraints(), 0.0);
      return v;
    }
    v.ok = true;
    v.f = (x[0] - 1) * (x[0] - 1) + (x[1] - 2) * (x[1] - 2);
    if (constrained_) v.g = {x[0] + x[1] - limit_};
    return v;
  }
  bool constrained_;
  double fail_above_;
  double limit_;
  bool gradients_;
};

// A point that evaluated, with objective f.
inline PointValue Ok(double f) {
  PointValue v;
  v.ok = true;
  v.f = f;
  return v;
}

// An unconstrained problem in one variable x on [lo, hi] from x0 (scale 1).
class OneVariable : public NlpProblem {
 public:
  OneVariable(double lo, double hi, double x0, std::function<PointValue(double)> value)
      : lo_(lo), hi_(hi), x0_(x0), value_(std::move(value)) {}
  std::size_t num_variables() const override { return 1; }
  std::vector<std::string> variable_names() const override { return {"x"}; }
  std::vector<std::string> constraint_names() const override { return {}; }
  std::vector<double> lower() const override { return {lo_}; }
  std::vector<double> upper() const override { return {hi_}; }
  std::vector<double> initial() const override { return {x0_}; }
  std::vector<double> scale() const override { return {1.0}; }
  std::vector<PointValue> EvaluateMany(const std::vector<std::vector<double>>& xs) override {
    std::vector<PointValue> out;
    for (const auto& x : xs) out.push_back(value_(x[0]));
    return out;
  }

 private:
  double lo_, hi_, x0_;
  std::function<PointValue(double)> value_;
};

}  // namespace toy
}  // namespace wedgeshift
