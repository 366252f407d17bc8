// Per-point calibration (issue 9): a study whose points are each judged with their own best
// calibration (an optim/ problem file, BOBYQA with a tiny cap), run as a user runs it. The
// calibrated objective is <= the initial calibration's at every point; the initial one equals
// the problem's weighted sum recomputed from a plain (uncalibrated) study of the same points,
// and the calibrated one the sum recomputed from the calibrated run's outputs; --jobs 1, 2 and
// 2 MPI ranks agree bit for bit; an infeasible calibration makes the point infeasible with the
// violated constraint; a bad problem file is one line naming the file and the key.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = fs::path(WEDGESHIFT_SOURCE_DIR);
const std::string kCli = WEDGESHIFT_CLI;
const std::string kMpiexec = WEDGESHIFT_MPIEXEC;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, sep)) out.push_back(item);
  return out;
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// One CSV line into cells (RFC 4180 quotes: a reason may hold commas).
std::vector<std::string> CsvCells(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// results.csv as rows of column -> text.
std::vector<std::map<std::string, std::string>> Table(const fs::path& csv) {
  const std::vector<std::string> lines = Split(ReadText(csv), '\n');
  std::vector<std::map<std::string, std::string>> rows;
  if (lines.empty()) return rows;
  const std::vector<std::string> head = CsvCells(lines[0]);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> cells = CsvCells(lines[i]);
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < head.size() && k < cells.size(); ++k) row[head[k]] = cells[k];
    rows.push_back(row);
  }
  return rows;
}

// results.csv without the run-dependent columns (wall_time_s, rank, evaluations: the last three).
std::string Results(const fs::path& dir) {
  std::string out;
  for (std::string line : Split(ReadText(dir / "results.csv"), '\n')) {
    for (int i = 0; i < 3; ++i) line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

// Two free knots of the inertia phase's on-coming F_n profile; shift time + clutch heat, with
// the motor current limit as the constraint (data/optim/upshift_1_2_slope_a.yaml, smaller).
std::string ProblemText(double current_max_A = 4.0) {
  return "name: tiny_calibration\n"
         "scenario: " + (kSource / "data/scenarios/a_shift_only_1_2.yaml").string() + "\n"
         "variables:\n"
         "  - {parameter: \"powertrain.shift.phases.inertia.oncoming_force.F_n_N[1]\", lower: 600, upper: 2500}\n"
         "  - {parameter: \"powertrain.shift.phases.inertia.oncoming_force.F_n_N[2]\", lower: 800, upper: 3000}\n"
         "objective:\n"
         "  - {metric: shift.shift_time_s, reference: 0.424, weight: 1}\n"
         "  - {metric: shift.friction_energy.CB26_J, reference: 3510, weight: 1}\n"
         "constraints:\n"
         "  - {metric: shift.peak_current_A, max: " + std::to_string(current_max_A) + "}\n"
         "solver: {name: ipopt, max_evaluations: 300}\n";  // the study overrides both
}

// Two points (alpha 8 and 12 degrees at n = 160).
std::string StudyText(const std::string& calibration) {
  return "name: tiny_nested\n"
         "scenarios:\n"
         "  - label: up12\n"
         "    file: " + (kSource / "data/scenarios/a_shift_only_1_2.yaml").string() + "\n"
         "variables:\n"
         "  - name: alpha_deg\n"
         "    path: powertrain.wedge_actuators[0].hardware.alpha_deg\n"
         "    levels: [8, 12]\n"
         "  - name: n\n"
         "    path: powertrain.wedge_actuators[0].hardware.n\n"
         "    levels: [160]\n"
         "sampler: {kind: full_factorial}\n"
         "outputs: [shift.shift_time_s, shift.friction_energy.CB26_J, shift.peak_current_A]\n" +
         calibration;
}

const std::string kCalibration =
    "calibration: {problem: p.yaml, solver: \"nlopt:LN_BOBYQA\", max_evaluations: 8}\n";

class NestedCalibration : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("wedgeshift_nested_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  int Run(const std::string& args, std::string* err, const std::string& prefix = "") {
    const fs::path e = dir_ / "stderr.txt";
    const std::string cmd = "cd " + Quote(dir_.string()) + " && " + prefix + Quote(kCli) + " " +
                            args + " >/dev/null 2>" + Quote(e.string());
    const int status = std::system(cmd.c_str());
    *err = ReadText(e);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  fs::path dir_;
};

double Num(const std::map<std::string, std::string>& row, const std::string& col) {
  const auto it = row.find(col);
  EXPECT_NE(it, row.end()) << col;
  return it == row.end() ? NAN : std::stod(it->second);
}

TEST_F(NestedCalibration, EachPointGetsItsOwnBetterCalibrationSameWithJobsAndRanks) {
  WriteText(dir_ / "p.yaml", ProblemText());
  WriteText(dir_ / "s.yaml", StudyText(kCalibration));
  WriteText(dir_ / "plain.yaml", StudyText(""));
  std::string err;
  ASSERT_EQ(Run("study s.yaml --out j1 --jobs 1", &err), 0) << err;
  ASSERT_EQ(Run("study s.yaml --out j2 --jobs 2", &err), 0) << err;
  ASSERT_EQ(Run("study plain.yaml --out plain --jobs 1", &err), 0) << err;
  EXPECT_EQ(Results(dir_ / "j1"), Results(dir_ / "j2"));
  if (!kMpiexec.empty()) {
    ASSERT_EQ(Run("study s.yaml --out mpi", &err,
                  "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + Quote(kMpiexec) +
                      " --oversubscribe -np 2 "),
              0)
        << err;
    EXPECT_EQ(Results(dir_ / "j1"), Results(dir_ / "mpi"));
  }
  const auto cal = Table(dir_ / "j1" / "results.csv");
  const auto plain = Table(dir_ / "plain" / "results.csv");
  ASSERT_EQ(cal.size(), 2u);
  ASSERT_EQ(plain.size(), 2u);
  const auto objective = [](const std::map<std::string, std::string>& r) {
    return Num(r, "up12.shift.shift_time_s") / 0.424 + Num(r, "up12.shift.friction_energy.CB26_J") / 3510;
  };
  for (std::size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(cal[i].at("status"), "ok") << cal[i].at("reason");
    EXPECT_EQ(cal[i].at("alpha_deg"), plain[i].at("alpha_deg"));
    const double f = Num(cal[i], "up12.calibration.objective");
    const double f0 = Num(cal[i], "up12.calibration.objective_initial");
    EXPECT_LE(f, f0);
    // The initial calibration is the uncalibrated design: the plain study's outputs give f0.
    EXPECT_NEAR(f0, objective(plain[i]), 1e-9 * f0);
    // The study's outputs are those of the optimised calibration.
    EXPECT_NEAR(f, objective(cal[i]), 1e-9 * f);
    EXPECT_LE(Num(cal[i], "up12.shift.peak_current_A"), 4.0 * (1 + 1e-6));
    const double evals = Num(cal[i], "up12.calibration.evaluations");
    EXPECT_GE(evals, 2);
    EXPECT_LE(evals, 8 + 2);  // the cap (a started stencil may complete)
    EXPECT_EQ(Num(cal[i], "up12.calibration.feasible"), 1.0);
    const double code = Num(cal[i], "up12.calibration.status_code");
    EXPECT_TRUE(code == 0.0 || code == 1.0) << code;
  }
}

TEST_F(NestedCalibration, NoFeasibleCalibrationMakesThePointInfeasibleWithTheConstraint) {
  WriteText(dir_ / "p.yaml", ProblemText(0.5));  // 0.5 A: no calibration shifts within it
  WriteText(dir_ / "s.yaml", StudyText(kCalibration));
  std::string err;
  ASSERT_EQ(Run("study s.yaml --out o --jobs 2", &err), 0) << err;
  for (const auto& row : Table(dir_ / "o" / "results.csv")) {
    EXPECT_EQ(row.at("status"), "infeasible");
    EXPECT_NE(row.at("reason").find("calibration"), std::string::npos) << row.at("reason");
    EXPECT_NE(row.at("reason").find("shift.peak_current_A"), std::string::npos) << row.at("reason");
    EXPECT_EQ(Num(row, "up12.calibration.feasible"), 0.0);
  }
}

TEST_F(NestedCalibration, BadProblemFileIsOneLineNamingFileAndKey) {
  struct Case {
    std::string problem, calibration, expect;
  };
  const std::string good = ProblemText();
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  const std::vector<Case> cases = {
      {replaced("objective:", "objectiv:"), kCalibration, "s.yaml: calibration.problem: p.yaml: objectiv"},
      {replaced("oncoming_force.F_n_N[2]", "oncoming_force.F_nn_N[2]"), kCalibration,
       "s.yaml: calibration.problem: p.yaml: variables[1].parameter"},
      {replaced("shift.friction_energy.CB26_J", "shift.friction_energy.CB99_J"), kCalibration,
       "p.yaml: objective[1].metric"},
      {good, "calibration: {problem: nowhere.yaml}\n", "s.yaml: calibration.problem: nowhere.yaml"},
      {good, "calibration: {problem: p.yaml, solver: \"nlopt:LN_BOBYQAX\"}\n",
       "s.yaml: calibration.solver: 'nlopt:LN_BOBYQAX' is not a solver"},
      {good, "calibration: {problem: p.yaml, max_evals: 3}\n", "s.yaml: calibration.max_evals: unknown key"},
  };
  for (const Case& c : cases) {
    WriteText(dir_ / "p.yaml", c.problem);
    WriteText(dir_ / "s.yaml", StudyText(c.calibration));
    std::string err;
    EXPECT_EQ(Run("study s.yaml --out e --jobs 1", &err), 1) << c.expect;
    EXPECT_EQ(Split(err, '\n').size(), 1u) << err;
    EXPECT_NE(err.find(c.expect), std::string::npos) << "got: " << err << "expected: " << c.expect;
  }
}

}  // namespace
}  // namespace wedgeshift
