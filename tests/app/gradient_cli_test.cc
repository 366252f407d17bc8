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
  // A whole 1->2 shift: the calibration optimiser's metrics by default; the engine map's speed
  // knot enters the pchip as a plain double, so the tool says its zero gradient is not a
  // derivative.
  const Out r = RunCli("data/scenarios/a_shift_only_1_2.yaml --wrt "
                       "powertrain.engine.J_e_kgm2,powertrain.engine.speed_rpm[3]");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("shift.shift_time_s = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shift.jerk_rms_m_s3 = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("note: powertrain.engine.speed_rpm[3] was never read"), std::string::npos)
      << r.out;
}

// μ_s (key `mu_s`) is a coefficient: no "per s" after its derivative, no unit in the JSON, and
// the same number in both outputs.
TEST(GradientCli, MuSIsPrintedWithoutAUnit) {
  const std::string mu_s = "powertrain.wedge_actuators[1].hardware.clutch.mu_s";
  const std::string args = "data/scenarios/a_shift_only_1_2.yaml --metrics shift.shift_time_s "
                           "--wrt powertrain.shift.command_time_s," + mu_s;
  const Out text = RunCli(args);
  ASSERT_EQ(text.code, 0) << text.err;
  std::string mu_line, time_line;
  for (const std::string& l : cli_text::Lines(text.out)) {
    if (l.find("d/d " + mu_s + " = ") != std::string::npos) mu_line = l;
    if (l.find("d/d powertrain.shift.command_time_s = ") != std::string::npos) time_line = l;
  }
  ASSERT_FALSE(mu_line.empty()) << text.out;
  EXPECT_EQ(mu_line.find(" per "), std::string::npos) << mu_line;
  EXPECT_NE(time_line.find(" per s"), std::string::npos) << time_line;  // a real `_s` key
  const Out json = RunCli(args + " --json");
  ASSERT_EQ(json.code, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j["parameters"].size(), 2u);
  EXPECT_EQ(j["parameters"][0]["unit"], "s");
  EXPECT_EQ(j["parameters"][1]["path"], mu_s);
  EXPECT_EQ(j["parameters"][1]["unit"], "");
  EXPECT_DOUBLE_EQ(j["parameters"][1]["value"].get<double>(), 0.14);
  const double d = j["metrics"][0]["gradient"][mu_s].get<double>();
  EXPECT_NE(d, 0.0);
  EXPECT_NE(mu_line.find(" = "), std::string::npos);
  EXPECT_NEAR(std::stod(mu_line.substr(mu_line.rfind(" = ") + 3)), d, 1e-9 * std::abs(d));
  ASSERT_TRUE(j.contains("unread_parameters")) << json.out;
  EXPECT_TRUE(j.at("unread_parameters").empty()) << j.at("unread_parameters");
}

// A parameter the powertrain model never reads (a converter table's knot position λ_5 enters
// the pchip as a plain double, so the model carries no sensitivity to it): listed under
// unread_parameters in the JSON, and the text says so in one note line; a parameter it reads
// is not listed.
TEST(GradientCli, UnreadParameterIsListedInJsonAndNoted) {
  const std::string args = "data/scenarios/a_shift_only_1_2.yaml --metrics shift.shift_time_s "
                           "--wrt powertrain.engine.J_e_kgm2,powertrain.converter.lambda[5]";
  const Out json = RunCli(args + " --json");
  ASSERT_EQ(json.code, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  ASSERT_TRUE(j.contains("unread_parameters")) << json.out;
  EXPECT_EQ(j.at("unread_parameters"), nlohmann::json::array({"powertrain.converter.lambda[5]"}));
  EXPECT_EQ(j["metrics"][0]["gradient"]["powertrain.converter.lambda[5]"].get<double>(), 0.0);
  EXPECT_NE(j["metrics"][0]["gradient"]["powertrain.engine.J_e_kgm2"].get<double>(), 0.0);
  const Out text = RunCli(args);
  ASSERT_EQ(text.code, 0) << text.err;
  int notes = 0;
  for (const std::string& l : cli_text::Lines(text.out))
    if (l.rfind("note: ", 0) == 0) {
      ++notes;
      EXPECT_EQ(l.rfind("note: powertrain.converter.lambda[5] was never read", 0), 0u) << l;
    }
  EXPECT_EQ(notes, 1) << text.out;
}

}  // namespace
}  // namespace wedgeshift
