#include "io/atomic_dir.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/error.h"

namespace wedgeshift {
namespace fs = std::filesystem;
namespace {

std::string Errno() { return std::strerror(errno); }

// ".NAME.tmp-<digits>" (a staging folder of NAME) or ".NAME.old-<digits>".
bool IsOwnedSibling(const std::string& entry, const std::string& prefix) {
  if (entry.size() <= prefix.size() || entry.compare(0, prefix.size(), prefix) != 0) return false;
  for (std::size_t i = prefix.size(); i < entry.size(); ++i)
    if (entry[i] < '0' || entry[i] > '9') return false;
  return true;
}

constexpr const char* kMarkerTitle =
    "written by wedgeshift (all files or none, see io/atomic_dir.h)";
constexpr const char* kMarkerListTitle = "entries:";

// The marker: its title, then (since issue 21) "entries:" and the names this tool wrote, a
// folder's with a trailing '/' (so a user's folder of a file's name is never taken for it).
void WriteMarker(const std::string& folder, const std::vector<std::string>& entries) {
  std::string text = std::string(kMarkerTitle) + "\n" + kMarkerListTitle + "\n";
  for (const std::string& e : entries) text += e + "\n";
  const std::string path = folder + "/" + AtomicDir::kMarker;
  std::ofstream marker(path, std::ios::trunc);
  marker << text;
  marker.close();
  if (!marker) throw InputError(path + ": cannot write");
}

// False for a marker of an older version (no list: every entry counts as written by us).
bool ReadMarkerList(const std::string& path, std::vector<std::string>* entries) {
  std::ifstream in(path);
  std::string line;
  bool listed = false;
  while (std::getline(in, line)) {
    if (listed) entries->push_back(line);
    listed = listed || line == kMarkerListTitle;
  }
  return listed;
}

std::vector<fs::path> OwnedSiblings(const fs::path& parent, const std::string& prefix) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec))
    if (IsOwnedSibling(it->path().filename().string(), prefix)) out.push_back(it->path());
  return out;
}

}  // namespace

FolderLock::FolderLock(const std::string& dir, const std::string& lock_path)
    : lock_path_(lock_path) {
  fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(dir + ": cannot create the lock file " + lock_path_ + ": " + Errno());
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    std::string pid;
    {
      std::ifstream in(lock_path_);
      std::getline(in, pid);
    }
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw InputError(dir + ": another run is writing this folder" +
                       (pid.empty() ? std::string() : " (pid " + pid + ")") + ", lock " +
                       lock_path_ + "; wait for it to finish or choose another folder");
    throw InputError(dir + ": cannot lock " + lock_path_ + ": " + std::strerror(err));
  }
  if (::ftruncate(fd_, 0) == 0) {
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::write(fd_, pid.data(), pid.size()) < 0) {
      // the pid is only for the message of a second writer
    }
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

AtomicDir::AtomicDir(const std::string& dir, std::vector<std::string> legacy_entries)
    : dir_(dir) {
  fs::path p = fs::path(dir).lexically_normal();
  if (!p.empty() && p.filename().empty()) p = p.parent_path();  // "runs/a/" -> "runs/a"
  const std::string name = p.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw InputError(dir + ": not a folder name that can be written as a whole; name a new "
                     "folder (e.g. runs/my_run)");
  name_ = name;
  const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
  parent_ = parent.string();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw InputError(dir + ": cannot create the parent folder " + parent_ + ": " + ec.message());

  // One writer at a time: flock on a sibling lock file (released by the kernel if we die).
  lock_ = std::make_unique<FolderLock>(dir, (parent / ("." + name + ".lock")).string());

  try {
    // Leftovers of a writer that was killed: its staging folder, and (fallback Commit only)
    // the previous folder moved aside before the new one was in place: put that one back.
    for (const fs::path& stale : OwnedSiblings(parent, "." + name + ".tmp-")) fs::remove_all(stale, ec);
    const std::vector<fs::path> old = OwnedSiblings(parent, "." + name + ".old-");
    if (!old.empty() && !fs::exists(p, ec) && old.size() == 1) fs::rename(old[0], p, ec);
    for (const fs::path& o : OwnedSiblings(parent, "." + name + ".old-")) fs::remove_all(o, ec);

    if (fs::exists(p, ec)) {
      if (!fs::is_directory(p, ec))
        throw InputError(dir + ": exists and is not a folder; choose another folder");
      // Replaced only when every entry is one this tool wrote: listed in the marker (folders
      // published since issue 21), or, without a marker, one of the legacy entries of the right
      // kind ("NAME" a regular file, "NAME/" a folder). A user's sub-folder that happens to be
      // called trajectory.csv is therefore never deleted.
      std::vector<std::string> written;
      const bool ours = fs::exists(p / kMarker, ec);
      const bool listed = ours && ReadMarkerList((p / kMarker).string(), &written);
      std::vector<std::string> foreign;
      if (!ours || listed) {
        for (fs::directory_iterator it(p, ec), end; !ec && it != end; it.increment(ec)) {
          const std::string e = it->path().filename().string();
          if (e == kMarker) continue;
          bool known = false;
          const bool is_dir = it->is_directory(ec);
          const bool is_file = it->is_regular_file(ec);
          for (const std::string& l : listed ? written : legacy_entries)
            known |= (is_file && e == l) || (is_dir && e + "/" == l);
          if (!known) foreign.push_back(e);
        }
      }
      if (!foreign.empty()) {
        std::string list;
        for (std::size_t i = 0; i < foreign.size() && i < 3; ++i)
          list += (i ? ", " : "") + foreign[i];
        if (foreign.size() > 3) list += ", ...";
        throw InputError(dir + ": exists and holds files this tool did not write (" + list +
                         "); the folder is replaced as a whole, so choose a new folder or "
                         "empty this one");
      }
    }

    staging_ = (parent / ("." + name + ".tmp-" + std::to_string(::getpid()))).string();
    fs::remove_all(staging_, ec);
    if (!fs::create_directory(staging_, ec) || ec)
      throw InputError(dir + ": cannot create the staging folder " + staging_ + ": " +
                       (ec ? ec.message() : std::string("exists")));
    WriteMarker(staging_, {});
  } catch (...) {
    if (!staging_.empty()) fs::remove_all(staging_, ec);
    throw;
  }
}

AtomicDir::~AtomicDir() {
  std::error_code ec;
  if (!committed_ && !staging_.empty()) fs::remove_all(staging_, ec);
}  // lock_ released after the staging folder is gone

void AtomicDir::Commit() {
  if (committed_) throw InputError(dir_ + ": already committed");
  const fs::path target = fs::path(parent_) / name_;
  std::error_code ec;
  std::vector<std::string> entries;
  for (fs::directory_iterator it(staging_, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename() != kMarker)
      entries.push_back(it->path().filename().string() + (it->is_directory(ec) ? "/" : ""));
  if (ec) throw InputError(dir_ + ": cannot list the staging folder " + staging_ + ": " + ec.message());
  WriteMarker(staging_, entries);
  if (!fs::exists(target, ec)) {
    if (std::rename(staging_.c_str(), target.c_str()) != 0)
      throw InputError(dir_ + ": cannot move the finished folder into place: " + Errno());
    committed_ = true;
    return;
  }
  // Swap new and old in one step; the old one is then at the staging path and removed.
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    committed_ = true;
    fs::remove_all(staging_, ec);
    return;
  }
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
    throw InputError(dir_ + ": cannot move the finished folder into place: " + Errno());
  // A file system without RENAME_EXCHANGE: move the old folder aside first. A reader may
  // briefly find no folder, never half of one; a kill in between is undone by the next writer.
  const std::string old = (fs::path(parent_) / ("." + name_ + ".old-" +
                                                std::to_string(::getpid()))).string();
  if (std::rename(target.c_str(), old.c_str()) != 0)
    throw InputError(dir_ + ": cannot move the previous folder aside: " + Errno());
  if (std::rename(staging_.c_str(), target.c_str()) != 0) {
    const std::string why = Errno();
    std::rename(old.c_str(), target.c_str());
    throw InputError(dir_ + ": cannot move the finished folder into place: " + why);
  }
  committed_ = true;
  fs::remove_all(old, ec);
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot write (" + Errno() + ")");
    out << text;
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw InputError(path + ": error while writing (" + Errno() + ")");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = Errno();
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot replace the file: " + why);
  }
}

}  // namespace wedgeshift
