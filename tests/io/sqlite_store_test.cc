// The SQLite plumbing the study and design stores share (io/sqlite_store.h): a WAL
// journal, the meta table, and errors that name the file and the store.
#include "io/sqlite_store.h"

#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <string>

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

TEST(SqliteStore, WalJournalAndMetaSurviveReopening) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "x.sqlite").string();
  {
    SqliteStore s(path, "test store");
    EXPECT_EQ(s.path(), path);
    EXPECT_EQ(s.Meta("hash"), "");
    s.SetMeta("hash", "abc");
    s.SetMeta("hash", "def");  // replaced, not a second row
    s.SetMeta("quote", "it's");
    sqlite3_stmt* st = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(s.db(), "PRAGMA journal_mode", -1, &st, nullptr), SQLITE_OK);
    ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(sqlite3_column_text(st, 0))), "wal");
    sqlite3_finalize(st);
  }
  SqliteStore again(path, "test store");
  EXPECT_EQ(again.Meta("hash"), "def");
  EXPECT_EQ(again.Meta("quote"), "it's");
  fs::remove_all(dir);
}

TEST(SqliteStore, ErrorsNameTheFileAndTheStore) {
  const fs::path dir = TempDir();
  try {
    SqliteStore s((dir / "no_such_folder" / "x.sqlite").string(), "test store");
    FAIL() << "opened a file in a missing folder";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no_such_folder/x.sqlite: cannot open the test store: "), std::string::npos)
        << m;
  }
  SqliteStore s((dir / "y.sqlite").string(), "test store");
  try {
    s.Exec("SELECT * FROM missing_table");
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("y.sqlite: test store: no such table: missing_table"), std::string::npos) << m;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wedgeshift
