#pragma once
// An OdeSystem whose RHS is written once, templated on the scalar (CRTP): the double
// instantiation is CVODE's f, the AutoDiff instantiation gives the exact dense Jacobian
// (no finite-difference columns, no hand-derived partials to keep in sync).
#include <algorithm>
#include <vector>

#include "core/common/autodiff.h"
#include "core/common/error.h"
#include "core/sim/ode_system.h"

namespace wedgeshift {

// Derived provides: int size() const; and
//   template <typename T> void Eval(double t, const T* x, T* xdot) const;
// Base: OdeSystem, or SensitivitySystem (core/sim/sensitivity_system.h) for a model that also
// gives parametric sensitivities; its RhsAD is the same Eval<AD>.
template <class Derived, class Base = OdeSystem>
class AutoDiffOdeSystem : public Base {
 public:
  void Rhs(double t, const double* x, double* xdot) override {
    self().template Eval<double>(t, x, xdot);
  }

  void Jacobian(double t, const double* x, double* J) override {
    const int n = self().size();
    const int m = n - self().num_quadratures();  // unknowns of the Newton system
    ad_x_.resize(n);
    ad_f_.resize(n);
    if (m <= kMaxStates) {  // one pass, every column seeded
      for (int i = 0; i < m; ++i) ad_x_[i] = AD(x[i], m, i);
      for (int i = m; i < n; ++i) ad_x_[i] = AD(x[i]);  // quadratures: constants
      self().template Eval<AD>(t, ad_x_.data(), ad_f_.data());
      for (int i = 0; i < m; ++i) {
        const auto& d = ad_f_[i].derivatives();
        for (int j = 0; j < m; ++j) J[j * m + i] = d.size() == m ? d(j) : 0.0;
      }
      return;
    }
    // More unknowns than the derivative vector holds: forward mode in chunks of kMaxStates
    // columns, the other states held constant (the same exact Jacobian, ⌈m/kMaxStates⌉ passes).
    // A constant carries a zero derivative vector of the chunk's length, not an empty one:
    // Eigen's AutoDiff sums of scaled operands (a·x + b·y) do not make an empty vector
    // coherent with a full one (a size mismatch, caught by the ASan build's Eigen asserts).
    for (int c0 = 0; c0 < m; c0 += kMaxStates) {
      const int nc = std::min(kMaxStates, m - c0);
      for (int i = 0; i < n; ++i)
        ad_x_[i] = (i >= c0 && i < c0 + nc) ? AD(x[i], nc, i - c0)
                                             : AD(x[i], DerivVector::Zero(nc));
      self().template Eval<AD>(t, ad_x_.data(), ad_f_.data());
      for (int i = 0; i < m; ++i) {
        const auto& d = ad_f_[i].derivatives();
        for (int j = 0; j < nc; ++j) J[(c0 + j) * m + i] = d.size() == nc ? d(j) : 0.0;
      }
    }
  }

 private:
  Derived& self() { return static_cast<Derived&>(*this); }
  std::vector<AD> ad_x_, ad_f_;  // sized once per model: no allocation per Jacobian
};

}  // namespace wedgeshift
