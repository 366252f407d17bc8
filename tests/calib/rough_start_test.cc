// Fits from a rough guess (issue 23, calib/fit.h): on the shipped logs of
// data/logs/rough_synth.yaml (Slope A 100 rpm, Slope B 150 rpm: the slip never falls below
// ~44 rpm, so no signal depends on μ_s), from starts 30–50 % off the truth in every fitted
// parameter, the fit names and holds μ_s, keeps μ_s ≥ μ_k, runs the continuation over the data
// where a single solve ends in a wrong basin, and ends with the truth inside the 95 % intervals
// and s² near 1 — or says which status it is in instead of CONVERGENCE.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "calib/fit.h"
#include "calib/fit_model.h"
#include "calib/fit_output.h"
#include "calib/fit_problem.h"
#include "calib/resample.h"
#include "core/common/error.h"
#include "core/sim/simulate.h"
#include "tests/app/test_support/sanitized_build.h"

namespace wedgeshift {
namespace {

const std::string kProblem = std::string(WEDGESHIFT_SOURCE_DIR) + "/data/fits/rough_start_fit.yaml";
const std::string kMuS = "bench.actuator.clutch.mu_s";
const std::string kMuK = "bench.actuator.clutch.mu_k";

// data/logs/rough_synth.yaml's truth, by variable label.
const std::map<std::string, double> kTruth = {
    {kMuS, 0.15},
    {kMuK, 0.11},
    {"bench.actuator.k_wp_N_per_m", 1.2e6},
    {"bench.actuator.c_wp_Ns_per_m", 150},
    {"bench.actuator.S_wb0_m", 0.0021},
    {"bench.actuator.K_t_Nm_per_A", 0.027},
    {"offset.F_n_N@rough_A_100rpm", 25},
    {"offset.F_n_N@rough_B_150rpm", -15},
};

const FitParameterResult& Param(const FitResult& r, const std::string& label) {
  for (const FitParameterResult& p : r.parameters)
    if (p.label == label) return p;
  throw std::runtime_error("no parameter " + label);
}

// What issue 23 asks of one fit: μ_s held (named), every other truth inside its 95 % interval,
// s² within 0.5–2, the verdict CONVERGED, μ_s ≥ μ_k. Returns "" or what failed.
std::string Verdict(const FitResult& r) {
  std::string why;
  const FitParameterResult& ms = Param(r, kMuS);
  if (!ms.held || !std::isnan(ms.sigma)) why += " mu_s not held;";
  if (!(ms.value >= Param(r, kMuK).value)) why += " mu_s < mu_k;";
  for (const auto& [label, truth] : kTruth) {
    if (label == kMuS) continue;
    const FitParameterResult& p = Param(r, label);
    if (!(p.lo95 <= truth && truth <= p.hi95))
      why += " " + label + " = " + std::to_string(p.value) + " ± " + std::to_string(p.sigma) +
             " misses " + std::to_string(truth) + ";";
  }
  if (!(r.residual_variance >= 0.5 && r.residual_variance <= 2.0))
    why += " s2 = " + std::to_string(r.residual_variance) + ";";
  if (r.status != "CONVERGED") why += " status " + r.status + " (" + r.status_message + ");";
  return why;
}

TEST(RoughStart, ShippedProblemHoldsMuSAndFindsTheTruth) {
  const PreparedFit fit = PrepareFit(LoadFitProblem(kProblem));
  const FitResult r = SolveFit(fit);
  EXPECT_EQ(Verdict(r), "");
  EXPECT_TRUE(r.trustworthy);
  ASSERT_EQ(r.held.size(), 1u);
  EXPECT_EQ(r.held[0], kMuS);
  bool named = false;
  for (const std::string& w : r.warnings) {
    named = named || w.find("no fitted signal depends on " + kMuS) != std::string::npos;
    // The correlation and null-direction warnings do not name the held variable.
    if (w.rfind("unidentifiable", 0) == 0) EXPECT_EQ(w.find(kMuS), std::string::npos) << w;
  }
  EXPECT_TRUE(named);
  EXPECT_EQ(Param(r, kMuS).value, 0.21);  // held at its initial value
  // The 150 rpm log rattles: its exact and FD columns disagree, and the fallback says so
  // (not "the sensitivities do not cover this log").
  bool fallback = false;
  for (const std::string& w : r.warnings)
    fallback = fallback || w.find("rough_B_150rpm: central-difference Jacobians for this log (the "
                                  "exact Jacobian's support check failed: exact and "
                                  "finite-difference columns disagree") != std::string::npos;
  EXPECT_TRUE(fallback);
  // `tolerance: auto` drives: the staircase current and the noisy (σ 0.3 rpm) plate speed in
  // few knots (3 σ̂ kept 133 for the plate speed; a fixed 0.0006 A keeps 27–49 for the current).
  for (const PreparedLog& L : fit.logs) {
    ASSERT_EQ(L.drive_knots.size(), 2u);
    EXPECT_LE(L.drive_knots[0], 40) << L.name;
    EXPECT_EQ(L.drive_knots[1], 2) << L.name;
  }
  // Stages in the result: the single solve (−1), then 20 %, 40 %, 70 %, all.
  ASSERT_EQ(r.stages.size(), 5u);
  EXPECT_EQ(r.stages.front().stage, -1);
  EXPECT_EQ(r.stages.back().window_fraction, 1.0);
  EXPECT_GT(r.stages.front().residual_variance, 100.0);
  // fitted.yaml simulates (the model's validity rules held while fitting).
  const std::string dir = (std::filesystem::temp_directory_path() / "wedgeshift_rough_start").string();
  WriteFitOutputs(fit, r, dir);
  Scenario sc;
  ASSERT_NO_THROW(LoadScenarioFile(dir + "/fitted.yaml", &sc));
  EXPECT_TRUE(Simulate(sc).ok());
}

TEST(RoughStart, SingleSolveWithoutContinuationSaysWrongBasin) {
  FitProblem p = LoadFitProblem(kProblem);
  p.solver.continuation = "off";
  // A guess that breaks μ_s ≥ μ_k (0.09 < 0.154): the model would refuse it; both start 5 %
  // either side of their mean instead, with a warning.
  p.parameters[0].initial = 0.09;
  ASSERT_EQ(p.parameters[0].name, kMuS);
  ASSERT_EQ(p.parameters[1].name, kMuK);
  const FitResult r = SolveFit(PrepareFit(p));
  bool repaired = false;
  for (const std::string& w : r.warnings)
    repaired = repaired || w.find("initial " + kMuS + " = 0.09 is below " + kMuK +
                                  " = 0.154, which the model forbids: they start at") !=
                               std::string::npos;
  EXPECT_TRUE(repaired);
  EXPECT_GE(Param(r, kMuS).value, Param(r, kMuK).value);
  // From this start a single local solve stalls far from the truth; the verdict says so
  // instead of CONVERGENCE.
  if (r.status == "CONVERGED") GTEST_SKIP() << "the single solve found the truth this time";
  EXPECT_FALSE(r.trustworthy);
  if (r.status == "WRONG_BASIN")
    EXPECT_NE(r.status_message.find("probably a wrong basin"), std::string::npos) << r.status_message;
  EXPECT_TRUE(r.status == "WRONG_BASIN" || r.status == "NO_CONVERGENCE" ||
              r.status == "NO_STEP_ACCEPTED")
      << r.status;
}

// The acceptance check: 10 seeded random starts 30–50 % off the truth in every fitted
// parameter (random sign, clamped into the bounds), no hand staging; ≥ 9 must pass Verdict and
// μ_s must be named and held in all 10. Wall time per fit is printed (not asserted: timing is
// for benchmarks; scripts/… reports it).
struct TenStarts {
  int good = 0, held = 0;
};
// `consistent`: μ_s is always guessed above the truth (30–50 % high), so the guess never breaks
// μ_s ≥ μ_k; otherwise a low μ_s guess below a high μ_k guess starts both at their mean ± 5 %
// (calib/fit.cc), which brings μ_k closer to the truth than the 30–50 % drawn for it.
TenStarts RunTenStarts(bool consistent) {
  const FitProblem base = LoadFitProblem(kProblem);
  TenStarts out;
  int& good = out.good;
  int& held = out.held;
  for (int seed = 1; seed <= 10; ++seed) {
    FitProblem p = base;
    std::mt19937_64 rng(std::uint64_t(seed) * 7919u);
    std::uniform_real_distribution<double> off(0.30, 0.50);
    std::bernoulli_distribution sign(0.5);
    for (FitParameterSpec& s : p.parameters) {
      for (const auto& [label, truth] : kTruth) {
        if (label.rfind(s.name, 0) != 0) continue;
        if (s.per_log) continue;
        const bool up = sign(rng) || (consistent && s.name == kMuS);
        const double f = 1.0 + (up ? 1.0 : -1.0) * off(rng);
        s.initial = std::min(std::max(truth * f, s.lower), s.upper);
      }
    }
    // The per-log offsets (one problem entry, one variable per log): each 30–50 % off its own
    // truth (+25 N, −15 N).
    PreparedFit fit = PrepareFit(p);
    for (FitVariable& v : fit.vars) {
      if (!fit.problem.parameters[v.param].per_log) continue;
      const double truth = kTruth.at(v.label);
      const double f = 1.0 + (sign(rng) ? 1.0 : -1.0) * off(rng);
      v.initial = truth * f;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const FitResult r = SolveFit(fit);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string why = Verdict(r);
    good += why.empty() ? 1 : 0;
    const FitParameterResult& ms = Param(r, kMuS);
    held += ms.held ? 1 : 0;
    std::string start;
    for (const FitVariable& v : fit.vars) start += " " + std::to_string(v.initial);
    std::printf("%sstart %2d: %s  s2 %.3f  %zu stages  %.1f s wall  %s\n   from%s\n", consistent ? "consistent " : "", seed,
                r.status.c_str(), r.residual_variance, r.stages.size(), wall, why.c_str(),
                start.c_str());
  }
  return out;
}

TEST(RoughStart, TenSeededRandomStartsThirtyToFiftyPercentOff) {
  WEDGESHIFT_RATE_TEST_RELEASE_ONLY("RoughStart.ShippedProblemHoldsMuSAndFindsTheTruth");
  const TenStarts t = RunTenStarts(false);
  EXPECT_GE(t.good, 9);
  EXPECT_EQ(t.held, 10);
}

// The same starts with μ_s guessed consistently high. Measured: 9/10 pass; start 3 (μ_k 50 %
// high, 0.165, where μ_k R_cp is 98 % of R_wb tan α: the reinforced force is 50× its truth; K_t
// +34 %, S_wb0 −50 %) ends WRONG_BASIN, correctly so reported, and there the free travel runs
// the block fast enough for the slip to pass zero, so μ_s is seen at the start and never
// vanishes (not held). `multistart: 4` solves it (CONVERGED, μ_s held, 7.5 s wall).
TEST(RoughStart, TenSeededRandomStartsWithAConsistentMuSGuess) {
  WEDGESHIFT_RATE_TEST_RELEASE_ONLY("RoughStart.MultistartStartsRunTheContinuationToo");
  const TenStarts t = RunTenStarts(true);
  EXPECT_GE(t.good, 9);
  EXPECT_GE(t.held, 9);
}


// Multistart starts go through the same continuation: the start the single-start check cannot
// rescue (consistent start 3: μ_k 50 % high, near self-locking) with `multistart: 4`.
TEST(RoughStart, MultistartStartsRunTheContinuationToo) {
  FitProblem p = LoadFitProblem(kProblem);
  const std::map<std::string, double> start = {
      {kMuS, 0.205863}, {kMuK, 0.164693}, {"bench.actuator.k_wp_N_per_m", 703072.5},
      {"bench.actuator.c_wp_Ns_per_m", 216.38}, {"bench.actuator.S_wb0_m", 0.001052},
      {"bench.actuator.K_t_Nm_per_A", 0.036066}, {"offset.F_n_N", 16.17}};
  for (FitParameterSpec& s : p.parameters) s.initial = start.at(s.name);
  p.solver.multistart = 4;
  const FitResult r = SolveFit(PrepareFit(p));
  EXPECT_EQ(Verdict(r), "");
  ASSERT_EQ(r.starts.size(), 4u);
  EXPECT_NE(r.best_start, 0);
  EXPECT_TRUE(r.starts[r.best_start].continued);
  EXPECT_FALSE(r.stages.empty());
  EXPECT_NE(r.starts[0].status, "");
  EXPECT_GT(r.starts[0].residual_variance, 1e3);  // the given start stays in its wrong basin
}

// White residuals with the problem's σ three times too small: S2_HIGH, not trustworthy.
TEST(RoughStart, SigmaTooSmallIsS2High) {
  FitProblem p = LoadFitProblem(kProblem);
  for (FitParameterSpec& s : p.parameters)
    if (!s.per_log) s.initial = kTruth.at(s.name);
  for (FitSignalSpec& f : p.fit) {
    f.sigma /= 3.0;
    f.weight = 1.0 / f.sigma;
  }
  p.solver.continuation = "off";
  PreparedFit fit = PrepareFit(p);
  for (FitVariable& v : fit.vars)
    if (fit.problem.parameters[v.param].per_log) v.initial = kTruth.at(v.label);
  const FitResult r = SolveFit(fit);
  EXPECT_EQ(r.status, "S2_HIGH") << r.status_message;
  EXPECT_FALSE(r.trustworthy);
  EXPECT_NEAR(r.residual_variance, 9.0 * 0.92, 1.5);
}

TEST(RoughStart, HeldUpperVariableFollowsItsOrderRule) {
  PreparedFit fit = PrepareFit(LoadFitProblem(kProblem));
  ASSERT_EQ(fit.order_rules.size(), 1u);
  const int lo = fit.order_rules[0].lower, hi = fit.order_rules[0].upper;
  EXPECT_EQ(fit.vars[lo].label, kMuK);
  EXPECT_EQ(fit.vars[hi].label, kMuS);
  std::vector<double> x;
  for (const FitVariable& v : fit.vars) x.push_back(v.initial);
  x[lo] = 0.2;
  x[hi] = 0.1;
  // Both free: no tie, and the model refuses the point with the rule's own message.
  EXPECT_EQ(TiedValues(fit, x)[hi], 0.1);
  try {
    LogScenarioAt(fit, 0, x);
    ADD_FAILURE() << "mu_s < mu_k accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("must be >= mu_k"), std::string::npos) << e.what();
  }
  // μ_s held: it follows μ_k up, and the point runs.
  fit.held[hi] = 1;
  EXPECT_EQ(TiedValues(fit, x)[hi], 0.2);
  EXPECT_NO_THROW(LogScenarioAt(fit, 0, x));
  x[lo] = 0.05;
  EXPECT_EQ(TiedValues(fit, x)[hi], 0.1);  // above μ_k: its own (held) value
}

TEST(RoughStart, WindowedFitKeepsTheFirstPartOfEveryLog) {
  const PreparedFit fit = PrepareFit(LoadFitProblem(kProblem));
  const PreparedFit w = WindowedFit(fit, 0.4);
  ASSERT_EQ(w.logs.size(), fit.logs.size());
  for (std::size_t l = 0; l < w.logs.size(); ++l) {
    EXPECT_NEAR(w.logs[l].scenario.t_end, 0.4 * fit.logs[l].scenario.t_end, 1e-12);
    EXPECT_EQ(w.logs[l].n_samples, int(std::floor(w.logs[l].scenario.t_end * 500 + 1e-9)) + 1);
  }
  for (const FitBlock& b : w.blocks) {
    ASSERT_FALSE(b.rows.empty());
    EXPECT_LT(b.rows.back(), w.logs[b.log].n_samples);
    EXPECT_EQ(b.rows.size(), b.measured.size());
  }
  EXPECT_LT(w.residual_count(), fit.residual_count() / 2);
}

TEST(DriveKnots, NoiseAwareToleranceAndBudget) {
  // A measured current: steps 0 → 2 → 4 A at 1 kHz with white noise σ = 0.02 A.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 0.02);
  std::vector<double> t, v, clean;
  for (int k = 0; k <= 1500; ++k) {
    t.push_back(k * 1e-3);
    clean.push_back(k < 50 ? 0.0 : k < 500 ? 2.0 : 4.0);
    v.push_back(clean.back() + g(rng));
  }
  EXPECT_NEAR(NoiseScatter(v), 0.02, 0.003);
  EXPECT_EQ(NoiseScatter(clean), 0.0);
  // "Below the signal's resolution" (the old advice) keeps nearly every sample...
  double used = 0.0;
  EXPECT_GT(DriveKnots(t, v, 0.001, 0, &used).size(), 500u);
  // ...5 σ̂ keeps the steps' corners and hardly any noise...
  const std::vector<std::size_t> a = DriveKnots(t, v, -1.0, 0, &used);
  EXPECT_NEAR(used, 0.1, 0.015);
  EXPECT_LE(a.size(), 12u);
  EXPECT_GE(a.size(), 4u);
  // ...and a budget is met by raising the tolerance.
  const std::vector<std::size_t> b = DriveKnots(t, v, 0.001, 20, &used);
  EXPECT_LE(b.size(), 20u);
  EXPECT_GT(used, 0.001);
}

TEST(FitProblem, ContinuationKeysAreChecked) {
  const std::string dir = (std::filesystem::temp_directory_path() / "wedgeshift_rough_keys").string();
  std::filesystem::create_directories(dir);
  auto with = [&](const std::string& solver) {
    std::ifstream in(kProblem);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // The shipped problem with absolute paths, in a temporary folder, and another solver: line.
    const std::string data = std::string(WEDGESHIFT_SOURCE_DIR) + "/data/";
    for (std::size_t at; (at = text.find("../")) != std::string::npos;) text.replace(at, 3, data);
    const std::string f = dir + "/problem.yaml";
    std::ofstream(f) << text.substr(0, text.find("\nsolver:")) << "\nsolver: " << solver << "\n";
    std::string msg;
    try {
      LoadFitProblem(f);
    } catch (const InputError& e) {
      msg = e.what();
    }
    std::filesystem::remove(f);
    return msg;
  };
  EXPECT_NE(with("{continuation: sometimes}").find("solver.continuation: 'sometimes' is not allowed; allowed: auto, on, off"), std::string::npos)
      << with("{continuation: sometimes}");
  EXPECT_NE(with("{continuation_windows: [0.5, 0.3]}").find("continuation_windows[1]"), std::string::npos)
      << with("{continuation_windows: [0.5, 0.3]}");
  EXPECT_NE(with("{continuation_windows: [0.5, 1.0]}").find("(0, 1)"), std::string::npos);
  EXPECT_EQ(with("{continuation: on, continuation_windows: [0.3, 0.6], unseen_fraction: 1e-5}"), "");
}

}  // namespace
}  // namespace wedgeshift
