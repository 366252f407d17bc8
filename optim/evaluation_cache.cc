#include "optim/evaluation_cache.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/atomic_dir.h"
#include "core/common/error.h"
#include "core/common/hash.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {
namespace {

// A whole cell read as a double ("nan" and "inf" included), false on any trailing text.
bool ReadNumber(const std::string& cell, double* v) {
  if (cell.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size();
}

// The lines of a file (header, column names, rows); false when it cannot be read. A row torn
// before its newline fails its checksum (its last 16 characters are not the hash of the rest).
bool ReadLines(const std::string& path, std::vector<std::string>* lines) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::string line;
  while (std::getline(in, line)) lines->push_back(line);
  return true;
}

}  // namespace

std::string EvaluationCache::Header(const std::string& fingerprint, std::size_t num_constraints) {
  std::string h = "# wedgeshift optimise evaluation cache v2, problem " + fingerprint + "\n" +
                  "x_bits,ok,objective";
  for (std::size_t j = 0; j < num_constraints; ++j) h += ",g" + std::to_string(j);
  return h + ",reason,row_fnv1a\n";
}

std::string EvaluationCache::FormatRow(const std::string& key, const PointValue& v) {
  std::string body = key + "," + (v.ok ? "1" : "0") + "," + FormatNumber(v.f);
  for (double g : v.g) body += "," + FormatNumber(g);
  std::string why = v.reason;
  for (char& c : why)
    if (c == '\n' || c == '\r') c = ' ';
  body += "," + why;
  return body + "," + Fnv1aHex(body) + "\n";
}

bool EvaluationCache::ParseRow(const std::string& line, std::size_t num_constraints,
                               std::string* key, PointValue* v) {
  const std::size_t last = line.rfind(',');
  if (last == std::string::npos || line.size() - last - 1 != 16) return false;
  const std::string body = line.substr(0, last);
  if (Fnv1aHex(body) != line.substr(last + 1)) return false;
  // key,ok,f,g_0..g_{m-1},reason   (the reason is the rest of the body)
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (cells.size() < 3 + num_constraints) {
    const std::size_t comma = body.find(',', start);
    if (comma == std::string::npos) return false;
    cells.push_back(body.substr(start, comma - start));
    start = comma + 1;
  }
  if (cells[0].empty() || (cells[1] != "0" && cells[1] != "1")) return false;
  PointValue pv;
  pv.ok = cells[1] == "1";
  if (!ReadNumber(cells[2], &pv.f)) return false;
  pv.g.resize(num_constraints);
  for (std::size_t j = 0; j < num_constraints; ++j)
    if (!ReadNumber(cells[3 + j], &pv.g[j])) return false;
  pv.reason = body.substr(start);
  *key = cells[0];
  *v = std::move(pv);
  return true;
}

EvaluationCache::EvaluationCache(const std::string& path, const std::string& fingerprint,
                                 std::size_t num_constraints, const std::string& seed_path)
    : path_(path) {
  const std::string header = Header(fingerprint, num_constraints);
  const std::string header_line = header.substr(0, header.find('\n'));
  std::error_code ec;
  const std::string source =
      std::filesystem::exists(path, ec) || seed_path.empty() ? path : seed_path;
  std::vector<std::string> lines;
  std::string text = header;
  if (ReadLines(source, &lines) && !lines.empty() && lines[0] == header_line) {
    for (std::size_t i = 2; i < lines.size(); ++i) {
      std::string key;
      PointValue v;
      if (!ParseRow(lines[i], num_constraints, &key, &v)) {
        ++dropped_;
        continue;
      }
      if (loaded_.emplace(key, v).second) text += lines[i] + "\n";
    }
  }
  // Only verified rows stay, so appends begin on a fresh line after a torn one.
  WriteFileAtomically(path, text);
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0)
    throw InputError(path + ": cannot open the evaluation cache: " + std::strerror(errno));
}

void EvaluationCache::Publish(const std::string& dst) const {
  std::vector<std::string> lines;
  if (!ReadLines(path_, &lines) || lines.size() < 2)
    throw InputError(path_ + ": cannot read the evaluation cache to publish it as " + dst);
  std::vector<std::string> rows(lines.begin() + 2, lines.end());
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());  // one point, two basins
  std::string text = lines[0] + "\n" + lines[1] + "\n";
  for (const std::string& r : rows) text += r + "\n";
  WriteFileAtomically(dst, text);
}

EvaluationCache::~EvaluationCache() {
  if (fd_ >= 0) ::close(fd_);
}

void EvaluationCache::Append(const std::vector<std::pair<std::string, PointValue>>& rows) {
  std::string text;
  for (const auto& [key, v] : rows) text += FormatRow(key, v);
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw InputError(path_ + ": cannot write the evaluation cache (" +
                       std::string(n < 0 ? std::strerror(errno) : "nothing written") +
                       "); the run stops rather than lose what it computed");
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

}  // namespace wedgeshift
