#pragma once
// Several files of one folder replaced as one set (issue 21 §1: a study's exports, written
// beside its live results.sqlite, so the folder itself cannot be swapped as an AtomicDir).
//
//   FileSet set("runs/study", {"results.csv", "pareto.csv", "sensitivity.csv", ...});
//   WriteX(set.Stage("results.csv"));    // DIR/.results.csv.set-tmp
//   WriteY(set.Stage("pareto.csv"));
//   set.Publish();                        // every staged file in place, the others removed
//
// Publish() first writes a journal (DIR/.file-set-journal, through a rename) naming the files
// to move in and the previous ones to remove, then moves them and removes the journal. A
// writer killed before the journal leaves the previous set untouched (its staged files are
// removed by the next FileSet); killed after it, the next FileSet on DIR (constructor)
// completes the publication first. Either way the folder holds one whole set, old or new.
// The caller serialises writers (the study's store lock).
#include <string>
#include <vector>

namespace wedgeshift {

class FileSet {
 public:
  // `names`: every file the set may hold (a name not staged is removed on Publish, so a file of
  // the previous set never stays beside the new ones). Completes a killed publication.
  FileSet(const std::string& dir, std::vector<std::string> names);
  ~FileSet();  // not published: removes the staged files
  FileSet(const FileSet&) = delete;
  FileSet& operator=(const FileSet&) = delete;

  // Where to write `name` (one of the names); the final path is Final(name).
  std::string Stage(const std::string& name);
  std::string Final(const std::string& name) const;
  // Throws InputError naming the file that cannot be moved or the journal that cannot be written.
  void Publish();

  static constexpr const char* kJournal = ".file-set-journal";

 private:
  std::string dir_;
  std::vector<std::string> names_, staged_;
  bool published_ = false;
};

}  // namespace wedgeshift
