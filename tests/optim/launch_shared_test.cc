// Sharing the launch (optim/launch_snapshot.h): which problems share it, and that a shared
// launch changes no value — every evaluation from the snapshot equals the objective computed
// from the point's full run, bit for bit, on one lane and on two.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "optim/launch_snapshot.h"
#include "optim/shift_problem.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = fs::path(WEDGESHIFT_SOURCE_DIR);

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(LaunchShared, OnlyShiftPhaseDurationsAndProfileKnotsShareTheLaunch) {
  EXPECT_EQ(LaunchNotSharedReason({"powertrain.shift.phases.torque.duration_s",
                                   "powertrain.shift.phases.torque.oncoming_force.F_n_N[1]",
                                   "powertrain.shift.phases.inertia.oncoming_force.time_s[1]",
                                   "powertrain.shift.phases[2].offgoing_current.current_A[0]",
                                   "powertrain.shift.phases.fill.oncoming_pressure.pressure_bar.1"}),
            "");
  for (const std::string& p :
       {"powertrain.shift.command_time_s", "powertrain.shift.time_limit_s",
        "powertrain.throttle.throttle_pct[1]", "powertrain.wedge_actuators[0].current",
        "powertrain.wedge_actuators.CB26.hardware.alpha_deg", "powertrain.converter.lambda[1]",
        "solver.rtol", "powertrain.shift.phases.torque.duration_s.x",
        "powertrain.shift.phases.torque.oncoming_force", "actuator.alpha_deg"}) {
    SCOPED_TRACE(p);
    const std::string why = LaunchNotSharedReason({"powertrain.shift.phases.torque.duration_s", p});
    EXPECT_NE(why.find(p), std::string::npos) << why;
  }
}

// The objective of operating point k's full run at x (ShiftProblem::EvaluateIn's sum).
double FullRunObjective(const ShiftProblem& p, const std::vector<double>& x) {
  double f = 0.0;
  for (std::size_t k = 0; k < p.num_points(); ++k) {
    const ShiftProblem::Detail d = p.DetailAt(x, k);
    EXPECT_TRUE(d.error.empty()) << d.error;
    for (const ObjectiveTerm& t : p.problem().objective)
      for (const Metric& m : d.metrics)
        if (m.key == t.metric) f += t.weight * m.value / t.reference;
  }
  return f;
}

void ExpectEvaluationsAreFullRuns(const std::string& file, double launch_time_s) {
  const std::string path = (kSource / "data/optim" / file).string();
  const ProblemFile pf = LoadProblemFile(path);
  std::vector<std::vector<double>> xs;
  {
    const ShiftProblem p(pf, path, 1);
    const std::vector<double> lo = p.lower(), hi = p.upper();
    xs.push_back(p.initial());
    for (double a : {0.3, 0.7}) {
      std::vector<double> x(lo.size());
      for (std::size_t i = 0; i < x.size(); ++i) x[i] = lo[i] + a * (hi[i] - lo[i]);
      xs.push_back(p.Repair(x));
    }
  }
  for (std::size_t jobs : {1, 2}) {
    SCOPED_TRACE(file + ", jobs " + std::to_string(jobs));
    ShiftProblem p(pf, path, jobs);
    ASSERT_TRUE(p.launch_shared()) << p.launch_not_shared_reason();
    EXPECT_EQ(p.launch_time_s(), launch_time_s);
    const std::vector<PointValue> v = p.EvaluateMany(xs);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      ASSERT_TRUE(v[i].ok) << v[i].reason;
      const double full = FullRunObjective(p, xs[i]);
      EXPECT_TRUE(SameBits(v[i].f, full)) << "point " << i << ": " << v[i].f << " vs " << full;
    }
  }
}

TEST(LaunchShared, DynoEvaluationsFromTheLaunchAreFullRuns) {
  ExpectEvaluationsAreFullRuns("upshift_1_2_15pct.yaml", 8.0);
}

TEST(LaunchShared, OperatingPointEvaluationsFromTheLaunchAreFullRuns) {
  ExpectEvaluationsAreFullRuns("upshift_1_2_30pct.yaml", 3.09);
}

TEST(LaunchShared, AVariableBeforeTheCommandMeansFullRuns) {
  const std::string path = (kSource / "data/optim/upshift_1_2_15pct.yaml").string();
  ProblemFile pf = LoadProblemFile(path);
  FreeVariable v;
  v.parameter = "powertrain.shift.command_time_s";
  v.lower = 7.5;
  v.upper = 8.5;
  pf.variables.push_back(v);
  ShiftProblem p(pf, path, 1);
  EXPECT_FALSE(p.launch_shared());
  EXPECT_NE(p.launch_not_shared_reason().find("powertrain.shift.command_time_s"),
            std::string::npos);
  std::vector<double> x = p.initial();
  x.back() = 7.8;  // the command moves: the full run sees it
  const std::vector<PointValue> r = p.EvaluateMany({x});
  ASSERT_TRUE(r[0].ok) << r[0].reason;
  EXPECT_TRUE(SameBits(r[0].f, FullRunObjective(p, x)));
}

}  // namespace
}  // namespace wedgeshift
