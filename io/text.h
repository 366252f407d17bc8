#pragma once
// Small text helpers shared by the readers in io/ (CSV cells, --set assignments).
#include <cstddef>
#include <string>

namespace wedgeshift {

// `s` without leading and trailing blanks (spaces and tabs).
inline std::string TrimBlanks(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const std::size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

}  // namespace wedgeshift
