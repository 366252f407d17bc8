#pragma once
// Text helpers shared by the tests that drive the `wedgeshift` tool through a shell
// (tests/app/cli_test.cc, run_folder_cli_test.cc, tests/studies/study_cli_test.cc,
// tests/optim/optimise_cli_test.cc): read and write whole files, split
// lines, single-quote an argument for /bin/sh, and run the tool in a folder.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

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

// A fresh folder for the running gtest test: <tmp>/<tag>_<pid>_<test name>, with a copy of
// `data` as data/ when given (so broken copies of shipped files keep their relative
// component references).
inline std::filesystem::path ScratchFolder(const std::string& tag,
                                           const std::filesystem::path& data = {}) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() /
                       (tag + "_" + std::to_string(::getpid()) + "_" +
                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  if (!data.empty()) fs::copy(data, dir / "data", fs::copy_options::recursive);
  return dir;
}

struct CliRun {
  int code = -1;  // exit code (-1: killed by a signal)
  std::string out, err;
};

// Runs `<prefix><cli> <args>` with /bin/sh in `dir` (args as written: quote them yourself;
// prefix e.g. environment settings and mpirun), stdout and stderr captured through files in
// `dir` (stdout.txt, stderr.txt).
inline CliRun RunIn(const std::filesystem::path& dir, const std::string& cli,
                    const std::string& args, const std::string& prefix = "") {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = "cd " + Quote(dir.string()) + " && " + prefix + Quote(cli) + " " + args +
                          " >" + Quote(out.string()) + " 2>" + Quote(err.string());
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadText(out);
  r.err = ReadText(err);
  return r;
}

}  // namespace cli_text
}  // namespace wedgeshift
