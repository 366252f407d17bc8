// FileSet (issue 21 §1): a study's exports replaced as one set beside its live store; a writer
// killed before its journal leaves the old set, killed after it the next FileSet completes the
// new one, and a file of the old set that the new one lacks never stays beside it.
#include "io/file_set.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class FileSetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("wedgeshift_file_set_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "results.csv") << "old";
    std::ofstream(dir_ / "pareto.csv") << "old";
    std::ofstream(dir_ / "results.sqlite") << "store";  // not part of the set
  }
  void TearDown() override { fs::remove_all(dir_); }
  const std::vector<std::string> kNames = {"results.csv", "pareto.csv", "report.html"};
  fs::path dir_;
};

TEST_F(FileSetTest, PublishReplacesTheWholeSetAndRemovesWhatTheNewSetLacks) {
  {
    FileSet set(dir_.string(), kNames);
    std::ofstream(set.Stage("results.csv")) << "new";
    std::ofstream(set.Stage("report.html")) << "new";
    EXPECT_EQ(ReadText(dir_ / "results.csv"), "old");  // nothing visible before Publish
    set.Publish();
  }
  EXPECT_EQ(ReadText(dir_ / "results.csv"), "new");
  EXPECT_EQ(ReadText(dir_ / "report.html"), "new");
  EXPECT_FALSE(fs::exists(dir_ / "pareto.csv")) << "the old set's pareto.csv beside the new results";
  EXPECT_EQ(ReadText(dir_ / "results.sqlite"), "store");
  EXPECT_FALSE(fs::exists(dir_ / FileSet::kJournal));
}

TEST_F(FileSetTest, AWriterKilledBeforeItsJournalLeavesTheOldSet) {
  {
    FileSet set(dir_.string(), kNames);
    std::ofstream(set.Stage("results.csv")) << "half";
  }  // destroyed without Publish (an exception): its staged file goes
  std::ofstream(dir_ / ".pareto.csv.set-tmp") << "half";  // a kill's leftover, no journal
  FileSet next(dir_.string(), kNames);
  EXPECT_EQ(ReadText(dir_ / "results.csv"), "old");
  EXPECT_EQ(ReadText(dir_ / "pareto.csv"), "old");
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".set-tmp"), std::string::npos) << e.path();
}

TEST_F(FileSetTest, AWriterKilledAfterItsJournalIsCompletedByTheNextOne) {
  // What a kill between the journal and the moves leaves: staged files and the journal.
  std::ofstream(dir_ / ".results.csv.set-tmp") << "new";
  std::ofstream(dir_ / FileSet::kJournal) << "+ results.csv\n- pareto.csv\n- report.html\n";
  FileSet next(dir_.string(), kNames);
  EXPECT_EQ(ReadText(dir_ / "results.csv"), "new");
  EXPECT_FALSE(fs::exists(dir_ / "pareto.csv"));
  EXPECT_FALSE(fs::exists(dir_ / FileSet::kJournal));
}

}  // namespace
}  // namespace wedgeshift
