// `wedgeshift optimise` on a driveline (issue 25): the shipped two-speed EV 1->2 problem
// (data/optim/ev_two_speed_upshift_1_2.yaml: its dual wedges driven by the shift sequencer,
// the calibration's desired forces the variables) at a tiny budget improves on the shipped
// calibration and
// ends feasible, re-checked on a fresh simulation of DIR/scenario.yaml; the auto solver says
// that it skips its exact-gradient stage; a solver that takes exact gradients is refused before
// any simulation with a message naming the key; finite differences are taken.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/common/error.h"
#include "core/sim/simulate.h"
#include "io/progress.h"
#include "io/scenario_file.h"
#include "optim/optimise_job.h"
#include "optim/shift_problem.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
const std::string kProblem =
    std::string(WEDGESHIFT_SOURCE_DIR) + "/data/optim/ev_two_speed_upshift_1_2.yaml";

class DrivelineOptimise : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wedgeshift_driveline_optimise_" + std::to_string(::testing::UnitTest::GetInstance()
                                                                 ->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  ShiftOptimisationOptions Options(const std::string& sub) const {
    ShiftOptimisationOptions o;
    o.problem = kProblem;
    o.out_dir = (dir_ / sub).string();
    o.jobs = 1;
    o.max_evaluations = 40;
    o.starts = 1;
    o.samples = 10;
    o.fresh = true;
    return o;
  }
  fs::path dir_;
};

TEST_F(DrivelineOptimise, AutoAtATinyBudgetImprovesAndIsFeasible) {
  std::vector<std::string> said;
  JobObserver obs;
  obs.message = [&](const std::string& line) { said.push_back(line); };
  const ShiftOptimisationSummary s = RunShiftOptimisation(Options("auto"), obs);
  const OptimResult& r = s.result;
  ASSERT_TRUE(r.feasible) << r.infeasible_reason;
  EXPECT_LT(r.value.f, 0.95 * r.value0.f);  // the shipped calibration scores 3 (1 per term); 2.80 seen
  EXPECT_NEAR(r.value0.f, 3.0, 0.01);
  EXPECT_EQ(r.exact_gradients, 0u);
  EXPECT_EQ(r.gradients, "none");
  ASSERT_EQ(said.size(), 1u);
  EXPECT_EQ(said[0],
            "ev_two_speed_upshift_1_2: kind 'driveline' has no sensitivities (exact gradients: "
            "bench, powertrain): solver auto runs its sample, local and restart stages and skips "
            "its exact-gradient (ipopt) stage\n");
  bool ipopt_skipped = false;
  for (const StageResult& st : r.stages)
    if (st.name == "ipopt") ipopt_skipped = st.status == "skipped: the problem has no exact gradients";
  EXPECT_TRUE(ipopt_skipped);
  const nlohmann::json j = nlohmann::json::parse(s.summary_json);
  EXPECT_EQ(j["exact_gradients_unavailable"],
            "kind 'driveline' has no sensitivities (exact gradients: bench, powertrain)");
  // The answer re-simulated from the folder: the constraints hold and it is the value reported.
  EXPECT_TRUE(fs::exists(dir_ / "auto" / "calibration.yaml"));
  EXPECT_FALSE(fs::exists(dir_ / "auto" / "calibration.dcm"));  // no powertrain maps
  // calibration.yaml is the sequencer's shift file (driveline.shift.calibration).
  const std::string cal = [&] {
    std::ifstream in(dir_ / "auto" / "calibration.yaml");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  EXPECT_NE(cal.find("phases:"), std::string::npos) << cal;
  EXPECT_NE(cal.find("oncoming_force:"), std::string::npos) << cal;
  Scenario sc;
  LoadScenarioFile((dir_ / "auto" / "scenario.yaml").string(), &sc);
  const SimulateOutcome o = Simulate(sc);
  ASSERT_TRUE(o.ok()) << o.error;
  const SimResult& m = o.result;
  EXPECT_LE(m.MetricValue("shift.shift_time_s"), 0.3);
  EXPECT_LE(m.MetricValue("max.vehicle_shaft_torque_Nm"), 450.0);
  EXPECT_LE(m.MetricValue("shift.output_torque_dip_Nm"), 600.0);
  EXPECT_LE(m.MetricValue("shift.output_torque_overshoot_Nm"), 50.0);
  EXPECT_LE(m.MetricValue("shift.engine_flare_rpm"), 300.0);
  const double f = m.MetricValue("clutch.C2.friction_work_J") / 3270.0 +
                   m.MetricValue("shift.shift_time_s") / 0.2026 +
                   m.MetricValue("shift.jerk_rms_m_s3") / 13.32;
  EXPECT_NEAR(f, r.value.f, 1e-9 * r.value0.f);
}

std::string Refusal(ShiftOptimisationOptions o) {
  try {
    RunShiftOptimisation(o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(DrivelineOptimise, ExactGradientsAreRefusedNamingTheKey) {
  ShiftOptimisationOptions o = Options("ipopt");
  o.solver = "ipopt";
  EXPECT_EQ(Refusal(o), kProblem +
                            ": solver.gradients = exact: kind 'driveline' has no "
                            "sensitivities (exact gradients: bench, powertrain); ipopt cannot "
                            "have them: give gradients: finite_difference (--gradients "
                            "finite_difference) or solver auto");
  o.solver = "nlopt:LD_SLSQP";
  o.gradients = "exact";
  EXPECT_EQ(Refusal(o), "--gradients = exact: kind 'driveline' has no sensitivities (exact "
                        "gradients: bench, powertrain); nlopt:LD_SLSQP cannot have them: give "
                        "gradients: finite_difference (--gradients finite_difference) or solver "
                        "auto");
  EXPECT_FALSE(fs::exists(dir_ / "ipopt"));  // refused before the folder is made
  // With differences it runs (and gets somewhere from the shipped calibration).
  o.solver = "ipopt";
  o.gradients = "finite_difference";
  o.max_evaluations = 30;
  const ShiftOptimisationSummary s = RunShiftOptimisation(o);
  EXPECT_TRUE(s.result.feasible);
  EXPECT_LE(s.result.value.f, s.result.value0.f);
  EXPECT_GT(s.result.fd_gradients, 0u);
}

}  // namespace
}  // namespace wedgeshift
