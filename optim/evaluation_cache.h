#pragma once
// The optimiser's evaluation cache (issue 21 §1): every evaluated point as one CSV line that
// ends with a checksum of the rest of the line, so a row torn by a kill or a full disk, or
// altered afterwards, is detected, dropped and recomputed, never trusted.
//
//   # wedgeshift optimise evaluation cache v2, problem <fingerprint>
//   x_bits,ok,objective,g0,...,g<m-1>,reason,row_fnv1a
//   3fb999999999999a:4072c00000000000,1,2.69783,-0.2,...,,9c1e0b3a44d2f871
//
// x_bits are the exact bits of x (the lookup key); numbers are written with the fewest digits
// that read back to the same double, so a value from the cache is bit for bit the value that was
// computed. The checksum is FNV-1a (core/common/hash.h) of everything before the last comma.
// Opening rewrites the file with only the verified rows (through a temporary file and a
// rename), so later appends start on a whole line; every write error is an InputError naming
// the file (a cache that silently stops growing would make a resumed run lie about its work).
//
// Single writer: the optimise command holds its output folder's lock (io/atomic_dir.h)
// for as long as the cache is open.
#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "optim/nlp.h"

namespace wedgeshift {

class EvaluationCache {
 public:
  // Opens (creates) `path` for a problem of `num_constraints` constraints identified by
  // `fingerprint`. Rows come from `path`, or from `seed_path` when `path` does not exist (a
  // published copy); a file of another problem or format contributes nothing and is replaced.
  EvaluationCache(const std::string& path, const std::string& fingerprint,
                  std::size_t num_constraints, const std::string& seed_path = "");
  ~EvaluationCache();
  EvaluationCache(const EvaluationCache&) = delete;
  EvaluationCache& operator=(const EvaluationCache&) = delete;

  // The verified rows, by key, and how many lines failed the check (dropped).
  const std::map<std::string, PointValue>& loaded() const { return loaded_; }
  std::size_t dropped() const { return dropped_; }
  const std::string& path() const { return path_; }

  // Appends the rows in one write. Throws InputError naming the file on any error (then the
  // last line may be torn; the next open drops it).
  void Append(const std::vector<std::pair<std::string, PointValue>>& rows);

  // Writes the file's published copy to `dst`: the header, then the rows sorted (by x_bits)
  // and each once. The file itself is in evaluation order, which auto's basins polished in
  // parallel interleave; the copy is the same for any thread count. InputError naming the
  // file when it cannot be read or `dst` written.
  void Publish(const std::string& dst) const;

  // One row as written (with its checksum and newline), and its inverse: false when the line
  // is not a whole, verified row of `num_constraints` constraints.
  static std::string FormatRow(const std::string& key, const PointValue& v);
  static bool ParseRow(const std::string& line, std::size_t num_constraints, std::string* key,
                       PointValue* v);
  static std::string Header(const std::string& fingerprint, std::size_t num_constraints);

 private:
  std::string path_;
  int fd_ = -1;
  std::map<std::string, PointValue> loaded_;
  std::size_t dropped_ = 0;
};

}  // namespace wedgeshift
