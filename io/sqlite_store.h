#pragma once
// The one SQLite layer of the toolkit: the restart files and result tables of long jobs (the
// study's results.sqlite, the design run's designs.sqlite) are SqliteStores; nothing else calls
// sqlite3_*. A store is opened or created with a WAL journal and synchronous=NORMAL (a committed
// row survives the process being killed, a batch of rows costs one commit), a 5 s busy timeout,
// and the meta(key PRIMARY KEY, value) table every kind keeps its hashes and settings in.
//
// On opening, the file is checked: not an SQLite file, or a damaged one (PRAGMA quick_check),
// or a store of another kind (a table that is neither meta nor one of `tables`) is refused with
// one line naming the file. Every other error is InputError "<path>: <what>: <sqlite's message>".
// A point is written atomically inside a SqliteTransaction: a run killed before Commit() leaves
// no part of it (SQLite's WAL rolls the open transaction back on the next open).
// One thread uses an SqliteStore and its statements.
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace wedgeshift {

class SqliteStore;

// A prepared statement of one store; finalised when it goes out of scope. Columns and
// parameters are numbered as in SQLite: parameters from 1, result columns from 0.
class SqliteStatement {
 public:
  SqliteStatement(SqliteStatement&& o) noexcept : store_(o.store_), st_(o.st_) { o.st_ = nullptr; }
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;
  SqliteStatement& operator=(SqliteStatement&&) = delete;
  ~SqliteStatement();

  SqliteStatement& BindReal(int i, double v);  // NaN is stored as NULL
  SqliteStatement& BindInt(int i, long long v);
  SqliteStatement& BindText(int i, const std::string& v);
  SqliteStatement& BindNull(int i);

  bool Step();    // true: a row is ready; false: done. Throws on an error (a damaged file too).
  void Run();     // Step() of a statement that returns no row
  void Reset();   // for the next set of bindings (they are cleared)

  bool IsNull(int col) const;
  double Real(int col) const;      // NaN for NULL
  long long Int(int col) const;    // 0 for NULL
  std::string Text(int col) const; // "" for NULL

 private:
  friend class SqliteStore;
  SqliteStatement(const SqliteStore* store, sqlite3_stmt* st) : store_(store), st_(st) {}
  const SqliteStore* store_;
  sqlite3_stmt* st_;
};

class SqliteStore {
 public:
  // `what` names the store in messages ("results store", "design store"); `tables` are the
  // tables of this kind besides meta (a file holding any other table is another kind of store).
  SqliteStore(const std::string& path, const std::string& what,
              const std::vector<std::string>& tables);
  ~SqliteStore();
  SqliteStore(const SqliteStore&) = delete;
  SqliteStore& operator=(const SqliteStore&) = delete;

  const std::string& path() const { return path_; }

  void Exec(const std::string& sql) const;                // throws on error
  SqliteStatement Prepare(const std::string& sql) const;  // throws on error
  [[noreturn]] void Fail() const;                          // throws with the connection's last error
  std::string Meta(const std::string& key) const;          // "" when absent or NULL
  void SetMeta(const std::string& key, const std::string& value) const;  // insert or replace

 private:
  std::string path_, what_;
  sqlite3* db_ = nullptr;
};

// BEGIN on construction; Commit() makes the writes durable together. Destroyed without
// Commit() (an exception on the way), the writes are rolled back: no half point is stored.
class SqliteTransaction {
 public:
  explicit SqliteTransaction(const SqliteStore& store);
  ~SqliteTransaction();
  SqliteTransaction(const SqliteTransaction&) = delete;
  SqliteTransaction& operator=(const SqliteTransaction&) = delete;
  void Commit();

 private:
  const SqliteStore& store_;
  bool open_ = true;
};

}  // namespace wedgeshift
