// The one SQLite layer (io/sqlite_store.h) the study and design stores are built on: a WAL
// journal, the meta table, statements and transactions, errors that name the file and the
// store, and the checks on opening (not SQLite, damaged, another kind of store).
#include "io/sqlite_store.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/error.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;

fs::path TempDir() {
  const fs::path d = fs::temp_directory_path() / ("wedgeshift_sqlite_store_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A store of points as the study and design stores keep them: one row per finished point.
const std::vector<std::string> kPointTables = {"points"};
struct Points {
  explicit Points(const std::string& path) : store(path, "test store", kPointTables) {
    store.Exec("CREATE TABLE IF NOT EXISTS points(point INTEGER PRIMARY KEY, part INTEGER, "
               "x REAL, note TEXT)");
  }
  SqliteStore store;
};

std::vector<long long> DonePoints(const SqliteStore& s) {
  std::vector<long long> out;
  SqliteStatement st = s.Prepare("SELECT point FROM points ORDER BY point");
  while (st.Step()) out.push_back(st.Int(0));
  return out;
}

void PutPoint(const SqliteStore& s, long long point, double x, const std::string& note) {
  SqliteTransaction tx(s);
  s.Prepare("INSERT INTO points(point, part, x, note) VALUES(?, 0, ?, ?)")
      .BindInt(1, point)
      .BindReal(2, x)
      .BindText(3, note)
      .Run();
  tx.Commit();
}

std::string ErrorOpening(const std::string& path, const std::string& what,
                         const std::vector<std::string>& tables) {
  try {
    SqliteStore s(path, what, tables);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SqliteStore, WalJournalAndMetaSurviveReopening) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "x.sqlite").string();
  {
    SqliteStore s(path, "test store", {});
    EXPECT_EQ(s.path(), path);
    EXPECT_EQ(s.Meta("hash"), "");
    s.SetMeta("hash", "abc");
    s.SetMeta("hash", "def");  // replaced, not a second row
    s.SetMeta("quote", "it's");
    SqliteStatement st = s.Prepare("PRAGMA journal_mode");
    ASSERT_TRUE(st.Step());
    EXPECT_EQ(st.Text(0), "wal");
  }
  SqliteStore again(path, "test store", {});
  EXPECT_EQ(again.Meta("hash"), "def");
  EXPECT_EQ(again.Meta("quote"), "it's");
  fs::remove_all(dir);
}

TEST(SqliteStore, ErrorsNameTheFileAndTheStore) {
  const fs::path dir = TempDir();
  const std::string missing =
      ErrorOpening((dir / "no_such_folder" / "x.sqlite").string(), "test store", {});
  EXPECT_NE(missing.find("no_such_folder/x.sqlite: cannot open the test store: "), std::string::npos)
      << missing;
  SqliteStore s((dir / "y.sqlite").string(), "test store", {});
  try {
    s.Exec("SELECT * FROM missing_table");
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("y.sqlite: test store: no such table: missing_table"), std::string::npos) << m;
  }
  try {
    s.Prepare("SELECT no_column FROM meta");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("y.sqlite: test store: no such column: no_column"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(SqliteStore, CreateReopenAndResumeFromTheDonePoints) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "p.sqlite").string();
  {
    Points points(path);
    SqliteStore& s = points.store;
    EXPECT_TRUE(DonePoints(s).empty());
    PutPoint(s, 3, 0.1, "a \"quoted\", comma'd note");
    PutPoint(s, 0, std::nan(""), "");
  }
  Points points(path);
    SqliteStore& s = points.store;  // resume: the finished points are read back, in order
  EXPECT_EQ(DonePoints(s), (std::vector<long long>{0, 3}));
  PutPoint(s, 1, -2.5e-300, "x");
  EXPECT_EQ(DonePoints(s), (std::vector<long long>{0, 1, 3}));
  SqliteStatement st = s.Prepare("SELECT point, x, note FROM points ORDER BY point");
  ASSERT_TRUE(st.Step());
  EXPECT_TRUE(st.IsNull(1));  // NaN is stored as NULL and read back as NaN
  EXPECT_TRUE(std::isnan(st.Real(1)));
  EXPECT_EQ(st.Text(2), "");
  ASSERT_TRUE(st.Step());
  EXPECT_EQ(st.Real(1), -2.5e-300);  // bit for bit
  ASSERT_TRUE(st.Step());
  EXPECT_EQ(st.Real(1), 0.1);
  EXPECT_EQ(st.Text(2), "a \"quoted\", comma'd note");
  EXPECT_FALSE(st.Step());
  fs::remove_all(dir);
}

TEST(SqliteStore, AStoreOfAnotherKindIsRefusedAndLeftAsItWas) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "designs.sqlite").string();
  {
    SqliteStore d(path, "design store", {"designs"});
    d.Exec("CREATE TABLE designs(key TEXT PRIMARY KEY)");
    d.Exec("INSERT INTO designs VALUES('a')");
  }
  const std::string m = ErrorOpening(path, "results store", {"results"});
  EXPECT_EQ(m, path + ": not a results store (it holds the table 'designs'; a results store has "
                      "meta, results)");
  SqliteStore d(path, "design store", {"designs"});  // untouched: its kind still opens it
  SqliteStatement st = d.Prepare("SELECT COUNT(*) FROM designs");
  ASSERT_TRUE(st.Step());
  EXPECT_EQ(st.Int(0), 1);
  fs::remove_all(dir);
}

TEST(SqliteStore, AFileThatIsNotSqliteIsRefusedInOneLine) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "results.sqlite").string();
  std::ofstream(path) << "point,x\n0,1.5\n1,2.5\n";
  const std::string m = ErrorOpening(path, "results store", {"results"});
  EXPECT_EQ(m, path + ": not a results store or a damaged one (file is not a database); delete "
                      "it to start again");
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "point,x");  // nothing was written to it
  fs::remove_all(dir);
}

TEST(SqliteStore, ATruncatedStoreIsRefusedInOneLineNamingTheFile) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "results.sqlite").string();
  {
    Points points(path);
    SqliteStore& s = points.store;
    SqliteTransaction tx(s);
    SqliteStatement st = s.Prepare("INSERT INTO points(point, part, x, note) VALUES(?, 0, ?, ?)");
    for (int i = 0; i < 2000; ++i) {
      st.BindInt(1, i).BindReal(2, i * 0.5).BindText(3, std::string(200, 'a' + i % 26)).Run();
      st.Reset();
    }
    tx.Commit();
  }  // the last connection closes: the WAL is checkpointed into the file
  ASSERT_FALSE(fs::exists(path + "-wal"));
  const auto size = fs::file_size(path);
  ASSERT_GT(size, 100000u);
  fs::resize_file(path, size / 2);  // a copy cut short, a full disk
  const std::string m = ErrorOpening(path, "test store", kPointTables);
  EXPECT_EQ(m.rfind(path + ": not a test store or a damaged one (", 0), 0u) << m;
  EXPECT_NE(m.find("); delete it to start again"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  fs::remove_all(dir);
}

TEST(SqliteStore, ATransactionLeftByAnExceptionLeavesNoHalfPoint) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "p.sqlite").string();
  Points points(path);
    SqliteStore& s = points.store;
  PutPoint(s, 0, 1.0, "whole");
  try {
    SqliteTransaction tx(s);
    s.Prepare("INSERT INTO points(point, part, x) VALUES(1, 0, 2.0)").Run();
    throw std::runtime_error("the second part of point 1 failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(DonePoints(s), (std::vector<long long>{0}));
  PutPoint(s, 1, 2.0, "retried");  // the store takes the point again
  EXPECT_EQ(DonePoints(s), (std::vector<long long>{0, 1}));
  fs::remove_all(dir);
}

TEST(SqliteStore, AProcessKilledInsideATransactionLeavesNoHalfPoint) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "p.sqlite").string();
  {
    Points points(path);
    SqliteStore& s = points.store;
    PutPoint(s, 0, 1.0, "whole");
  }
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // A point of many rows, big enough that SQLite spills uncommitted pages to the WAL, then
    // SIGKILL before COMMIT: no destructor, no rollback, as when a run is killed.
    Points points(path);
    SqliteStore& s = points.store;
    s.Exec("PRAGMA cache_size=10");
    SqliteTransaction tx(s);
    SqliteStatement st = s.Prepare("INSERT INTO points(point, part, x, note) VALUES(?, ?, 0, ?)");
    for (int part = 0; part < 500; ++part) {
      st.BindInt(1, 1000 + part).BindInt(2, part).BindText(3, std::string(1000, 'k')).Run();
      st.Reset();
    }
    ::raise(SIGKILL);
    ::_exit(3);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_EQ(WTERMSIG(status), SIGKILL);
  ASSERT_TRUE(fs::exists(path + "-wal"));
  EXPECT_GT(fs::file_size(path + "-wal"), 0u);  // the killed transaction reached the disk
  Points points(path);
    SqliteStore& s = points.store;  // opens (quick_check passes) and holds only the committed point
  EXPECT_EQ(DonePoints(s), (std::vector<long long>{0}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wedgeshift
