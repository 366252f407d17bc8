#pragma once
// One SQLite file of a long job (the study's results.sqlite, the design run's designs.sqlite):
// opened or created with a WAL journal and synchronous=NORMAL (a committed row survives the
// process being killed, a batch of rows costs one commit), a 5 s busy timeout, and the
// meta(key PRIMARY KEY, value) table both keep their hashes and settings in. Errors are
// InputError naming the file and the store: "<path>: <what>: <sqlite's message>". One thread
// uses an SqliteStore.
#include <string>

struct sqlite3;

namespace wedgeshift {

class SqliteStore {
 public:
  // `what` names the store in messages ("results store", "design store").
  SqliteStore(const std::string& path, const std::string& what);
  ~SqliteStore();
  SqliteStore(const SqliteStore&) = delete;
  SqliteStore& operator=(const SqliteStore&) = delete;

  sqlite3* db() const { return db_; }
  const std::string& path() const { return path_; }

  void Exec(const std::string& sql) const;        // throws on error
  [[noreturn]] void Fail() const;                  // throws with the connection's last error
  std::string Meta(const std::string& key) const;  // "" when absent or NULL
  void SetMeta(const std::string& key, const std::string& value) const;  // insert or replace

 private:
  std::string path_, what_;
  sqlite3* db_ = nullptr;
};

}  // namespace wedgeshift
