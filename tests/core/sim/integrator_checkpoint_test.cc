// IntegrateCheckpoint (core/sim/cvode_integrator.h): a run saved at a root and resumed is the
// run continued, bit for bit — every sample, the final state and quadrature, the counters —
// with an input that differs only after the saved root, because the switch there restarts
// CVODE. The shipped powertrain scenarios' property (rows, events, metrics) is
// tests/optim/launch_snapshot_test.cc (it needs the YAML loader).
#include "core/sim/cvode_integrator.h"

#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/error.h"

namespace wedgeshift {
namespace {

// ẋ = −k x + u, q̇ = x² (a quadrature); u = 1 until the command root t − t_cmd, then
// u = u_after (what a "calibration" sets); k doubles when x rises through 0.4 (a mode the run
// carries across the command, switched before it).
class CommandedDecay : public OdeSystem {
 public:
  explicit CommandedDecay(double u_after) : u_after_(u_after) {}
  int size() const override { return 2; }
  int num_quadratures() const override { return 1; }
  void Rhs(double t, const double* x, double* f) override {
    f[0] = -k * x[0] + (commanded ? u_after_ + 0.3 * (t - 2.0) : 1.0);
    f[1] = x[0] * x[0];
  }
  void Jacobian(double, const double*, double* J) override { J[0] = -k; }
  void StateScales(double* s) const override { s[0] = s[1] = 1.0; }
  int num_roots() const override { return 2; }
  void Roots(double t, const double* x, double* g) override {
    g[0] = commanded ? 1.0 : t - 2.0;  // the command at t = 2
    g[1] = x[0] - 0.4;
  }
  bool OnRoots(double, double*, const int* dirs) override {
    if (dirs[0] > 0) commanded = true;
    if (dirs[1] > 0) k *= 2.0;
    return false;
  }
  bool InputsContinuousInTime() const override { return false; }
  bool commanded = false;
  double k = 1.0;

 private:
  double u_after_;
};

struct Row {
  double t, x;
};

bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(IntegratorCheckpoint, ResumedRunIsTheContinuedRunBitForBit) {
  SolverOptions opt;
  const std::vector<double> breakpoints{0.5, 3.0};
  // The saving run (u_after = 0.2), stopped at the command root.
  CommandedDecay base(0.2);
  IntegratorSnapshot snap;
  bool saved = false;
  double k_at_snap = 0.0;
  IntegrateCheckpoint save;
  save.save_here = [](double, const int* dirs) { return dirs[0] > 0; };
  save.saved = [&](IntegratorSnapshot&& s) {
    snap = std::move(s);
    saved = true;
    k_at_snap = base.k;
  };
  std::vector<double> x0{0.0, 0.0}, xb = x0;
  SolverStats sb;
  Integrate(base, 0.0, 4.0, xb, opt, 0.01, breakpoints, nullptr, &sb, save);
  ASSERT_TRUE(saved);
  EXPECT_NEAR(snap.at.t, 2.0, 1e-9);
  EXPECT_EQ(k_at_snap, 2.0);  // x rose through 0.4 before the command
  EXPECT_GT(snap.stats.steps, 0);
  for (double u_after : {0.2, 0.9, -0.5}) {
    SCOPED_TRACE(u_after);
    CommandedDecay full(u_after), resumed(u_after);
    std::vector<Row> rf, rr;
    std::vector<double> xf = x0, xr = x0;
    SolverStats sf, sr;
    Integrate(full, 0.0, 4.0, xf, opt, 0.01, breakpoints,
              [&](double t, const double* y) { rf.push_back({t, y[0]}); }, &sf);
    resumed.k = k_at_snap;  // the system's own mode, as a Model's RestoreRunState
    IntegrateCheckpoint from;
    from.resume = &snap;
    Integrate(resumed, 0.0, 4.0, xr, opt, 0.01, breakpoints,
              [&](double t, const double* y) { rr.push_back({t, y[0]}); }, &sr, from);
    // The resumed run emits the rows from the snapshot on; they are the full run's last ones.
    ASSERT_LT(rr.size(), rf.size());
    ASSERT_GT(rr.size(), 150u);
    const std::size_t off = rf.size() - rr.size();
    EXPECT_LT(rf[off - 1].t, snap.at.t);
    for (std::size_t i = 0; i < rr.size(); ++i) {
      ASSERT_TRUE(Same(rf[off + i].t, rr[i].t)) << i;
      ASSERT_TRUE(Same(rf[off + i].x, rr[i].x)) << "t = " << rr[i].t;
    }
    EXPECT_TRUE(Same(xf[0], xr[0]));
    EXPECT_TRUE(Same(xf[1], xr[1]));  // the quadrature, across the snapshot
    EXPECT_EQ(sf.steps, sr.steps);
    EXPECT_EQ(sf.rhs_evals, sr.rhs_evals);
    EXPECT_EQ(sf.root_evals, sr.root_evals);
    EXPECT_EQ(sf.events, sr.events);
    EXPECT_EQ(sf.restarts, sr.restarts);
  }
}

TEST(IntegratorCheckpoint, OtherStopsAreRefused) {
  SolverOptions opt;
  CommandedDecay base(0.2);
  IntegratorSnapshot snap;
  IntegrateCheckpoint save;
  save.save_here = [](double, const int* dirs) { return dirs[0] > 0; };
  save.saved = [&](IntegratorSnapshot&& s) { snap = std::move(s); };
  std::vector<double> x{0.0, 0.0};
  SolverStats st;
  Integrate(base, 0.0, 4.0, x, opt, 0.01, {0.5, 3.0}, nullptr, &st, save);
  CommandedDecay other(0.2);
  IntegrateCheckpoint from;
  from.resume = &snap;
  x = {0.0, 0.0};
  EXPECT_THROW(Integrate(other, 0.0, 4.0, x, opt, 0.01, {0.5, 3.5}, nullptr, &st, from),
               SimulationError);
}

}  // namespace
}  // namespace wedgeshift
