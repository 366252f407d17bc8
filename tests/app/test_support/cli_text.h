#pragma once
// Text helpers shared by the tests that drive the `wedgeshift` tool through a shell
// (tests/app/cli_test.cc, run_folder_cli_test.cc, tests/studies/study_cli_test.cc,
// tests/optim/optimise_cli_test.cc): read and write whole files, split
// lines, and single-quote an argument for /bin/sh.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace wedgeshift {
namespace cli_text {

inline std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  std::string line;
  while (std::getline(s, line)) out.push_back(line);
  return out;
}

inline std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace cli_text
}  // namespace wedgeshift
