// Issue 11 §2–3 through the built tool: run folders are all-or-nothing (two writers at once,
// a writer killed mid-write), a failed run's folder tells why and with what counters, and the
// inputs that used to stall a run are refused on one line naming the key.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/test_support/cli_text.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = fs::path(WEDGESHIFT_SOURCE_DIR);
const std::string kCli = WEDGESHIFT_CLI;

using cli_text::ReadText;

std::size_t CountLines(const fs::path& p) { return cli_text::Lines(ReadText(p)).size(); }

struct Proc {
  pid_t pid = -1;
  fs::path out, err;
};

class RunFolderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wedgeshift_run_folder_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // Starts `wedgeshift <args>` in the scratch folder (the data/ of the source tree).
  // file_size_limit > 0: the child may write no file longer than that (RLIMIT_FSIZE, with
  // SIGXFSZ ignored, so a write past it fails with EFBIG like on a full disk).
  Proc Start(const std::vector<std::string>& args, rlim_t file_size_limit = 0) {
    Proc p;
    const std::string tag = std::to_string(serial_++);
    p.out = dir_ / ("stdout" + tag + ".txt");
    p.err = dir_ / ("stderr" + tag + ".txt");
    p.pid = ::fork();
    if (p.pid == 0) {
      if (::chdir(dir_.c_str()) != 0) ::_exit(127);
      const int o = ::open(p.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(p.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(o, 1);
      ::dup2(e, 2);
      if (file_size_limit > 0) {
        ::signal(SIGXFSZ, SIG_IGN);
        const rlimit lim{file_size_limit, file_size_limit};
        ::setrlimit(RLIMIT_FSIZE, &lim);
      }
      std::vector<std::string> all = {kCli};
      all.insert(all.end(), args.begin(), args.end());
      std::vector<char*> argv;
      for (std::string& a : all) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(kCli.c_str(), argv.data());
      ::_exit(127);
    }
    return p;
  }
  static int Wait(const Proc& p) {
    int status = 0;
    ::waitpid(p.pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  int Run(const std::vector<std::string>& args, std::string* out = nullptr,
          std::string* err = nullptr) {
    const Proc p = Start(args);
    const int code = Wait(p);
    if (out) *out = ReadText(p.out);
    if (err) *err = ReadText(p.err);
    return code;
  }
  static std::string Scenario(const std::string& stem) {
    return (kSource / "data/scenarios" / (stem + ".yaml")).string();
  }
  // Waits (at most 60 s) until `p` exists with at least `bytes` bytes.
  static bool WaitForFile(const fs::path& p, std::uintmax_t bytes) {
    for (int i = 0; i < 6000; ++i) {
      std::error_code ec;
      if (fs::exists(p, ec) && fs::file_size(p, ec) >= bytes && !ec) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  // A complete folder: metrics.json of `scenario`, completed, with as many rows as it says.
  static void ExpectCompleteFolder(const fs::path& run, const std::string& scenario,
                                   std::size_t rows) {
    SCOPED_TRACE(run.string());
    const nlohmann::json m = nlohmann::json::parse(ReadText(run / "metrics.json"));
    EXPECT_EQ(m["scenario"], scenario);
    EXPECT_EQ(m["completed"], true);
    EXPECT_EQ(CountLines(run / "trajectory.csv"), rows + 1);
    EXPECT_NE(ReadText(run / "config.yaml").find("name: " + scenario), std::string::npos);
  }

  fs::path dir_;
  int serial_ = 0;
};

TEST_F(RunFolderCli, ASecondWriterIsRefusedWhileTheFirstRuns) {
  // 100 s of the fixed gear: 100001 rows, long enough to start the second writer mid-run.
  const Proc first = Start({"simulate", Scenario("gear1_throttle_steps"), "--set", "t_end_s=100",
                            "--out", "run"});
  ASSERT_TRUE(WaitForFile(dir_ / (".run.tmp-" + std::to_string(first.pid)) / "trajectory.csv",
                          1));
  std::string err;
  EXPECT_EQ(Run({"simulate", Scenario("a_shift_only_1_2"), "--out", "run"}, nullptr, &err), 1);
  EXPECT_NE(err.find("run: another run is writing this folder (pid " +
                     std::to_string(first.pid) + ")"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_EQ(Wait(first), 0) << ReadText(first.err);
  ExpectCompleteFolder(dir_ / "run", "gear1_throttle_steps", 100001);
}

TEST_F(RunFolderCli, WritersStartedTogetherNeverTearTheFolder) {
  for (int trial = 0; trial < 4; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Proc a = Start({"simulate", Scenario("a_shift_only_1_2"), "--out", "run"});
    const Proc b = Start({"simulate", Scenario("gear1_throttle_steps"), "--out", "run"});
    const int ca = Wait(a), cb = Wait(b);
    for (const auto& [code, p] : {std::pair<int, Proc>{ca, a}, {cb, b}}) {
      if (code == 0) continue;
      EXPECT_EQ(code, 1);
      EXPECT_NE(ReadText(p.err).find("another run is writing this folder"), std::string::npos)
          << ReadText(p.err);
    }
    EXPECT_TRUE(ca == 0 || cb == 0);
    // Whichever published last, the folder is one run, whole.
    const nlohmann::json m = nlohmann::json::parse(ReadText(dir_ / "run/metrics.json"));
    const bool is_a = m["scenario"] == "a_shift_only_1_2";
    ExpectCompleteFolder(dir_ / "run", is_a ? "a_shift_only_1_2" : "gear1_throttle_steps",
                         is_a ? 1201 : 2001);
  }
}

TEST_F(RunFolderCli, AWriterKilledMidWriteLeavesThePreviousFolder) {
  ASSERT_EQ(Run({"simulate", Scenario("a_shift_only_1_2"), "--out", "run"}), 0);
  ExpectCompleteFolder(dir_ / "run", "a_shift_only_1_2", 1201);
  const std::string before = ReadText(dir_ / "run/trajectory.csv");

  // 1000 s of the fixed gear (~190 MB of CSV); killed once 2 MB are written.
  const Proc long_run = Start({"simulate", Scenario("gear1_throttle_steps"), "--set",
                               "t_end_s=1000", "--out", "run"});
  const fs::path staging = dir_ / (".run.tmp-" + std::to_string(long_run.pid));
  ASSERT_TRUE(WaitForFile(staging / "trajectory.csv", 2u << 20));
  ::kill(long_run.pid, SIGKILL);
  EXPECT_EQ(Wait(long_run), -1);

  ExpectCompleteFolder(dir_ / "run", "a_shift_only_1_2", 1201);
  EXPECT_EQ(ReadText(dir_ / "run/trajectory.csv"), before);
  // The killed writer's staging folder says what it is.
  const nlohmann::json partial = nlohmann::json::parse(ReadText(staging / "metrics.json"));
  EXPECT_EQ(partial["completed"], false);
  EXPECT_NE(partial["error"].get<std::string>().find("incomplete"), std::string::npos);

  // Rerun: the lock is free, the stale staging folder goes.
  ASSERT_EQ(Run({"simulate", Scenario("gear1_throttle_steps"), "--out", "run"}), 0);
  ExpectCompleteFolder(dir_ / "run", "gear1_throttle_steps", 2001);
  EXPECT_FALSE(fs::exists(staging));
}

TEST_F(RunFolderCli, AWriteThatFailsPartWayGivesAFolderThatSaysSo) {
  ASSERT_EQ(Run({"simulate", Scenario("a_shift_only_1_2"), "--out", "run"}), 0);
  // 100 s of rows (~19 MB) into files of at most 1 MB.
  const Proc p = Start({"simulate", Scenario("gear1_throttle_steps"), "--set", "t_end_s=100",
                        "--out", "run"}, 1 << 20);
  EXPECT_EQ(Wait(p), 1);
  const std::string err = ReadText(p.err);
  EXPECT_NE(err.find("run/trajectory.csv: error while writing CSV file (File too large)"),
            std::string::npos) << err;
  // Never the new truncated trajectory beside the previous run's metrics: the folder is the
  // new run's, and its metrics.json says it is incomplete and why.
  const nlohmann::json m = nlohmann::json::parse(ReadText(dir_ / "run/metrics.json"));
  EXPECT_EQ(m["scenario"], "gear1_throttle_steps");
  EXPECT_EQ(m["completed"], false);
  EXPECT_NE(m["error"].get<std::string>().find("trajectory.csv"), std::string::npos);
  EXPECT_GT(m["solver"]["steps"].get<double>(), 0.0);
  EXPECT_NE(ReadText(dir_ / "run/config.yaml").find("t_end_s: 100"), std::string::npos);
}

TEST_F(RunFolderCli, AFailedRunPublishesItsPartialFolderWithTheRealCounters) {
  std::string out, err;
  EXPECT_EQ(Run({"simulate", Scenario("a_upshift_1_2_slope_a"), "--set", "solver.max_steps=1400",
                 "--out", "run"}, &out, &err), 1);
  EXPECT_NE(out.find("FAILED"), std::string::npos) << out;
  EXPECT_NE(out.find(" 1400 steps"), std::string::npos) << out;
  EXPECT_NE(err.find("solver.max_steps = 1400"), std::string::npos) << err;
  EXPECT_NE(err.find("partial results in run/"), std::string::npos) << err;
  const nlohmann::json m = nlohmann::json::parse(ReadText(dir_ / "run/metrics.json"));
  EXPECT_EQ(m["completed"], false);
  EXPECT_NE(m["error"].get<std::string>().find("solver.max_steps"), std::string::npos);
  EXPECT_EQ(m["solver"]["steps"], 1400.0);
  EXPECT_GT(m["solver"]["rhs_evals"].get<double>(), 1400.0);
  // As many rows as the summary line says.
  const std::size_t samples = std::stoul(out.substr(out.find("FAILED, ") + 8));
  EXPECT_GT(samples, 1000u);
  EXPECT_EQ(CountLines(dir_ / "run/trajectory.csv"), samples + 1);
}

TEST_F(RunFolderCli, InputsThatUsedToStallAreRefusedOnOneLine) {
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      {{"powertrain.shift.command_time_s=5"},
       {"a_shift_only_1_2.yaml", "powertrain.shift.command_time_s = 5 s", "t_end_s = 1.2 s"}},
      {{"powertrain.throttle={time_s: [-.inf, 1], throttle_pct: [10, 20]}"},
       {"a_shift_only_1_2.yaml", "powertrain.throttle.time_s[0]", "out of range"}},
      {{"powertrain.throttle={time_s: [0, .inf], throttle_pct: [10, 20]}"},
       {"powertrain.throttle.time_s[1]", "out of range"}},
  };
  for (const auto& [sets, parts] : cases) {
    std::vector<std::string> args = {"simulate", Scenario("a_shift_only_1_2"), "--out", "run"};
    for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
    std::string err;
    SCOPED_TRACE(sets[0]);
    EXPECT_EQ(Run(args, nullptr, &err), 1);
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    for (const std::string& p : parts) EXPECT_NE(err.find(p), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir_ / "run"));  // refused before anything is published
  }
  // A zero-length phase is skipped: the shift completes.
  ASSERT_EQ(Run({"simulate", Scenario("a_shift_only_1_2"), "--set",
                 "powertrain.shift.phases[0].duration_s=0", "--out", "run"}), 0);
  const nlohmann::json m = nlohmann::json::parse(ReadText(dir_ / "run/metrics.json"));
  EXPECT_EQ(m["shift"]["completed"], 1.0);
  bool skipped = false;
  for (const auto& e : m["events"])
    skipped |= e["what"] == "phase skipped (duration_s = 0): fill";
  EXPECT_TRUE(skipped);
}

}  // namespace
}  // namespace wedgeshift
