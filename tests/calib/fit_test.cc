// The Ceres fit on synthetic logs (calib/fit.h): the truth inside the 95 % intervals, their
// coverage over noise seeds, robust loss against spikes, an unidentifiable pair named with its
// partner, a log with a gap, and the problem file's one-line errors.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calib/fit.h"
#include "calib/fit_model.h"
#include "calib/fit_output.h"
#include "calib/fit_problem.h"
#include "calib/synth_log.h"
#include "core/common/error.h"
#include "io/report_charts.h"
#include "tests/app/test_support/chromium.h"
#include "tests/app/test_support/sanitized_build.h"

namespace wedgeshift {
namespace {

const std::string kSrc = WEDGESHIFT_SOURCE_DIR;
const std::string kScenario = kSrc + "/tests/data/calib/bench_small.yaml";

std::string Dir(const std::string& name) {
  const std::string d =
      (std::filesystem::temp_directory_path() / "wedgeshift_calib_fit" / name).string();
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

struct Synth {
  int seed = 1;
  double sigma_F = 15.0, sigma_theta = 0.02;
  double spike_fraction = 0.0, spike_size = 0.0;
  std::string spike_sign = "both";
  double offset_F = 0.0;
  std::string truth;  // extra "  key: value\n" lines
  std::string gap;    // "gap: {...}" for the log, or ""
  double plate_sigma = -1.0;  // ≥ 0: log the plate speed with this noise (rpm)
  std::string set;            // "      key: value\n" lines of the log's set:
};

// Writes the spec, runs synth-log, returns the log folder (log.csv, map.yaml).
std::string MakeLog(const std::string& dir, const Synth& s) {
  std::ostringstream o;
  o << "scenario: " << kScenario << "\n"
    << "truth:\n  bench.actuator.k_wp_N_per_m: 1.2e+6\n  bench.actuator.S_wb0_m: 0.0021\n"
    << s.truth << "seed: " << s.seed << "\nsample_rate_Hz: 1000\njitter_s: 5.0e-5\n"
    << "spike_fraction: " << s.spike_fraction << "\nspike_size: " << s.spike_size
    << "\nspike_sign: " << s.spike_sign << "\nseparator: \";\"\nmapping: map.yaml\n"
    << "time: {column: \"t [ms]\", scale: 1.0e-3}\ncolumns:\n"
    << "  - {signal: current_cmd_A, column: \"I_set [mA]\", scale: 1.0e-3, resolution: 1}\n"
    << "  - {signal: theta_m_rad, column: \"enc [deg]\", scale: 0.017453292519943295, sigma: "
    << s.sigma_theta << "}\n"
    << "  - {signal: F_n_N, column: \"force [kN]\", scale: 1000, sigma: " << s.sigma_F
    << ", offset: " << s.offset_F << ", spikes: true}\n";
  if (s.plate_sigma >= 0)
    o << "  - {signal: plate_speed_rpm, column: \"n [rpm]\", sigma: " << s.plate_sigma << "}\n";
  o << "logs:\n  - name: log\n" << (s.gap.empty() ? "" : "    " + s.gap + "\n")
    << (s.set.empty() ? "" : "    set:\n" + s.set);
  Write(dir + "/spec.yaml", o.str());
  WriteSynthLogs(dir + "/spec.yaml", dir);
  return dir;
}

struct Problem {
  std::string params =
      "  - {name: bench.actuator.k_wp_N_per_m, initial: 1.25e+6, lower: 5.0e+5, upper: 3.0e+6}\n"
      "  - {name: bench.actuator.S_wb0_m, initial: 0.00205, lower: 0.001, upper: 0.004}\n";
  std::string loss = "squared";
  double sigma_F = 15.0;
  std::string extra;
  std::string drive;  // more "  - {signal: ..., profile: ...}\n" lines of drive:
};

std::string MakeProblem(const std::string& dir, const Problem& p) {
  std::ostringstream o;
  o << "name: test\nscenario: " << kScenario << "\nsample_rate_Hz: 500\n"
    << "logs:\n  - {file: log.csv, mapping: map.yaml}\n"
    << "drive:\n  - {signal: current_cmd_A, profile: bench.current, tolerance: 0.0006}\n"
    << p.drive
    << "fit:\n  - {signal: F_n_N, sigma: " << p.sigma_F << "}\n  - {signal: theta_m_rad, sigma: 0.02}\n"
    << "parameters:\n" << p.params << "loss: {kind: " << p.loss << ", scale: 3}\n"
    << "solver: {threads: 2, progress: false}\n" << p.extra;
  Write(dir + "/problem.yaml", o.str());
  return dir + "/problem.yaml";
}

FitResult Fit(const std::string& problem) { return SolveFit(PrepareFit(LoadFitProblem(problem))); }

const FitParameterResult& Param(const FitResult& r, const std::string& name) {
  for (const FitParameterResult& p : r.parameters)
    if (p.label == name) return p;
  throw std::runtime_error("no parameter " + name);
}

bool Inside(const FitParameterResult& p, double truth) { return p.lo95 <= truth && truth <= p.hi95; }

TEST(Fit, RecoversTheTruthInsideItsIntervals) {
  const std::string d = Dir("truth");
  Synth syn;
  syn.seed = 2;
  MakeLog(d, syn);
  const FitResult r = Fit(MakeProblem(d, Problem{}));
  EXPECT_TRUE(r.converged) << r.message;
  const FitParameterResult& k = Param(r, "bench.actuator.k_wp_N_per_m");
  const FitParameterResult& s = Param(r, "bench.actuator.S_wb0_m");
  EXPECT_TRUE(k.identifiable);
  EXPECT_TRUE(s.identifiable);
  EXPECT_TRUE(Inside(k, 1.2e6)) << k.value << " ± " << k.sigma;
  EXPECT_TRUE(Inside(s, 0.0021)) << s.value << " ± " << s.sigma;
  EXPECT_LT(k.sigma, 0.01 * 1.2e6);  // the logs pin it well, not a vacuous interval
  // The σ's of the problem are the synthetic noise: the residual variance is about 1 (the
  // linear resampling of jittered samples averages a little noise away, hence below 1).
  EXPECT_GT(r.residual_variance, 0.5);
  EXPECT_LT(r.residual_variance, 1.3);
  for (const FitBlockResult& b : r.blocks) EXPECT_LT(std::abs(b.rho1), 0.2) << b.signal;
  EXPECT_LT(std::abs(r.correlation[0][1]), 0.95);
  EXPECT_DOUBLE_EQ(r.correlation[0][0], 1.0);
}

// The multistart stage through SolveFit: every start recorded (start 0 the given values, the rest
// inside the bounds), the lowest cost wins and is polished, summary.json lists every run.
TEST(Fit, MultistartRecordsEveryStartAndKeepsTheBest) {
  const std::string d = Dir("multistart");
  Synth syn;
  syn.seed = 2;
  MakeLog(d, syn);
  const std::string file = MakeProblem(d, Problem{});
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string old = "solver: {threads: 2, progress: false}";
  text.replace(text.find(old), old.size(),
               "solver: {threads: 2, progress: false, multistart: 3, screen_iterations: 3}");
  Write(d + "/problem_ms.yaml", text);
  const PreparedFit fit = PrepareFit(LoadFitProblem(d + "/problem_ms.yaml"));
  const FitResult r = SolveFit(fit);
  ASSERT_EQ(r.starts.size(), 3u);
  EXPECT_DOUBLE_EQ(r.starts[0].start[0], 1.25e6);
  EXPECT_DOUBLE_EQ(r.starts[0].start[1], 0.00205);
  for (const FitStartResult& s : r.starts) {
    EXPECT_LE(s.iterations, 3);
    EXPECT_GT(s.start[0], 5.0e5);
    EXPECT_LT(s.start[0], 3.0e6);
    EXPECT_GE(s.cost_final, r.starts[r.best_start].cost_final);
  }
  EXPECT_NE(r.starts[1].start[0], r.starts[2].start[0]);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LE(r.cost_final, r.starts[r.best_start].cost_final);
  EXPECT_TRUE(Inside(Param(r, "bench.actuator.k_wp_N_per_m"), 1.2e6));
  EXPECT_TRUE(Inside(Param(r, "bench.actuator.S_wb0_m"), 0.0021));
  const nlohmann::json j = nlohmann::json::parse(SummaryJson(fit, r));
  ASSERT_EQ(j["multistart"]["runs"].size(), 3u);
  EXPECT_EQ(j["multistart"]["best"].get<int>(), r.best_start);
  EXPECT_TRUE(j["multistart"]["runs"][1]["start"].contains("bench.actuator.k_wp_N_per_m"));
}

TEST(Fit, IntervalCoverageOverTwentyNoiseSeeds) {
  WEDGESHIFT_RATE_TEST_RELEASE_ONLY("Fit.RecoversTheTruthInsideItsIntervals");
  int k_in = 0, s_in = 0;
  const int seeds = 20;
  for (int seed = 1; seed <= seeds; ++seed) {
    const std::string d = Dir("coverage");
    Synth s;
    s.seed = 100 + seed;
    MakeLog(d, s);
    const FitResult r = Fit(MakeProblem(d, Problem{}));
    k_in += Inside(Param(r, "bench.actuator.k_wp_N_per_m"), 1.2e6);
    s_in += Inside(Param(r, "bench.actuator.S_wb0_m"), 0.0021);
  }
  // 95 % intervals: 19 of 20 expected; 17..20 is plausible (binomial, P(X < 17) ≈ 1.6 %).
  EXPECT_GE(k_in, 17) << "k_wp covered " << k_in << " of " << seeds;
  EXPECT_GE(s_in, 17) << "S_wb0 covered " << s_in << " of " << seeds;
  RecordProperty("coverage_k_wp", k_in);
  RecordProperty("coverage_S_wb0", s_in);
  std::printf("coverage over %d seeds: k_wp %d, S_wb0 %d\n", seeds, k_in, s_in);
}

TEST(Fit, RobustLossRecoversTheTruthWithSpikesWhereSquaredLossDoesNot) {
  const std::string d = Dir("spikes");
  Synth s;
  s.seed = 4;
  s.spike_fraction = 0.01;
  s.spike_size = 200;  // 200 σ = 3 kN glitches, all upward (a sensor that jumps one way)
  s.spike_sign = "positive";
  MakeLog(d, s);
  Problem p;
  p.params += "  - {name: offset.F_n_N, initial: 0, lower: -300, upper: 300, scale: 10}\n";
  p.loss = "squared";
  const FitResult sq = Fit(MakeProblem(d, p));
  p.loss = "huber";
  const FitResult hu = Fit(MakeProblem(d, p));
  p.loss = "cauchy";
  const FitResult ca = Fit(MakeProblem(d, p));
  for (const FitResult* r : {&hu, &ca}) {
    EXPECT_TRUE(Inside(Param(*r, "bench.actuator.k_wp_N_per_m"), 1.2e6))
        << Param(*r, "bench.actuator.k_wp_N_per_m").value;
    EXPECT_TRUE(Inside(Param(*r, "bench.actuator.S_wb0_m"), 0.0021))
        << Param(*r, "bench.actuator.S_wb0_m").value;
    EXPECT_TRUE(Inside(Param(*r, "offset.F_n_N"), 0.0)) << Param(*r, "offset.F_n_N").value;
  }
  // Squared loss: the one-sided spikes (1 % × 3 kN ≈ +30 N on average) pull the sensor offset
  // away by tens of the robust fit's σ; its own s² and interval are inflated by the spikes.
  const FitParameterResult& os = Param(sq, "offset.F_n_N");
  const FitParameterResult& oh = Param(hu, "offset.F_n_N");
  EXPECT_GT(std::abs(os.value - 0.0), 10.0 * oh.sigma) << os.value << " vs σ " << oh.sigma;
  EXPECT_GT(os.value, 15.0);
  EXPECT_LT(std::abs(oh.value), 3.0 * oh.sigma);
  EXPECT_GT(Param(sq, "bench.actuator.k_wp_N_per_m").sigma,
            5.0 * Param(hu, "bench.actuator.k_wp_N_per_m").sigma);
  EXPECT_GT(sq.residual_variance, 20.0);  // squared: spikes inflate s²
  EXPECT_LT(hu.residual_variance, 1.3);   // robust: the bulk's scale (MAD)
}

TEST(Fit, NoisyDrivingSignalEntersTheIntervals) {
  // The plate speed drives the model from its own noisy log (0.3 rpm at 5 rpm, where the
  // Stribeck term of eq 21 makes the force depend on it). The force and angle logs are exact,
  // so the estimates miss the truth only through the estimated speed profile: the drive's
  // share σ_drive must then be the whole σ and explain the misses (z within a few units over
  // seeds; without it z is in the hundreds). A clean speed log gives no share to speak of.
  const std::string params =
      "  - {name: bench.actuator.clutch.mu_k, initial: 0.105, lower: 0.05, upper: 0.2}\n"
      "  - {name: bench.actuator.k_wp_N_per_m, initial: 1.25e+6, lower: 5.0e+5, upper: 3.0e+6}\n"
      "  - {name: bench.actuator.S_wb0_m, initial: 0.00205, lower: 0.001, upper: 0.004}\n";
  double z2 = 0.0;
  const int seeds = 4;
  for (int seed = 1; seed <= seeds; ++seed) {
    const std::string d = Dir("drive_noise");
    Synth s;
    s.seed = 40 + seed;
    s.sigma_F = 0.0;
    s.sigma_theta = 0.0;
    s.plate_sigma = 0.3;
    s.truth = "  bench.actuator.clutch.mu_k: 0.11\n";
    s.set = "      bench.plate_speed: 5\n";
    MakeLog(d, s);
    Problem p;
    p.params = params;
    p.drive = "  - {signal: plate_speed_rpm, profile: bench.plate_speed, tolerance: 2}\n";
    const FitResult r = Fit(MakeProblem(d, p));
    EXPECT_TRUE(r.converged) << r.message;
    const FitParameterResult& mk = Param(r, "bench.actuator.clutch.mu_k");
    EXPECT_GT(mk.sigma_drive, 0.9 * mk.sigma);
    const double z = (mk.value - 0.11) / mk.sigma;
    EXPECT_LT(std::abs(z), 4.0) << "seed " << s.seed << ": " << mk.value << " ± " << mk.sigma;
    z2 += z * z;
  }
  const double rms = std::sqrt(z2 / seeds);
  EXPECT_GT(rms, 0.2);  // σ_drive not grossly too wide either
  EXPECT_LT(rms, 2.5);
  RecordProperty("drive_noise_rms_z", std::to_string(rms));

  const std::string d = Dir("drive_clean");
  Synth s;
  s.plate_sigma = 0.0;
  s.set = "      bench.plate_speed: 5\n";
  MakeLog(d, s);
  Problem p;
  p.params = params;
  p.drive = "  - {signal: plate_speed_rpm, profile: bench.plate_speed, tolerance: 2}\n";
  const FitResult r = Fit(MakeProblem(d, p));
  // Only a trace is left: the current's 1 mA rounding on its ramps (a few 1e-3 of σ).
  for (const FitParameterResult& q : r.parameters) EXPECT_LT(q.sigma_drive, 0.01 * q.sigma) << q.label;
}

TEST(Fit, ProductPairIsFlaggedWithItsPartner) {
  // J_m and J_ws only enter as n²(J_ws + J_m) (eq 25/27): the logs cannot separate them.
  const std::string d = Dir("pair");
  MakeLog(d, Synth{});
  Problem p;
  p.params +=
      "  - {name: bench.actuator.J_m_kgm2, initial: 5.0e-7, lower: 1.0e-8, upper: 1.0e-5}\n"
      "  - {name: bench.actuator.J_ws_kgm2, initial: 2.5e-6, lower: 1.0e-7, upper: 1.0e-5}\n";
  const FitResult r = Fit(MakeProblem(d, p));
  bool flagged = false;
  for (const std::string& w : r.warnings)
    flagged = flagged || (w.rfind("unidentifiable: ", 0) == 0 &&
                          w.find("J_m_kgm2") != std::string::npos &&
                          w.find("J_ws_kgm2") != std::string::npos &&
                          w.find("with partner") != std::string::npos);
  EXPECT_TRUE(flagged);
  EXPECT_FALSE(Param(r, "bench.actuator.J_m_kgm2").identifiable);
  EXPECT_FALSE(Param(r, "bench.actuator.J_ws_kgm2").identifiable);
  EXPECT_TRUE(Param(r, "bench.actuator.k_wp_N_per_m").identifiable);
  EXPECT_TRUE(Inside(Param(r, "bench.actuator.k_wp_N_per_m"), 1.2e6));
}

TEST(Fit, LogWithAGapAndASensorOffsetFits) {
  const std::string d = Dir("gap");
  Synth s;
  s.seed = 3;
  s.offset_F = 40.0;
  s.gap = "gap: {signal: F_n_N, start_s: 0.2, end_s: 0.25}";
  MakeLog(d, s);
  Problem p;
  p.params += "  - {name: offset.F_n_N, initial: 0, lower: -300, upper: 300, scale: 10}\n";
  const PreparedFit fit = PrepareFit(LoadFitProblem(MakeProblem(d, p)));
  ASSERT_EQ(fit.warnings.size(), 1u);
  EXPECT_NE(fit.warnings[0].find("(F_n_N): 50 missing cells masked"), std::string::npos)
      << fit.warnings[0];
  const FitResult r = SolveFit(fit);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(Inside(Param(r, "offset.F_n_N"), 40.0)) << Param(r, "offset.F_n_N").value;
  EXPECT_TRUE(Inside(Param(r, "bench.actuator.k_wp_N_per_m"), 1.2e6));
  EXPECT_TRUE(Inside(Param(r, "bench.actuator.S_wb0_m"), 0.0021));
  // No residual inside the gap (model time = log time here).
  for (const FitBlockResult& b : r.blocks)
    if (b.signal == "F_n_N")
      for (double t : b.time) EXPECT_FALSE(t > 0.2005 && t < 0.2495) << t;
}

// `wedgeshift fit` itself, on two threads (issue 21 §5: the sanitizer stage runs this test, so
// the tool's Ceres path with its threaded residuals and Jacobians runs under ASan+UBSan too):
// exit 0, its summary converged on the synthetic log's truth within the 95 % intervals.
TEST(Fit, ThroughTheToolOnTwoThreadsFindsTheTruth) {
  const std::string d = Dir("tool");
  Synth syn;
  syn.seed = 2;  // the noise of Fit.RecoversTheTruthInsideItsIntervals (seed 1 puts k_wp at 3σ)
  MakeLog(d, syn);
  const std::string cmd = std::string(WEDGESHIFT_CLI) + " fit " + MakeProblem(d, Problem{}) +
                          " --threads 2 --quiet --out " + d + "/out > " + d + "/stdout.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << std::ifstream(d + "/stdout.txt").rdbuf();
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(d + "/out/summary.json"));
  EXPECT_TRUE(s.at("converged").get<bool>());
  EXPECT_LT(s.at("cost_final").get<double>(), s.at("cost_initial").get<double>());
  const std::pair<const char*, double> truth[] = {{"bench.actuator.k_wp_N_per_m", 1.2e6},
                                                  {"bench.actuator.S_wb0_m", 0.0021}};
  for (const auto& [name, value] : truth) {
    const auto p = std::find_if(s.at("parameters").begin(), s.at("parameters").end(),
                                [&](const nlohmann::json& q) { return q.at("name") == name; });
    ASSERT_NE(p, s.at("parameters").end()) << name;
    EXPECT_LE(p->at("ci95")[0].get<double>(), value) << name;
    EXPECT_GE(p->at("ci95")[1].get<double>(), value) << name;
  }
  for (const char* f : {"fitted.yaml", "residuals.csv", "report.html"})
    EXPECT_TRUE(std::filesystem::exists(d + "/out/" + f)) << f;
}

TEST(Fit, OutputsOpenAndFittedYamlIsADerivedScenario) {
  const std::string d = Dir("outputs");
  MakeLog(d, Synth{});
  const PreparedFit fit = PrepareFit(LoadFitProblem(MakeProblem(d, Problem{})));
  const FitResult r = SolveFit(fit);
  WriteFitOutputs(fit, r, d + "/out");
  for (const char* f : {"fitted.yaml", "summary.json", "residuals.csv", "report.html"})
    EXPECT_TRUE(std::filesystem::exists(d + "/out/" + f)) << f;
  const std::string yaml = FittedYaml(fit, r, d + "/out");
  EXPECT_NE(yaml.find("\nbase: "), std::string::npos);
  EXPECT_NE(yaml.find("\n  bench.actuator.k_wp_N_per_m: "), std::string::npos);
  // `simulate` runs the overlay from another folder.
  const std::string cmd = std::string(WEDGESHIFT_CLI) + " simulate " + d + "/out/fitted.yaml --out " +
                          d + "/sim > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_TRUE(std::filesystem::exists(d + "/sim/trajectory.csv"));
  std::ifstream html(d + "/out/report.html");
  const std::string h((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  EXPECT_NE(h.find("class=\"heatmap\""), std::string::npos);
  EXPECT_NE(h.find("histogram F_n_N"), std::string::npos);
  EXPECT_NE(h.find("</html>"), std::string::npos);
  // The logs are also the reports' interactive charts: one per residual block (measured,
  // initial, fitted), the SVG kept beside each.
  if (!HaveCharts()) return;
  const std::size_t at = h.find("<script type=\"application/json\" id=\"report-data\">");
  ASSERT_NE(at, std::string::npos);
  const std::size_t begin = h.find('>', at) + 1;
  const nlohmann::json data = nlohmann::json::parse(h.substr(begin, h.find("</script>", begin) - begin));
  ASSERT_EQ(data["panels"].size(), r.blocks.size());
  for (std::size_t k = 0; k < r.blocks.size(); ++k) {
    const nlohmann::json& p = data["panels"][k];
    ASSERT_EQ(p["series"].size(), 3u);
    EXPECT_EQ(p["series"][2]["label"], "fitted");
    EXPECT_EQ(p["series"][2]["y"].size(), r.blocks[k].fitted.size());
    EXPECT_NEAR(p["series"][0]["y"][0].get<double>(), r.blocks[k].measured[0],
                1e-6 * std::abs(r.blocks[k].measured[0]) + 1e-12);
    EXPECT_NE(h.find("id=\"chart-" + std::to_string(k) + "\""), std::string::npos);
  }
  // In a browser: no script error, every chart draws, zooming one zooms all.
  ASSERT_TRUE(chromium::Available()) << chromium::Missing();
  const chromium::Page page = chromium::DumpDom(d + "/out/report.html", d, "#zoom=0.1,0.3");
  chromium::ExpectChartsDrawnAndZoomed(page, r.blocks.size(), 0.1, 0.3);
}

std::string ProblemError(const std::string& name, const std::string& text) {
  // One folder per test: ctest runs the FitProblem tests in parallel, and Dir() empties it.
  const std::string d =
      Dir(std::string("errors_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  Write(d + "/log.csv", "t;x\n0;0\n0,5;1\n1;2\n");
  Write(d + "/map.yaml", "time: {column: t}\nsignals: {F_n_N: {column: x}}\n");
  Write(d + "/" + name, text);
  try {
    PrepareFit(LoadFitProblem(d + "/" + name));
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos);
    const std::size_t at = m.find(name);
    return at == std::string::npos ? m : m.substr(at);
  }
  return "(no error)";
}

TEST(FitProblem, MultistartKeysAreChecked) {
  const std::string head = "scenario: " + kScenario +
                           "\nlogs: [{file: log.csv, mapping: map.yaml}]\nfit: [{signal: F_n_N, sigma: 1}]\n"
                           "parameters: [{name: bench.actuator.k_wp_N_per_m, initial: 1e6, lower: 1e5, upper: 1e7}]\n";
  EXPECT_EQ(ProblemError("m1.yaml", head + "solver: {multistart: 0}\n").rfind("m1.yaml: solver.multistart: ", 0), 0u);
  EXPECT_NE(ProblemError("m1.yaml", head + "solver: {multistart: 0}\n").find("[1, 1000]"), std::string::npos);
  EXPECT_EQ(ProblemError("m2.yaml", head + "solver: {multistart: 2.5}\n"),
            "m2.yaml: solver.multistart: expected a whole number");
  EXPECT_EQ(ProblemError("m3.yaml", head + "solver: {screen_iterations: -1}\n").rfind("m3.yaml: solver.screen_iterations: ", 0), 0u);
}

TEST(FitProblem, JacobianKeysAreChecked) {
  const std::string head = "scenario: " + kScenario +
                           "\nlogs: [{file: log.csv, mapping: map.yaml}]\nfit: [{signal: F_n_N, sigma: 1}]\n"
                           "parameters: [{name: bench.actuator.k_wp_N_per_m, initial: 1e6, lower: 1e5, upper: 1e7}]\n";
  EXPECT_EQ(ProblemError("j1.yaml", head + "solver: {jacobian: forward}\n"),
            "j1.yaml: solver.jacobian: 'forward' is not a Jacobian source; allowed: exact, central");
  EXPECT_EQ(ProblemError("j2.yaml", head + "solver: {jacobian_rtol: 0.1}\n").rfind("j2.yaml: solver.jacobian_rtol: ", 0), 0u);
  EXPECT_EQ(ProblemError("j3.yaml", head + "solver: {jacobain: exact}\n").rfind("j3.yaml: solver.jacobain: unknown key (did you mean jacobian?)", 0), 0u);
  EXPECT_EQ(ProblemError("j4.yaml", head + "solver: {jacobian: central}\n"), "(no error)");
}

TEST(FitProblem, OneLineErrorsNameFileAndKey) {
  const std::string head = "scenario: " + kScenario +
                           "\nlogs: [{file: log.csv, mapping: map.yaml}]\nfit: [{signal: F_n_N, sigma: 1}]\n";
  const std::string par = "parameters: [{name: bench.actuator.k_wp_N_per_m, initial: 1e6, lower: 1e5, upper: 1e7}]\n";
  EXPECT_EQ(ProblemError("p1.yaml", head + par + "los: {kind: huber}\n"),
            "p1.yaml: los: unknown key (did you mean logs?); allowed keys: name, scenario, "
            "sample_rate_Hz, rtol, logs, drive, fit, parameters, loss, solver, correlation_warning");
  EXPECT_EQ(ProblemError("p2.yaml", head + par + "loss: {kind: tukey}\n"),
            "p2.yaml: loss.kind: 'tukey' is not a loss; allowed: squared, huber, cauchy, soft_l1");
  EXPECT_EQ(ProblemError("p3.yaml", head + "parameters: [{name: bench.actuator.k_wp, initial: 1, "
                                           "lower: 0, upper: 2}]\n")
                .rfind("p3.yaml: parameters[0].name: unknown parameter 'bench.actuator.k_wp'", 0),
            0u);
  EXPECT_EQ(ProblemError("p4.yaml", head + "parameters: [{name: bench.actuator.k_wp_N_per_m, "
                                           "initial: 5, lower: 1, upper: 2}]\n"),
            "p4.yaml: parameters[0].initial: 5 is outside [lower, upper] = [1, 2]");
  EXPECT_EQ(ProblemError("p5.yaml", head + "parameters: [{name: bench.actuator.k_wp_N_per_m, "
                                           "initial: 1e6, lower: 0, upper: 2e6}]\n"),
            "p5.yaml: parameters[0].lower: 0 is outside the range of bench.actuator.k_wp_N_per_m, "
            "[1, 1000000000] N/m");
  EXPECT_EQ(ProblemError("p6.yaml", "scenario: " + kScenario +
                                        "\nlogs: [{file: log.csv, mapping: map.yaml}]\nfit: "
                                        "[{signal: F_n, sigma: 1}]\n" + par)
                .rfind("p6.yaml: fit[0].signal: the bench model has no signal 'F_n'", 0),
            0u);
  EXPECT_EQ(ProblemError("p7.yaml", head + par + "drive: [{signal: F_n_N, profile: bench.curent}]\n")
                .rfind("p7.yaml: fit[0].signal: 'F_n_N' also drives the model", 0),
            0u);
  EXPECT_EQ(ProblemError("p8.yaml", "scenario: " + kScenario +
                                        "\nlogs: [{file: nolog.csv, mapping: map.yaml}]\n")
                .rfind("p8.yaml: logs[0].file: no such file", 0),
            0u);
}

TEST(FitProblem, StudentQuantile) {
  EXPECT_NEAR(StudentT975(10), 2.228, 2e-3);
  EXPECT_NEAR(StudentT975(30), 2.042, 1e-3);
  EXPECT_NEAR(StudentT975(100000), 1.96, 1e-3);
}

// Issue 21 §6: the Huber scale b must be the one of the problem (a planted bug that built
// every Huber loss with b = 1 passed all but one test). The robustified residual is
// r̃ = sign(r) √ρ(r²) with ρ(s) = s for s ≤ b², 2b√s − b² above (Ceres' HuberLoss), checked
// residual by residual against the squared-loss residuals of the same point, for two scales.
TEST(Fit, HuberResidualsUseTheProblemsScale) {
  const std::string d = Dir("huber_scale");
  Synth s;
  s.spike_fraction = 0.02;
  s.spike_size = 20;
  MakeLog(d, s);
  Problem p;
  p.loss = "squared";
  const PreparedFit sq = PrepareFit(LoadFitProblem(MakeProblem(d, p)));
  std::vector<double> x;
  for (const FitVariable& v : sq.vars) x.push_back(v.initial);
  const ResidualJacobian plain = EvaluateResidualJacobian(sq, x, "central");
  int beyond_both = 0;
  for (const double b : {1.5, 3.0}) {
    PreparedFit hu = sq;
    hu.problem.loss.kind = "huber";
    hu.problem.loss.scale = b;
    const ResidualJacobian robust = EvaluateResidualJacobian(hu, x, "central");
    ASSERT_EQ(robust.rows, plain.rows);
    int beyond = 0;
    for (int i = 0; i < plain.rows; ++i) {
      const double r = plain.residuals[i], a = std::abs(r);
      const double rho = a <= b ? r * r : 2 * b * a - b * b;
      EXPECT_NEAR(robust.residuals[i], std::copysign(std::sqrt(rho), r), 1e-9 * (1 + a))
          << "b = " << b << ", residual " << i << " = " << r;
      beyond += a > 3.0 ? 1 : 0;
    }
    beyond_both = beyond;
  }
  EXPECT_GT(beyond_both, 10) << "residuals beyond both scales (the spikes) must exist to tell them apart";
}

}  // namespace
}  // namespace wedgeshift
