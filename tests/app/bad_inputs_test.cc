// The bad-input corpus (tests/data/bad_inputs/): every case of manifest.txt is run through the
// built `wedgeshift` tool from the repository root, as a user runs it, and must exit with the
// listed code (1 for an input error, CLI11's own code for command-line syntax), print exactly
// one line on stderr, and name the file, the key and what is wrong (the listed fragment).
// The expectations live next to the inputs: add a case by adding its files and one line.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = fs::path(WEDGESHIFT_SOURCE_DIR);
const fs::path kManifest = kSource / "tests/data/bad_inputs/manifest.txt";

struct BadInput {
  std::string id;
  int code = 1;
  std::string args;      // {out} = a scratch folder
  std::string file;      // the line must contain each of these
  std::string key;
  std::string fragment;
  int line = 0;          // in manifest.txt
};

// ctest's test list shows the case id, not the struct's bytes.
void PrintTo(const BadInput& c, std::ostream* os) { *os << c.id; }

std::string Trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const std::size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t bar = line.find(" | ", start);
    out.push_back(Trim(line.substr(start, bar == std::string::npos ? std::string::npos
                                                                   : bar - start)));
    if (bar == std::string::npos) return out;
    start = bar + 3;
  }
}

std::vector<BadInput> ReadManifest() {
  std::vector<BadInput> cases;
  std::ifstream in(kManifest);
  std::string raw;
  int n = 0;
  while (std::getline(in, raw)) {
    ++n;
    const std::string line = Trim(raw);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = SplitFields(line);
    BadInput c;
    c.line = n;
    if (f.size() != 6) {
      c.id = "manifest_line_" + std::to_string(n) + "_malformed";
      c.code = -1;
    } else {
      c.id = f[0];
      c.code = std::atoi(f[1].c_str());
      c.args = f[2];
      c.file = f[3];
      c.key = f[4];
      c.fragment = f[5];
    }
    cases.push_back(c);
  }
  return cases;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

class BadInputCorpus : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputCorpus, OneLineNamingFileAndKey) {
  const BadInput& c = GetParam();
  ASSERT_NE(c.code, -1) << kManifest.string() << ":" << c.line
                        << ": expected 6 fields separated by ' | '";
  const fs::path scratch =
      fs::temp_directory_path() / ("wedgeshift_bad_" + std::to_string(::getpid()) + "_" + c.id);
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  const fs::path out = scratch / "out", err = scratch / "stderr.txt";
  const std::string args = Replace(c.args, "{out}", out.string());
  const std::string cmd = "cd " + Quote(kSource.string()) + " && " + Quote(WEDGESHIFT_CLI) + " " +
                          args + " >/dev/null 2>" + Quote(err.string());
  SCOPED_TRACE(kManifest.string() + ":" + std::to_string(c.line) + ": wedgeshift " + args);
  const int status = std::system(cmd.c_str());
  const std::string text = ReadText(err);
  ASSERT_TRUE(WIFEXITED(status)) << "crashed (signal), stderr: " << text;
  EXPECT_EQ(WEXITSTATUS(status), c.code) << "stderr: " << text;
  std::size_t lines = 0;
  for (char ch : text) lines += ch == '\n';
  EXPECT_EQ(lines, 1u) << "stderr: " << text;
  EXPECT_EQ(text.rfind("wedgeshift: error: ", 0), 0u) << text;
  for (const std::string* part : {&c.file, &c.key, &c.fragment})
    EXPECT_NE(text.find(*part), std::string::npos) << "stderr: " << text << "missing: " << *part;
  // An input error is found before any output is written.
  EXPECT_FALSE(fs::exists(out / "trajectory.csv")) << "a run folder was written";
  fs::remove_all(scratch);
}

INSTANTIATE_TEST_SUITE_P(Manifest, BadInputCorpus, ::testing::ValuesIn(ReadManifest()),
                         [](const ::testing::TestParamInfo<BadInput>& info) {
                           return info.param.id;
                         });

// The corpus the issue asks for: at least 60 inputs, none of them silently ignored.
TEST(BadInputManifest, HoldsAtLeastSixtyCases) {
  EXPECT_GE(ReadManifest().size(), 60u) << kManifest.string();
}

}  // namespace
}  // namespace wedgeshift
