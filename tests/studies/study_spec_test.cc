// Study files: what is read, and every error a user can meet in one (one line naming the file
// and the key). The CLI tests cover the errors that need the scenarios (paths, outputs).
#include "studies/study_spec.h"

#include <sstream>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "studies/design.h"
#include "studies/progress.h"

namespace wedgeshift {
namespace {

const std::string kBase =
    "name: t\n"
    "scenarios: [../scenarios/a_shift_only_1_2.yaml]\n"
    "variables:\n"
    "  - name: a\n"
    "    path: x.alpha_deg\n"
    "    range: {min: 6, max: 14}\n"
    "sampler: {kind: lhs, points: 8}\n"
    "outputs: [shift.shift_time_s]\n";

std::string Error(const std::string& text) {
  try {
    ParseStudyText(text, "s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(StudySpec, ReadsScenariosVariablesSamplerAndColumns) {
  const StudySpec s = ParseStudyText(kBase, "dir/s.yaml");
  EXPECT_EQ(s.dir, "dir");
  ASSERT_EQ(s.scenarios.size(), 1u);
  EXPECT_EQ(s.scenarios[0].label, "a_shift_only_1_2");  // default label: the file's stem
  EXPECT_EQ(s.variables[0].kind, "range");
  EXPECT_EQ(s.sampler.kind, "lhs");
  EXPECT_EQ(s.sampler.points, 8);
  EXPECT_EQ(s.OutputColumns(), (std::vector<std::string>{"a_shift_only_1_2.shift.shift_time_s"}));
  EXPECT_EQ(BuildDesign(s).size(), 8);
}

TEST(StudySpec, SetOverridesBecomeAssignments) {
  const StudySpec s = ParseStudyText(
      Replace(kBase, "scenarios: [../scenarios/a_shift_only_1_2.yaml]",
              "scenarios:\n  - {label: up, file: a.yaml, set: {t_end_s: 0.8, powertrain.throttle: 40}}"),
      "s.yaml");
  EXPECT_EQ(s.scenarios[0].label, "up");
  EXPECT_EQ(s.scenarios[0].sets, (std::vector<std::string>{"t_end_s=0.8", "powertrain.throttle=40"}));
}

TEST(StudySpec, DesignSizesPerSampler) {
  auto size = [](const std::string& sampler, const std::string& vars_extra = "") {
    return BuildDesign(ParseStudyText(Replace(kBase, "sampler: {kind: lhs, points: 8}", vars_extra + sampler),
                                      "s.yaml"))
        .size();
  };
  const std::string second = "  - name: b\n    path: y.n\n    levels: [1, 2, 3]\n";
  EXPECT_EQ(size("sampler: {kind: full_factorial, grid_levels: 4}", second), 12);
  EXPECT_EQ(size("sampler: {kind: morris, points: 5}", second), 15);
  EXPECT_EQ(size("sampler: {kind: saltelli, points: 16}", second), 64);
  EXPECT_EQ(size("sampler: {kind: sobol, points: 32, scramble: false}", second), 32);
}

TEST(StudySpec, ErrorsNameTheFileAndKey) {
  struct Case {
    std::string from, to, expect;
  };
  const std::vector<Case> cases = {
      {"name: t\n", "", "s.yaml: name: missing (required)"},
      {"sampler: {kind: lhs, points: 8}", "sampler: {kind: lhs}", "s.yaml: sampler.points: missing (required)"},
      {"points: 8}", "points: 8, grid_levels: 3}", "s.yaml: sampler.grid_levels: not used by kind: lhs (only by full_factorial)"},
      {"points: 8}", "points: 8.5}", "s.yaml: sampler.points: 8.5 is not an integer in [1, 10000000]"},
      {"points: 8}", "points: eight}", "s.yaml: sampler.points: 'eight' is not a number"},
      {"kind: lhs, points: 8", "kind: morris, points: 8, morris_levels: 5",
       "s.yaml: sampler.morris_levels: must be even"},
      {"range: {min: 6, max: 14}", "range: {min: 0, max: 14, scale: log}", "s.yaml: variables[0].range.min: must be > 0 for scale: log"},
      {"range: {min: 6, max: 14}", "range: {min: 6, max: 14}\n    levels: [1, 2]",
       "s.yaml: variables[0]: give exactly one of range, levels, distribution"},
      {"range: {min: 6, max: 14}", "levels: [1, 2, 1]", "s.yaml: variables[0].levels[2]: 1 repeats levels[0]"},
      {"range: {min: 6, max: 14}", "levels: [1, 2.5]\n    integer: true",
       "s.yaml: variables[0].levels[1]: must be an integer (integer: true)"},
      {"range: {min: 6, max: 14}", "range: {min: 6, max: 14}\n    integer: true", "s.yaml: variables[0].integer: integer: true needs levels"},
      {"range: {min: 6, max: 14}", "distribution: {kind: normal, mean: 1, sd: 0}", "s.yaml: variables[0].distribution.sd: must be > 0"},
      {"range: {min: 6, max: 14}", "distribution: {kind: normal, mean: 1, sd: 0.1, min: 0}",
       "s.yaml: variables[0].distribution.min: not used by kind: normal (use truncated_normal)"},
      {"range: {min: 6, max: 14}", "distribution: {kind: gauss, mean: 1, sd: 0.1}",
       "s.yaml: variables[0].distribution.kind: 'gauss' is not allowed; allowed: uniform, normal, truncated_normal"},
      {"range: {min: 6, max: 14}", "range: {min: 6, max: 14}\n    apply: scale",
       "s.yaml: variables[0].apply: 'scale' is not allowed; allowed: value, factor"},
      {"    path: x.alpha_deg\n", "", "s.yaml: variables[0].paths: missing (required)"},
      {"path: x.alpha_deg", "path: x..alpha_deg", "s.yaml: variables[0].paths[0]:"},
      {"  - name: a\n", "  - name: a b\n", "s.yaml: variables[0].name: 'a b' must be letters, digits and _"},
      {"outputs: [shift.shift_time_s]", "outputs: [shift.shift_time_s, shift.shift_time_s]",
       "s.yaml: outputs[1]: repeats outputs[0]"},
      {"outputs: [shift.shift_time_s]", "outputs: [shift.shift_time_s]\nobjectives: [{output: a_shift_only_1_2.shift.shift_time_s, sense: up}]",
       "s.yaml: objectives[0].sense: 'up' is not allowed; allowed: min, max"},
      {"outputs: [shift.shift_time_s]", "outputs: [shift.shift_time_s]\nconstraints: [{output: a_shift_only_1_2.shift.shift_time_s}]",
       "s.yaml: constraints[0]: give min and/or max"},
      {"outputs: [shift.shift_time_s]", "outputs: [shift.shift_time_s]\nstatics_mu_factor: 0",
       "s.yaml: statics_mu_factor: must be in (0, 10]"},
      {"scenarios: [../scenarios/a_shift_only_1_2.yaml]", "scenarios: [a.yaml, b/a.yaml]",
       "s.yaml: scenarios[1].label: 'a' is used twice; give each scenario its own label"},
      {"scenarios: [../scenarios/a_shift_only_1_2.yaml]", "scenarios: []", "s.yaml: scenarios: must be a non-empty list"},
      {"name: t", "name: t\nsampler2: 1", "s.yaml: sampler2: unknown key (did you mean sampler?)"},
      {"name: t", "name: [t", "s.yaml: line "},
  };
  for (const Case& c : cases) {
    const std::string e = Error(Replace(kBase, c.from, c.to));
    EXPECT_EQ(e.rfind(c.expect, 0), 0u) << "got: " << e << "\nexpected: " << c.expect;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  EXPECT_NE(Error(Replace(kBase, "range: {min: 6, max: 14}", "range: {min: 6, max: 14, scale: logg}")).find("(did you mean log?)"),
            std::string::npos);
}

// The sampler section is read from the registry (core/common/sampler_registry.h): every kind
// is accepted by name, an unknown kind lists the registered ones, and an option a kind does
// not read names the kinds that do (or, for points, what sizes the kind instead).
TEST(StudySpec, SamplerSectionFollowsTheRegistry) {
  const std::string section = "sampler: {kind: lhs, points: 8}";
  EXPECT_EQ(Error(Replace(kBase, section, "sampler: {kind: grid, points: 8}")),
            "s.yaml: sampler.kind: 'grid' is not allowed; allowed: full_factorial, lhs, sobol, "
            "morris, saltelli");
  for (const SamplerKind* kind : SamplerKinds()) {
    const std::string points = kind->Uses("points") ? ", points: 4" : "";
    const std::string plain = "sampler: {kind: " + kind->name + points + "}";
    EXPECT_EQ(Error(Replace(kBase, section, plain)), "") << plain;
    EXPECT_EQ(ParseStudyText(Replace(kBase, section, plain), "s.yaml").sampler.kind, kind->name);
    for (const SamplerOption& o : SamplerOptions()) {
      if (kind->Uses(o.key)) continue;
      const std::string value = o.boolean ? "true" : std::to_string(o.min);
      const std::string text = Replace(
          kBase, section, "sampler: {kind: " + kind->name + points + ", " + o.key + ": " + value + "}");
      std::string users;
      for (const std::string& k : SamplerKindsUsing(o.key)) users += (users.empty() ? "" : ", ") + k;
      EXPECT_EQ(Error(text), "s.yaml: sampler." + o.key + ": not used by kind: " + kind->name +
                                 " (" + (o.required ? kind->without_points : "only by " + users) + ")")
          << text;
    }
  }
  EXPECT_EQ(Error(Replace(kBase, section, "sampler: {kind: full_factorial, points: 8}")),
            "s.yaml: sampler.points: not used by kind: full_factorial (use grid_levels or levels)");
}

TEST(StudySpec, MissingFileIsOneLine) {
  try {
    LoadStudyFile("/nonexistent/s.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/s.yaml: no such file (expected a study file (YAML))");
  }
}

TEST(StudyProgress, ReportsPointsAgainstTheTotalAndNamesFailures) {
  // The runners report through the job's observer: points done of the study's total, the
  // stored ones as done_before (not in the rate), failures in the detail.
  std::vector<JobProgress> seen;
  StudyOptions opt;
  opt.observer.progress = [&](const JobProgress& p) { seen.push_back(p); };
  StudySummary sum;
  sum.total = 100;
  sum.done_before = 10;
  sum.failed = 1;
  sum.infeasible = 2;
  ReportStudyProgress(opt, sum, 50, false);
  ReportStudyProgress(opt, sum, 100, true);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].done, 50);
  EXPECT_EQ(seen[0].total, 100);
  EXPECT_EQ(seen[0].done_before, 10);
  EXPECT_EQ(seen[0].detail, "1 failed, 2 infeasible");
  EXPECT_FALSE(seen[0].final);
  EXPECT_TRUE(seen[1].final);
  // Without an observer nothing is reported (and nothing breaks).
  ReportStudyProgress(StudyOptions{}, sum, 1, false);
  // The line the CLI's observer prints from such a report (io/progress.h).
  ProgressOptions po;
  po.label = "study";
  po.unit = "points";
  po.total = 100;
  po.done_before = 10;
  EXPECT_EQ(FormatProgressLine(po, 50, 8.0, seen[0].detail).rfind("study: 50/100 points (50.0 %), ", 0), 0u);
}

}  // namespace
}  // namespace wedgeshift
