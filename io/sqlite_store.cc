#include "io/sqlite_store.h"

#include <sqlite3.h>

#include <cmath>
#include <limits>

#include "core/common/error.h"

namespace wedgeshift {

SqliteStore::SqliteStore(const std::string& path, const std::string& what,
                         const std::vector<std::string>& tables)
    : path_(path), what_(what) {
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(path + ": cannot open the " + what + ": " + msg);
  }
  sqlite3_busy_timeout(db_, 5000);
  try {
    // The first read of the file: anything that is not SQLite (a CSV, a truncated header)
    // fails here with "file is not a database"; a damaged file (truncated pages, overwritten
    // bytes) is refused now rather than mid-run. Nothing is written before the checks (the
    // journal mode is a change to the file's header: it comes after them).
    SqliteStatement check = Prepare("PRAGMA quick_check(1)");
    std::string verdict = check.Step() ? check.Text(0) : "no answer";
    if (verdict != "ok") {
      for (char& c : verdict) c = c == '\n' ? ' ' : c;  // one line
      throw InputError(path + ": " + what + ": malformed: " + verdict);
    }
    // Another kind of store (designs.sqlite given where results.sqlite belongs) is refused
    // before anything is written to it.
    SqliteStatement names =
        Prepare("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'");
    while (names.Step()) {
      const std::string name = names.Text(0);
      bool known = name == "meta";
      for (const std::string& t : tables) known = known || name == t;
      if (known) continue;
      std::string expected = "meta";
      for (const std::string& t : tables) expected += ", " + t;
      throw InputError(path + ": not a " + what + " (it holds the table '" + name + "'; a " +
                       what + " has " + expected + ")");
    }
  } catch (const InputError& e) {
    sqlite3_close(db_);
    db_ = nullptr;
    const std::string msg = e.what();
    // SQLite's words for a file that is not a (whole) database, said once with the file name.
    if (msg.find("file is not a database") != std::string::npos ||
        msg.find("malformed") != std::string::npos)
    {
      const std::string prefix = path + ": " + what + ": ";
      const std::string why = msg.rfind(prefix, 0) == 0 ? msg.substr(prefix.size()) : msg;
      throw InputError(path + ": not a " + what + " or a damaged one (" + why +
                       "); delete it to start again");
    }
    throw;
  }
  Exec("PRAGMA journal_mode=WAL");  // an empty file becomes a new store
  Exec("PRAGMA synchronous=NORMAL");
  Exec("CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT)");
}

SqliteStore::~SqliteStore() {
  if (db_) sqlite3_close(db_);
}

void SqliteStore::Exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw InputError(path_ + ": " + what_ + ": " + msg);
  }
}

SqliteStatement SqliteStore::Prepare(const std::string& sql) const {
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
    sqlite3_finalize(st);
    Fail();
  }
  return SqliteStatement(this, st);
}

void SqliteStore::Fail() const { throw InputError(path_ + ": " + what_ + ": " + sqlite3_errmsg(db_)); }

std::string SqliteStore::Meta(const std::string& key) const {
  SqliteStatement st = Prepare("SELECT value FROM meta WHERE key = ?");
  st.BindText(1, key);
  return st.Step() ? st.Text(0) : std::string();
}

void SqliteStore::SetMeta(const std::string& key, const std::string& value) const {
  Prepare("INSERT OR REPLACE INTO meta(key, value) VALUES(?, ?)")
      .BindText(1, key)
      .BindText(2, value)
      .Run();
}

// ---- statements ----

SqliteStatement::~SqliteStatement() {
  if (st_) sqlite3_finalize(st_);
}

SqliteStatement& SqliteStatement::BindReal(int i, double v) {
  if (std::isnan(v)) return BindNull(i);
  if (sqlite3_bind_double(st_, i, v) != SQLITE_OK) store_->Fail();
  return *this;
}

SqliteStatement& SqliteStatement::BindInt(int i, long long v) {
  if (sqlite3_bind_int64(st_, i, static_cast<sqlite3_int64>(v)) != SQLITE_OK) store_->Fail();
  return *this;
}

SqliteStatement& SqliteStatement::BindText(int i, const std::string& v) {
  if (sqlite3_bind_text(st_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT) != SQLITE_OK)
    store_->Fail();
  return *this;
}

SqliteStatement& SqliteStatement::BindNull(int i) {
  if (sqlite3_bind_null(st_, i) != SQLITE_OK) store_->Fail();
  return *this;
}

bool SqliteStatement::Step() {
  const int rc = sqlite3_step(st_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  store_->Fail();
}

void SqliteStatement::Run() {
  while (Step()) {
  }
}

void SqliteStatement::Reset() {
  sqlite3_reset(st_);
  sqlite3_clear_bindings(st_);
}

bool SqliteStatement::IsNull(int col) const { return sqlite3_column_type(st_, col) == SQLITE_NULL; }

double SqliteStatement::Real(int col) const {
  return IsNull(col) ? std::numeric_limits<double>::quiet_NaN() : sqlite3_column_double(st_, col);
}

long long SqliteStatement::Int(int col) const { return sqlite3_column_int64(st_, col); }

std::string SqliteStatement::Text(int col) const {
  const unsigned char* t = sqlite3_column_text(st_, col);
  if (!t) return std::string();
  return std::string(reinterpret_cast<const char*>(t), static_cast<std::size_t>(sqlite3_column_bytes(st_, col)));
}

// ---- transactions ----

SqliteTransaction::SqliteTransaction(const SqliteStore& store) : store_(store) { store_.Exec("BEGIN"); }

SqliteTransaction::~SqliteTransaction() {
  if (!open_) return;
  try {
    store_.Exec("ROLLBACK");
  } catch (const InputError&) {
    // Already rolled back by SQLite (a failed COMMIT or a full disk): nothing half-written stays.
  }
}

void SqliteTransaction::Commit() {
  store_.Exec("COMMIT");
  open_ = false;
}

}  // namespace wedgeshift
