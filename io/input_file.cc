#include "io/input_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {
namespace {

std::string MiB(std::uintmax_t bytes) { return FormatRounded(static_cast<double>(bytes) / (1 << 20)) + " MiB"; }

}  // namespace

std::string InputFileProblem(const std::string& path, const std::string& what,
                             std::uintmax_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return "no such file (expected " + what + ")";
    return "cannot open " + what + " (" + std::strerror(errno) + ")";
  }
  if (S_ISDIR(st.st_mode)) return "it is a directory; expected " + what;
  const char* kind = S_ISFIFO(st.st_mode) ? "a FIFO (named pipe)"
                     : S_ISCHR(st.st_mode)  ? "a character device"
                     : S_ISBLK(st.st_mode)  ? "a block device"
                     : S_ISSOCK(st.st_mode) ? "a socket"
                     : S_ISREG(st.st_mode)  ? nullptr
                                            : "not a regular file";
  if (kind != nullptr) return "it is " + std::string(kind) + ", not a regular file; expected " + what;
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    return "it is " + MiB(static_cast<std::uintmax_t>(st.st_size)) + ", above the limit of " +
           MiB(max_bytes) + " for " + what;
  return "";
}

void CheckInputFile(const std::string& path, const std::string& what, std::uintmax_t max_bytes) {
  const std::string why = InputFileProblem(path, what, max_bytes);
  if (!why.empty()) throw InputError(path + ": " + why);
}

std::string ReadInputFile(const std::string& path, const std::string& what,
                          std::uintmax_t max_bytes) {
  CheckInputFile(path, what, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open " + what + " (" + std::strerror(errno) + ")");
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read error (" + std::string(std::strerror(errno)) + ")");
  return buf.str();
}

}  // namespace wedgeshift
