#pragma once
// Shared by the libFuzzer targets of tests/fuzz (see README "Fuzzing"). A target feeds the
// input to one reader and calls it a finding when anything but an InputError comes out: a
// crash, a sanitizer report, another exception (std::terminate -> abort), a leak or a hang.
// Targets never write files: input that a reader wants as a file goes into an anonymous
// in-memory file (memfd), addressed as /proc/self/fd/<n>.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/common/error.h"

namespace wedgeshift::fuzz {

inline std::string AsText(const uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// The repository's data/ folder, so relative component names in the input resolve.
inline std::string DataDir() { return std::string(WEDGESHIFT_SOURCE_DIR) + "/data"; }

// An in-memory file holding `content`; closed (and gone) when this goes out of scope.
class MemFile {
 public:
  explicit MemFile(const std::string& content) {
    fd_ = memfd_create("wedgeshift_fuzz", MFD_CLOEXEC);
    if (fd_ < 0) std::abort();
    std::size_t done = 0;
    while (done < content.size()) {
      const ssize_t n = write(fd_, content.data() + done, content.size() - done);
      if (n <= 0) std::abort();
      done += static_cast<std::size_t>(n);
    }
  }
  ~MemFile() { close(fd_); }
  MemFile(const MemFile&) = delete;
  MemFile& operator=(const MemFile&) = delete;
  std::string path() const { return "/proc/self/fd/" + std::to_string(fd_); }

 private:
  int fd_ = -1;
};

// Lines of `text` that start with `prefix`, without it (e.g. the "#set " lines of a scenario).
inline std::vector<std::string> PrefixedLines(const std::string& text, const std::string& prefix) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    if (text.compare(start, prefix.size(), prefix) == 0)
      out.push_back(text.substr(start + prefix.size(), end - start - prefix.size()));
    start = end + 1;
  }
  return out;
}

// A property the reader promises was broken: a finding (abort makes libFuzzer save the input).
#define WEDGESHIFT_FUZZ_CHECK(cond)                                                        \
  do {                                                                                      \
    if (!(cond)) {                                                                          \
      std::fprintf(stderr, "fuzz check failed: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
      std::abort();                                                                         \
    }                                                                                       \
  } while (0)

}  // namespace wedgeshift::fuzz
