// `wedgeshift gradient` as a user runs it (issue 7): JSON that opens without the tool, text
// output naming the non-differentiable metrics, one-line errors for bad names and kinds.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/test_support/cli_text.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = fs::path(WEDGESHIFT_SOURCE_DIR);

struct Out {
  int code = -1;
  std::string out, err;
};

Out RunCli(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / ("wedgeshift_gradient_cli_" +
                                                    std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path o = dir / "out.txt", e = dir / "err.txt";
  const std::string cmd = "cd " + cli_text::Quote(kSource.string()) + " && " +
                          cli_text::Quote(WEDGESHIFT_CLI) + " gradient " + args + " >" +
                          cli_text::Quote(o.string()) + " 2>" + cli_text::Quote(e.string());
  const int status = std::system(cmd.c_str());
  Out r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = cli_text::ReadText(o);
  r.err = cli_text::ReadText(e);
  fs::remove_all(dir);
  return r;
}

TEST(GradientCli, JsonHasValueGradientAndNotDifferentiableNotes) {
  const Out r = RunCli(
      "data/scenarios/f_bench_slope_a.yaml --set t_end_s=0.3 "
      "--wrt bench.actuator.alpha_deg,bench.current.time_s[1] "
      "--metrics event.contact.time_s,clutch.friction_work_J,events.count --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["metrics"].size(), 3u);
  const auto& contact = j["metrics"][0];
  EXPECT_EQ(contact["name"], "event.contact.time_s");
  EXPECT_TRUE(contact["differentiable"].get<bool>());
  // A steeper wedge reaches the kiss point S_wb0 = R tan α θ at a smaller θ: earlier contact.
  EXPECT_LT(contact["gradient"]["bench.actuator.alpha_deg"].get<double>(), 0.0);
  // A later end of the current ramp: later contact.
  EXPECT_GT(contact["gradient"]["bench.current.time_s[1]"].get<double>(), 0.0);
  const auto& count = j["metrics"][2];
  EXPECT_FALSE(count["differentiable"].get<bool>());
  EXPECT_FALSE(count.contains("gradient"));
  EXPECT_NE(count["note"].get<std::string>().find("count"), std::string::npos);
}

TEST(GradientCli, BadMetricParameterAndKindAreOneLineErrors) {
  Out r = RunCli("data/scenarios/f_bench_slope_a.yaml --wrt bench.actuator.alpha_deg "
                 "--metrics final.F_n");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("f_bench_slope_a.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("F_n_N"), std::string::npos) << r.err;
  EXPECT_EQ(cli_text::Lines(r.err).size(), 1u) << r.err;
  r = RunCli("data/scenarios/f_bench_slope_a.yaml --wrt bench.actuator.alpa_deg");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("alpha_deg"), std::string::npos) << r.err;
  r = RunCli("data/scenarios/a_shift_only_1_2.yaml --wrt powertrain.engine.J_e_kgm2 "
             "--metrics shift.shift_tme_s");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("shift.shift_time_s"), std::string::npos) << r.err;  // did you mean
  EXPECT_EQ(cli_text::Lines(r.err).size(), 1u) << r.err;
}

TEST(GradientCli, PowertrainShiftPrintsShiftMetricsAndNamesUnreadParameters) {
  // A whole 1->2 shift: the calibration optimiser's metrics by default; J_out enters only the
  // precomputed reduced inertia, so the tool says its zero gradient is not a derivative.
  const Out r = RunCli("data/scenarios/a_shift_only_1_2.yaml --wrt "
                       "powertrain.engine.J_e_kgm2,powertrain.J_out_kgm2");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("shift.shift_time_s = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shift.jerk_rms_m_s3 = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("note: powertrain.J_out_kgm2 was never read"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace wedgeshift
