// Ipopt (interior point, MUMPS) on the NlpProblem: the Tracker's gradients of f and of every
// constraint (exact where the problem has them, else one parallel batch of 2n central-difference
// points per gradient), a limited-memory
// quasi-Newton Hessian, bounds on the scaled variables. Ipopt 3.11 has no get_curr_iterate():
// the iterates are followed through the evaluations (the Tracker keeps the best feasible).
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <cmath>
#include <mutex>
#include <cstdarg>
#include <cstdio>
#include <sstream>

#include "core/common/error.h"
#include "optim/solver_backend.h"
#include "optim/solver_internal.h"

namespace wedgeshift {
namespace optim_internal {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// The Ipopt lock (RunIpopt) released while one of our callbacks runs: Ipopt is then not in
// MUMPS on this thread (it waits for the callback), so another thread's Ipopt may run its
// linear algebra meanwhile, while every call into Ipopt and MUMPS stays serialised. Without
// this two of auto's basins (or two problems of a batch) waited for each other's whole Ipopt
// stage, simulations included.
class Unlocked {
 public:
  explicit Unlocked(std::unique_lock<std::mutex>* lock) : lock_(lock) { lock_->unlock(); }
  ~Unlocked() { lock_->lock(); }
  Unlocked(const Unlocked&) = delete;
  Unlocked& operator=(const Unlocked&) = delete;

 private:
  std::unique_lock<std::mutex>* lock_;
};

class Tnlp : public Ipopt::TNLP {
 public:
  Tnlp(Tracker* t, std::vector<double> y0, std::vector<double> lo, std::vector<double> hi,
       std::unique_lock<std::mutex>* lock)
      : t_(t), y0_(std::move(y0)), lo_(std::move(lo)), hi_(std::move(hi)), lock_(lock) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(t_->n());
    m = static_cast<Index>(t_->m());
    nnz_jac_g = n * m;  // dense
    nnz_h_lag = 0;      // limited-memory Hessian
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = lo_[i];
      x_u[i] = hi_[i];
    }
    for (Index j = 0; j < m; ++j) {
      g_l[j] = -2e19;  // Ipopt's -infinity (nlp_lower_bound_inf = -1e19)
      g_u[j] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index,
                          bool, Number*) override {
    if (init_x)
      for (Index i = 0; i < n; ++i) x[i] = y0_[i];
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    const Unlocked unlocked(lock_);
    if (!t_->budget_left()) return false;
    const PointValue& v = t_->Value(x);
    if (!v.ok) return false;  // Ipopt cuts the step back
    obj = v.f;
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    const Unlocked unlocked(lock_);
    if (!Grad(x)) return false;
    for (Index i = 0; i < n; ++i) grad[i] = df_[i];
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    const Unlocked unlocked(lock_);
    // The budget holds here too: Ipopt's restoration phase evaluates only g (it had run past
    // max_evaluations, e.g. 136 evaluations for a cap of 80 on a toy problem).
    if (!t_->budget_left() && !t_->Known(x)) return false;
    const PointValue& v = t_->Value(x);
    if (!v.ok) return false;
    for (Index j = 0; j < m; ++j) g[j] = v.g[j];
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      Index k = 0;
      for (Index j = 0; j < m; ++j)
        for (Index i = 0; i < n; ++i, ++k) {
          iRow[k] = j;
          jCol[k] = i;
        }
      return true;
    }
    const Unlocked unlocked(lock_);
    if (!Grad(x)) return false;
    for (Index k = 0; k < n * m; ++k) values[k] = dg_[k];
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    const Unlocked unlocked(lock_);  // Iterate() reports progress
    iterations_ = static_cast<std::size_t>(iter);
    if (!last_.empty()) t_->Iterate(last_.data(), iterations_);
    return t_->budget_left();  // false: stop (budget spent)
  }
  void finalize_solution(Ipopt::SolverReturn, Index, const Number*, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {}

  std::size_t iterations() const { return iterations_; }

 private:
  bool Grad(const Number* x) {
    const std::vector<double> y(x, x + t_->n());
    if (y == grad_at_ && grad_ok_) return true;
    last_ = y;  // the gradient is asked at each accepted iterate
    grad_at_ = y;
    grad_ok_ = t_->budget_left() && t_->Gradients(x, &df_, &dg_);
    return grad_ok_;
  }

  Tracker* t_;
  std::vector<double> y0_, lo_, hi_;
  std::vector<double> grad_at_, last_, df_, dg_;
  bool grad_ok_ = false;
  std::size_t iterations_ = 0;
  std::unique_lock<std::mutex>* lock_;
};

std::string StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop (evaluation budget)";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    default: return "Ipopt_status_" + std::to_string(static_cast<int>(s));
  }
}

}  // namespace

std::string RunIpopt(Tracker* t, const std::vector<double>& y0, const OptimOptions& o,
                     std::size_t* iterations, std::string* checker_output,
                     const std::vector<double>* ylo, const std::vector<double>* yhi) {
  // MUMPS (Ipopt's only linear solver here) keeps Fortran state and a global table of its
  // instances and is not thread-safe: one Ipopt application per process at a time, from its
  // creation to its destruction (the lock outlives `app`, declared after it). A lock around
  // OptimizeTNLP alone left the MUMPS instance's termination (in ~IpoptApplication) to race
  // with another thread's initialisation: the all-shifts batch aborted with "Instance Error 1
  // in DMUMPS_F77 ... MPI_ABORT called" on an idle machine. The callbacks release it while
  // they evaluate (Unlocked), so concurrent Ipopt runs (a batch's problems, auto's basins)
  // wait for each other only while Ipopt itself computes. The one deliberate static of optim/.
  static std::mutex ipopt_mutex;
  std::unique_lock<std::mutex> lock(ipopt_mutex);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", o.derivative_test ? 5 : 0);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", o.tol);
  app->Options()->SetNumericValue("acceptable_tol", 10 * o.tol);
  app->Options()->SetNumericValue("constr_viol_tol", o.constraint_tol);
  app->Options()->SetIntegerValue("max_iter", static_cast<int>(o.max_iterations));
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  // The point must stay within the bounds: the simulation is only defined there.
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetStringValue("honor_original_bounds", "yes");
  if (o.derivative_test) {
    app->Options()->SetStringValue("derivative_test", "first-order");
    app->Options()->SetNumericValue("derivative_test_perturbation", 1e-6);
    app->Options()->SetNumericValue("derivative_test_tol", 1e-4);
    app->Options()->SetIntegerValue("max_iter", 0);
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded)
    throw InputError("ipopt: could not initialise the solver");
  std::ostringstream checker;
  class Journal : public Ipopt::Journal {
   public:
    Journal(std::ostringstream* out) : Ipopt::Journal("checker", Ipopt::J_ITERSUMMARY), out_(out) {}
   protected:
    void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override {
      *out_ << str;
    }
    void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* fmt,
                    va_list ap) override {
      char buf[4096];
      vsnprintf(buf, sizeof buf, fmt, ap);
      *out_ << buf;
    }
    void FlushBufferImpl() override {}
   private:
    std::ostringstream* out_;
  };
  if (o.derivative_test) {
    // The console journal prints at print_level; keep the report for the caller instead.
    app->Jnlst()->DeleteAllJournals();
    Ipopt::SmartPtr<Ipopt::Journal> j = new Journal(&checker);
    j->SetAllPrintLevels(Ipopt::J_MOREDETAILED);
    app->Jnlst()->AddJournal(j);
  }
  Ipopt::SmartPtr<Tnlp> nlp = new Tnlp(t, y0, ylo ? *ylo : t->ylo(), yhi ? *yhi : t->yhi(), &lock);
  const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(nlp));
  *iterations = nlp->iterations();
  if (checker_output) *checker_output = checker.str();
  return StatusName(s);
}

// The back end `ipopt` (registered in solver_registry.cc): one run per start.
const SolverBackend& IpoptBackend() {
  static const SolverBackend b = [] {
    SolverBackend s;
    s.name = "ipopt";
    s.summary = "interior point, exact gradients where the problem has them";
    s.takes_gradients = [](const std::string&) { return true; };
    s.budget = MultiStartBudget;
    s.run = [](const BackendRun& run, OptimResult* r) {
      return RunStarts(
          run, "ipopt",
          [&](const std::vector<double>& y0, std::size_t* it) {
            return RunIpopt(run.t, y0, *run.o, it, &r->derivative_test_output);
          },
          r);
    };
    return s;
  }();
  return b;
}

}  // namespace optim_internal
}  // namespace wedgeshift
