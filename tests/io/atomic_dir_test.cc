// AtomicDir (issue 11 §3): a folder is published whole or not at all, one writer at a time,
// and what a killed writer leaves is cleaned up by the next one.
#include "io/atomic_dir.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "tests/core/test_support/expect_input_error.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
using test_support::ExpectInputError;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

class AtomicDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("wedgeshift_atomic_dir_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(root_);
  }
  // Entries of root_ other than the lock files.
  std::vector<std::string> Siblings() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(root_)) {
      const std::string n = e.path().filename().string();
      if (n.size() < 5 || n.compare(n.size() - 5, 5, ".lock") != 0) out.push_back(n);
    }
    std::sort(out.begin(), out.end());
    return out;
  }
  // A complete folder "run" holding a = `text`.
  void Publish(const std::string& text) {
    AtomicDir d((root_ / "run").string());
    WriteText(d.Path("a.txt"), text);
    d.Commit();
  }
  fs::path root_;
};

TEST_F(AtomicDirTest, NothingIsVisibleBeforeCommitAndAllAfter) {
  {
    AtomicDir d((root_ / "run").string());
    WriteText(d.Path("a.txt"), "new");
    EXPECT_FALSE(fs::exists(root_ / "run"));
    d.Commit();
    EXPECT_TRUE(d.committed());
  }
  EXPECT_EQ(ReadText(root_ / "run/a.txt"), "new");
  EXPECT_TRUE(fs::exists(root_ / "run" / AtomicDir::kMarker));
  EXPECT_EQ(Siblings(), std::vector<std::string>{"run"});  // no staging folder left
}

TEST_F(AtomicDirTest, CommitReplacesThePreviousFolderAsAWhole) {
  {
    AtomicDir d((root_ / "run").string());
    WriteText(d.Path("a.txt"), "old");
    WriteText(d.Path("extra_from_old.txt"), "x");  // written by that run, too
    d.Commit();
  }
  {
    AtomicDir d((root_ / "run").string());
    WriteText(d.Path("a.txt"), "new");
    EXPECT_EQ(ReadText(root_ / "run/a.txt"), "old");  // readers still see the old folder
    d.Commit();
  }
  EXPECT_EQ(ReadText(root_ / "run/a.txt"), "new");
  EXPECT_FALSE(fs::exists(root_ / "run/extra_from_old.txt"));  // no mixture of the two
  EXPECT_EQ(Siblings(), std::vector<std::string>{"run"});
}

TEST_F(AtomicDirTest, AWriterThatThrowsLeavesThePreviousFolder) {
  Publish("old");
  try {
    AtomicDir d((root_ / "run").string());
    WriteText(d.Path("a.txt"), "half");
    throw std::runtime_error("write failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(ReadText(root_ / "run/a.txt"), "old");
  EXPECT_EQ(Siblings(), std::vector<std::string>{"run"});
}

TEST_F(AtomicDirTest, ASecondWriterIsRefusedWhileTheFirstHoldsTheFolder) {
  AtomicDir first((root_ / "run").string());
  ExpectInputError([&] { AtomicDir second((root_ / "run/").string()); },
                   {(root_ / "run/").string(), "another run is writing this folder",
                    "pid " + std::to_string(::getpid()), ".run.lock"});
  first.Commit();
  EXPECT_TRUE(fs::exists(root_ / "run"));
  // Other folders beside it are independent.
  EXPECT_NO_THROW(AtomicDir((root_ / "run2").string()));
}

TEST_F(AtomicDirTest, TheLockIsFreeOnceTheWriterIsGone) {
  { AtomicDir first((root_ / "run").string()); }
  EXPECT_NO_THROW(AtomicDir((root_ / "run").string()));
}

// Issue 21 §2: replace only what this tool wrote, and a legacy name only of the right kind.
TEST_F(AtomicDirTest, AUsersSubFolderNamedLikeAnOutputIsNeverDeleted) {
  fs::create_directories(root_ / "run/trajectory.csv");  // a folder, not the tool's file
  WriteText(root_ / "run/trajectory.csv/notes.txt", "mine");
  ExpectInputError([&] { AtomicDir d((root_ / "run").string(), {"trajectory.csv", "metrics.json"}); },
                   {"run", "holds files this tool did not write (trajectory.csv)"});
  EXPECT_EQ(ReadText(root_ / "run/trajectory.csv/notes.txt"), "mine");
  // A legacy folder entry is declared with a trailing '/', and then a file of that name is foreign.
  fs::remove_all(root_ / "run");
  fs::create_directories(root_ / "run");
  WriteText(root_ / "run/runs", "a file");
  ExpectInputError([&] { AtomicDir d((root_ / "run").string(), {"runs/"}); }, {"(runs)"});
}

TEST_F(AtomicDirTest, AFileAddedToAPublishedFolderIsNotDeleted) {
  Publish("old");
  WriteText(root_ / "run/notes.txt", "mine");
  fs::create_directories(root_ / "run/mine");
  ExpectInputError([&] { AtomicDir d((root_ / "run").string()); },
                   {"run", "holds files this tool did not write", "notes.txt", "mine"});
  EXPECT_EQ(ReadText(root_ / "run/notes.txt"), "mine");
  EXPECT_EQ(ReadText(root_ / "run/a.txt"), "old");
  // The marker lists what the writer published.
  const std::string marker = ReadText(root_ / "run" / AtomicDir::kMarker);
  EXPECT_NE(marker.find("\na.txt\n"), std::string::npos) << marker;
  // ... each of its kind: our file replaced by a user's folder of that name is not ours.
  fs::remove(root_ / "run/notes.txt");
  fs::remove_all(root_ / "run/mine");
  fs::remove(root_ / "run/a.txt");
  fs::create_directories(root_ / "run/a.txt");
  WriteText(root_ / "run/a.txt/kept.txt", "mine");
  ExpectInputError([&] { AtomicDir d((root_ / "run").string()); }, {"(a.txt)"});
  EXPECT_EQ(ReadText(root_ / "run/a.txt/kept.txt"), "mine");
}

TEST_F(AtomicDirTest, AFolderLockRefusesASecondHolder) {
  const std::string lock = (root_ / ".batch.lock").string();
  {
    FolderLock first((root_ / "batch").string(), lock);
    ExpectInputError([&] { FolderLock second((root_ / "batch").string(), lock); },
                     {"batch", "another run is writing this folder", ".batch.lock"});
  }
  EXPECT_NO_THROW(FolderLock((root_ / "batch").string(), lock));
}

TEST_F(AtomicDirTest, FoldersWithForeignFilesAreNotReplaced) {
  fs::create_directories(root_ / "notes");
  WriteText(root_ / "notes/todo.txt", "mine");
  ExpectInputError([&] { AtomicDir d((root_ / "notes").string()); },
                   {"notes", "holds files this tool did not write (todo.txt)"});
  EXPECT_EQ(ReadText(root_ / "notes/todo.txt"), "mine");
  // Names the caller declares (folders of an older version) may be replaced.
  {
    AtomicDir d((root_ / "notes").string(), {"todo.txt"});
    d.Commit();
  }
  EXPECT_FALSE(fs::exists(root_ / "notes/todo.txt"));
  // An empty folder may be replaced; a file may not.
  fs::create_directories(root_ / "empty");
  EXPECT_NO_THROW(AtomicDir((root_ / "empty").string()).Commit());
  WriteText(root_ / "file", "x");
  ExpectInputError([&] { AtomicDir d((root_ / "file").string()); }, {"is not a folder"});
  ExpectInputError([&] { AtomicDir d("."); }, {"name a new folder"});
  ExpectInputError([&] { AtomicDir d(".."); }, {"name a new folder"});
}

TEST_F(AtomicDirTest, AKilledWriterLeavesThePreviousFolderAndIsCleanedUpAfter) {
  Publish("old");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      AtomicDir d((root_ / "run").string());
      WriteText(d.Path("a.txt"), "half");
      (void)!::write(ready[1], "x", 1);
      ::pause();  // killed here, mid-write
    } catch (...) {
      (void)!::write(ready[1], "e", 1);
    }
    ::_exit(1);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ASSERT_EQ(c, 'x');
  // While it runs: refused.
  ExpectInputError([&] { AtomicDir d((root_ / "run").string()); }, {"another run is writing"});
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ::close(ready[0]);
  ::close(ready[1]);
  EXPECT_EQ(ReadText(root_ / "run/a.txt"), "old");
  const std::string stale = ".run.tmp-" + std::to_string(child);
  EXPECT_EQ(Siblings(), (std::vector<std::string>{stale, "run"}));
  // The next writer gets the lock and removes the stale staging folder.
  {
    AtomicDir d((root_ / "run").string());
    EXPECT_FALSE(fs::exists(root_ / stale));
    WriteText(d.Path("a.txt"), "new");
    d.Commit();
  }
  EXPECT_EQ(ReadText(root_ / "run/a.txt"), "new");
  EXPECT_EQ(Siblings(), std::vector<std::string>{"run"});
}

TEST_F(AtomicDirTest, APreviousFolderMovedAsideIsPutBack) {
  // What the fallback Commit (no RENAME_EXCHANGE) leaves if killed between its two renames.
  fs::create_directories(root_ / ".run.old-123");
  WriteText(root_ / ".run.old-123/a.txt", "old");
  WriteText(root_ / ".run.old-123" / AtomicDir::kMarker, "");
  { AtomicDir d((root_ / "run").string()); }
  EXPECT_EQ(ReadText(root_ / "run/a.txt"), "old");
  EXPECT_EQ(Siblings(), std::vector<std::string>{"run"});
}

TEST_F(AtomicDirTest, OnlyItsOwnStagingFoldersAreRemoved) {
  fs::create_directories(root_ / ".run.tmp-5.tmp-77");  // staging of a folder "run.tmp-5"
  fs::create_directories(root_ / ".run.tmp-x");          // not ours
  { AtomicDir d((root_ / "run").string()); }
  EXPECT_TRUE(fs::exists(root_ / ".run.tmp-5.tmp-77"));
  EXPECT_TRUE(fs::exists(root_ / ".run.tmp-x"));
}

TEST_F(AtomicDirTest, WriteFileAtomicallyReplacesTheFileWhole) {
  WriteText(root_ / "t.csv", "old\n");
  WriteFileAtomically((root_ / "t.csv").string(), "new\n");
  EXPECT_EQ(ReadText(root_ / "t.csv"), "new\n");
  EXPECT_EQ(Siblings(), std::vector<std::string>{"t.csv"});
  ExpectInputError([&] { WriteFileAtomically((root_ / "no/such/t.csv").string(), "x"); },
                   {"no/such/t.csv"});
}

}  // namespace
}  // namespace wedgeshift
