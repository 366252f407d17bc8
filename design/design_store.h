#pragma once
// DIR/designs.sqlite: every evaluated design of a design run, the restart file of
// `wedgeshift design`. Tables:
//   meta(key PRIMARY KEY, value): problem_hash (of the problem file and every file it names)
//   designs(key PRIMARY KEY, seq, record, evaluations): key = the rounded design's exact bits,
//     record = the DesignRecord as JSON (numbers round-trip exactly), evaluations = how many
//     times the key was written (1 unless a design was evaluated twice: the resume test counts)
// WAL journal; each record is committed before the search goes on, so a run killed at any
// moment loses at most the designs in flight. One thread uses a DesignStore.
#include <string>
#include <vector>

#include "io/sqlite_store.h"
#include "design/design_engine.h"

namespace wedgeshift {

class DesignStore {
 public:
  // Opens or creates `path`. A store of another problem (hash) is refused, naming the file,
  // unless `restart` (then it is emptied). Throws InputError.
  DesignStore(const std::string& path, const std::string& problem_hash, bool restart);

  void Put(const std::string& key, const DesignRecord& r);
  std::vector<std::pair<std::string, DesignRecord>> All() const;  // by seq
  long TotalWrites() const;  // Σ evaluations (== rows when nothing was evaluated twice)
  const std::string& path() const { return store_.path(); }

 private:
  SqliteStore store_;  // WAL, meta table (io/sqlite_store.h)
};

std::string RecordToJson(const DesignRecord& r);
DesignRecord RecordFromJson(const std::string& json);

}  // namespace wedgeshift
