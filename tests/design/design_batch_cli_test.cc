// `wedgeshift design` with the sampled global stage (tests/data/design/tiny_sampled.yaml: one
// batch of 6 scrambled Sobol' designs, then the COBYLA polish) as a user runs it: --jobs 1,
// --jobs 2 and 2 MPI ranks give the same designs, calibrations and optimum bit for bit; a run
// killed with SIGKILL inside the batch resumes without losing or redoing a design.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include "tests/app/test_support/cli_text.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
using cli_text::Quote;
using cli_text::ReadText;

const std::string kSrc = WEDGESHIFT_SOURCE_DIR;
const std::string kMpiexec = WEDGESHIFT_MPIEXEC;
const std::string kProblem = kSrc + "/tests/data/design/tiny_sampled.yaml";

int RunCli(const std::string& args, std::string* output, const std::string& prefix = "") {
  const std::string log = (fs::temp_directory_path() / ("design_batch_" + std::to_string(getpid()) + ".log")).string();
  const int rc = std::system((prefix + Quote(WEDGESHIFT_CLI) + " " + args + " > " + Quote(log) + " 2>&1").c_str());
  *output = ReadText(log);
  fs::remove(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// "(rows, Σ evaluations)" of a design store, read-only (a run may be writing it).
std::pair<int, int> StoreRows(const std::string& store) {
  std::pair<int, int> out{-1, -1};
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(store.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(db, 2000);
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT count(*), coalesce(sum(evaluations), 0) FROM designs", -1, &st,
                           nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
      out = {sqlite3_column_int(st, 0), sqlite3_column_int(st, 1)};
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return out;
}

class DesignBatchCli : public ::testing::Test {
 protected:
  void SetUp() override {
    tmp_ = fs::temp_directory_path() / ("wedgeshift_design_batch_" + std::to_string(getpid()));
    fs::remove_all(tmp_);
    fs::create_directories(tmp_);
  }
  void TearDown() override { fs::remove_all(tmp_); }
  std::string Dir(const std::string& name) const { return (tmp_ / name).string(); }
  fs::path tmp_;
};

void ExpectSameOutputs(const std::string& a, const std::string& b) {
  for (const char* f : {"evaluations.csv", "pareto.csv", "design.yaml", "calibrations/up12/calibration.yaml"})
    EXPECT_EQ(ReadText(fs::path(a) / f), ReadText(fs::path(b) / f)) << f << ": " << a << " vs " << b;
  const nlohmann::json sa = nlohmann::json::parse(ReadText(fs::path(a) / "summary.json"));
  const nlohmann::json sb = nlohmann::json::parse(ReadText(fs::path(b) / "summary.json"));
  EXPECT_EQ(sa["optimum"]["objective"], sb["optimum"]["objective"]);
}

TEST_F(DesignBatchCli, ThreadsAndMpiRanksGiveTheSameDesigns) {
  std::string log;
  ASSERT_EQ(RunCli("design " + Quote(kProblem) + " --out " + Quote(Dir("j1")) + " --jobs 1", &log), 0) << log;
  const nlohmann::json s = nlohmann::json::parse(ReadText(fs::path(Dir("j1")) / "summary.json"));
  // The paper design, the 6 batch designs, then the polish.
  EXPECT_GE(s["designs_evaluated_this_run"].get<int>(), 7) << s.dump();
  ASSERT_EQ(RunCli("design " + Quote(kProblem) + " --out " + Quote(Dir("j2")) + " --jobs 2", &log), 0) << log;
  ExpectSameOutputs(Dir("j1"), Dir("j2"));
  if (kMpiexec.empty()) GTEST_SKIP() << "no mpiexec for this build (built without MPI, or a sanitizer build)";
  ASSERT_EQ(RunCli("design " + Quote(kProblem) + " --out " + Quote(Dir("mpi")), &log,
                   "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + Quote(kMpiexec) +
                       " --oversubscribe -np 2 "),
            0)
      << log;
  // Two real ranks (with MUMPS's dummy MPI first on the link line both would be rank 0 of 1).
  EXPECT_NE(log.find("2 MPI ranks share the sampled designs"), std::string::npos) << log;
  ExpectSameOutputs(Dir("j1"), Dir("mpi"));
  const auto rows = StoreRows(Dir("mpi") + ".designs.sqlite");
  EXPECT_EQ(rows.first, rows.second);  // each design written once
}

TEST_F(DesignBatchCli, KilledInsideTheBatchResumesWithoutRedoingDesigns) {
  const std::string dir = Dir("out"), store = dir + ".designs.sqlite";
  for (int round = 0; round < 2; ++round) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      execl(WEDGESHIFT_CLI, WEDGESHIFT_CLI, "design", kProblem.c_str(), "--out", dir.c_str(), "--jobs",
            "2", static_cast<char*>(nullptr));
      _exit(127);
    }
    // Killed once the store has the paper design and at least 1 (then 3) batch designs.
    for (int i = 0; i < 400; ++i) {
      usleep(20000);
      if (StoreRows(store).first >= 2 + 2 * round) break;
    }
    ::kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
  }
  const auto before = StoreRows(store);
  ASSERT_GE(before.first, 2);
  std::string log;
  ASSERT_EQ(RunCli("design " + Quote(kProblem) + " --out " + Quote(dir) + " --jobs 2", &log), 0) << log;
  EXPECT_NE(log.find("resuming with " + std::to_string(before.first) + " designs"), std::string::npos) << log;
  const auto after = StoreRows(store);
  EXPECT_EQ(after.first, after.second);  // no design evaluated twice
  const nlohmann::json s = nlohmann::json::parse(ReadText(fs::path(dir) / "summary.json"));
  EXPECT_EQ(s["designs_from_store"].get<int>(), before.first);
  EXPECT_EQ(s["designs_evaluated_this_run"].get<int>(), after.first - before.first);
  // And the resumed run's designs are those of an uninterrupted one.
  ASSERT_EQ(RunCli("design " + Quote(kProblem) + " --out " + Quote(Dir("ref")) + " --jobs 1", &log), 0) << log;
  ExpectSameOutputs(dir, Dir("ref"));
}

}  // namespace
}  // namespace wedgeshift
