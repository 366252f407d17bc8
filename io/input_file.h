#pragma once
// Every input file is checked before it is read (issue 21 §3): it must be a regular file of at
// most a stated size, so `/dev/zero`, a FIFO or a folder given as a scenario, study, problem,
// mapping or log is one clear error naming the path and what it is, instead of a read until
// memory runs out, a hang, or a misleading "no such file" / "empty log".
#include <cstdint>
#include <string>

namespace wedgeshift {

// Size limits by kind of input (a config far above these is a mistake, not a config).
constexpr std::uintmax_t kMaxConfigFileBytes = 16ull << 20;  // YAML files: 16 MiB
constexpr std::uintmax_t kMaxLogFileBytes = 1ull << 30;      // CSV logs and tables: 1 GiB

// Throws InputError "<path>: <what>: ..." unless `path` names a regular file (after symlinks)
// of at most `max_bytes`: "no such file", "it is a directory", "it is a FIFO", "it is a
// character device", "it is <N> MiB, above the limit of <M> MiB for <what>".
void CheckInputFile(const std::string& path, const std::string& what, std::uintmax_t max_bytes);
// The same reason without the path, or "" when the file may be read.
std::string InputFileProblem(const std::string& path, const std::string& what,
                             std::uintmax_t max_bytes);

// CheckInputFile, then the whole file (binary). Throws InputError on a read error.
std::string ReadInputFile(const std::string& path, const std::string& what,
                          std::uintmax_t max_bytes = kMaxConfigFileBytes);

}  // namespace wedgeshift
