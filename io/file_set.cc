#include "io/file_set.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/atomic_dir.h"
#include "core/common/error.h"

namespace wedgeshift {
namespace fs = std::filesystem;
namespace {

std::string StagedName(const std::string& name) { return "." + name + ".set-tmp"; }

// Journal lines: "+ NAME" (move the staged file in), "- NAME" (remove the previous file).
void RollForward(const fs::path& dir) {
  const fs::path journal = dir / FileSet::kJournal;
  std::ifstream in(journal);
  if (!in) return;
  std::string line;
  std::error_code ec;
  while (std::getline(in, line)) {
    if (line.size() < 3) continue;
    const std::string name = line.substr(2);
    if (line[0] == '+' && fs::exists(dir / StagedName(name), ec)) {
      if (std::rename((dir / StagedName(name)).c_str(), (dir / name).c_str()) != 0)
        throw InputError((dir / name).string() + ": cannot move the exported file into place: " +
                         std::strerror(errno));
    } else if (line[0] == '-') {
      fs::remove(dir / name, ec);
    }
  }
  in.close();
  fs::remove(journal, ec);
}

}  // namespace

FileSet::FileSet(const std::string& dir, std::vector<std::string> names)
    : dir_(dir), names_(std::move(names)) {
  RollForward(dir_);
  std::error_code ec;
  for (const std::string& n : names_) fs::remove(fs::path(dir_) / StagedName(n), ec);
}

FileSet::~FileSet() {
  if (published_) return;
  std::error_code ec;
  for (const std::string& n : staged_) fs::remove(fs::path(dir_) / StagedName(n), ec);
}

std::string FileSet::Stage(const std::string& name) {
  bool known = false;
  for (const std::string& n : names_) known = known || n == name;
  if (!known) throw InputError(Final(name) + ": not a file of this set (internal error)");
  staged_.push_back(name);
  return (fs::path(dir_) / StagedName(name)).string();
}

std::string FileSet::Final(const std::string& name) const {
  return (fs::path(dir_) / name).string();
}

void FileSet::Publish() {
  std::ostringstream j;
  for (const std::string& n : names_) {
    bool in = false;
    for (const std::string& s : staged_) in = in || s == n;
    j << (in ? "+ " : "- ") << n << "\n";
  }
  WriteFileAtomically((fs::path(dir_) / kJournal).string(), j.str());
  published_ = true;  // from here the set is the new one, completed now or by the next writer
  RollForward(dir_);
}

}  // namespace wedgeshift
