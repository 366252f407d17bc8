#pragma once
// DIR/results.sqlite: the study's restart file and its table of results (the Dakota
// restart + tabular data in one). Tables:
//   meta(key PRIMARY KEY, value): study_hash, study_file, study_text, inputs, outputs (JSON
//     lists), points (design size), evaluations_stored (a counter bumped with every row written)
//   results(point PRIMARY KEY, status, reason, wall_time_s, rank, evaluations, then one REAL
//     column per input and per output, named as in results.csv; NULL = not available)
// WAL journal, synchronous=NORMAL: a committed row survives the process being killed (the OS
// has it), and a batch of rows costs one commit. Only one thread uses a StudyStore.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "io/sqlite_store.h"
#include "studies/evaluator.h"

namespace wedgeshift {

struct StoredRow {
  long point = -1;
  std::string status, reason;
  double wall_time_s = 0;
  int rank = 0;
  int evaluations = 0;
  std::vector<double> inputs, outputs;  // NaN for NULL
};

class StudyStore {
 public:
  // Opens (creating the folder and file if needed). Throws InputError naming the file.
  explicit StudyStore(const std::string& path);
  ~StudyStore();
  StudyStore(const StudyStore&) = delete;
  StudyStore& operator=(const StudyStore&) = delete;

  bool initialised() const;  // meta has a study_hash
  // Creates the tables for these columns and records the meta data.
  void Initialise(const std::string& hash, const std::string& study_file, const std::string& text,
                  const std::vector<std::string>& inputs, const std::vector<std::string>& outputs,
                  long points);
  std::string Meta(const std::string& key) const;  // "" when absent
  std::vector<long> DonePoints() const;

  // Writes the rows in one transaction; a point already stored is overwritten and its
  // evaluations counter incremented (so a test can count repeats).
  void Write(const std::vector<EvalResult>& rows, const std::vector<std::vector<double>>& inputs);

  // All rows ordered by point; input and output columns as recorded in meta.
  std::vector<StoredRow> ReadAll() const;
  std::vector<std::string> InputNames() const;
  std::vector<std::string> OutputNames() const;

  const std::string& path() const { return store_.path(); }

 private:
  void Exec(const std::string& sql) const { store_.Exec(sql); }
  SqliteStore store_;  // WAL, meta table (io/sqlite_store.h)
  struct Cache;
  std::unique_ptr<Cache> cache_;
};

// 64-bit FNV-1a as 16 hex digits (the study hash; not cryptographic, changes are what it
// catches).
std::string HashText(const std::string& text);

// Writes results.csv from the store: point, inputs, outputs, status, reason, wall_time_s,
// rank, evaluations; numbers as the shortest text that reads back bit-exactly, empty cells for NULL.
void ExportResultsCsv(const StudyStore& store, const std::string& csv_path);

}  // namespace wedgeshift
