#pragma once
// An output folder written all-or-nothing, by one writer at a time (issue 11 §3).
//
//   AtomicDir out("runs/a");                 // lock, staging folder; throws InputError if busy
//   WriteCsv(out.Path("trajectory.csv"), ...);
//   WriteTextFile(out.Path("metrics.json"), json);
//   out.Commit();                            // runs/a is now the new folder, as a whole
//
// Layout, for a folder `P/NAME`:
//   P/.NAME.lock        the writers' lock (flock, held from the constructor to the destructor;
//                       it holds the writer's pid and stays behind, empty of meaning, after)
//   P/.NAME.tmp-<pid>   the staging folder the files are written into
//   P/NAME              replaced by the staging folder in one step on Commit()
//                       (renameat2 RENAME_EXCHANGE, then the old contents are removed)
// A reader of P/NAME therefore sees the previous complete folder or the new complete one,
// never a mixture. A writer that is killed leaves P/NAME as it was and a stale staging folder,
// which the next writer of P/NAME removes. A writer that throws before Commit() removes its
// staging folder (destructor). Not crash-safe against power loss (nothing is fsync'ed).
//
// Safety: an existing P/NAME is replaced only if it is empty, or holds nothing but what this
// tool wrote: the entries listed in its marker file kMarker (written on Commit), or, in a
// folder without a marker (written before this helper existed), the `legacy_entries` the
// caller names, each of the right kind ("NAME" a regular file, "NAME/" a folder). Anything
// else is refused, so `--out .`, `--out ~/notes` or a user's sub-folder that happens to be
// called trajectory.csv is never deleted (issue 21 §2). A marker of an older version (no
// list) still marks the whole folder as ours.
//
// One AtomicDir per folder per process; objects for different folders are independent and
// may live on different threads.
#include <memory>
#include <string>
#include <vector>

namespace wedgeshift {

// The writers' lock of a folder on its own (flock on `lock_path`, non-blocking, held for the
// object's life; the file holds the holder's pid for the message of a second writer). Throws
// InputError naming `dir` when another process holds it. AtomicDir uses one; a folder that is
// written in place (a batch's top folder around its AtomicDir sub-folders) uses it alone.
class FolderLock {
 public:
  FolderLock(const std::string& dir, const std::string& lock_path);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  std::string lock_path_;
  int fd_ = -1;
};

class AtomicDir {
 public:
  // File written into every folder this helper publishes (hidden; contents: the writer).
  static constexpr const char* kMarker = ".wedgeshift-folder";

  // Takes the lock on `dir` (non-blocking) and creates the staging folder; creates the parent
  // folders if missing. Throws InputError naming `dir` when another writer holds the lock, when
  // `dir` exists and is not a folder or holds files that may not be replaced, or when a folder
  // cannot be created.
  explicit AtomicDir(const std::string& dir, std::vector<std::string> legacy_entries = {});
  ~AtomicDir();  // not committed: removes the staging folder; always releases the lock
  AtomicDir(const AtomicDir&) = delete;
  AtomicDir& operator=(const AtomicDir&) = delete;

  const std::string& dir() const { return dir_; }          // the folder, as given
  const std::string& staging() const { return staging_; }  // where to write
  std::string Path(const std::string& name) const { return staging_ + "/" + name; }

  // Publishes the staging folder as `dir` in one rename; the previous folder is removed.
  // Throws InputError if the rename fails (then `dir` is left as it was). Once only.
  void Commit();
  bool committed() const { return committed_; }

 private:
  std::string dir_, parent_, name_, staging_;
  std::unique_ptr<FolderLock> lock_;
  bool committed_ = false;
};

// Writes `text` to `path` through a temporary sibling file and a rename: a reader sees the
// old file or the new one. Throws InputError naming `path` on failure.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace wedgeshift
