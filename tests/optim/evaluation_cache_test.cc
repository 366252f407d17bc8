// The optimiser's evaluation cache (issue 21 §1): every row verifiably whole. A row torn at any
// byte, or with one character changed, fails its checksum and is dropped (recomputed by the
// run, never trusted); the verified rows read back bit for bit; opening rewrites the file so
// appends start on a whole line; a write error is an InputError naming the file.
#include "optim/evaluation_cache.h"

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/core/test_support/expect_input_error.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
using test_support::ExpectInputError;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

PointValue Value(double f, std::vector<double> g, bool ok = true, std::string reason = "") {
  PointValue v;
  v.ok = ok;
  v.f = f;
  v.g = std::move(g);
  v.reason = std::move(reason);
  return v;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

class EvaluationCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("wedgeshift_evaluation_cache_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "opt.evaluations.csv").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string path_;
};

TEST_F(EvaluationCacheTest, RowsReadBackBitForBit) {
  // Values with 17 significant digits, a subnormal, a negative zero, a failed point with commas.
  const PointValue a = Value(2.6978312345678901, {-0.1234567890123456789, 4.9e-324, -0.0});
  const PointValue b = Value(0.0, {0.0, 0.0, 0.0}, false, "the shift did not lock, at t = 1, 2");
  {
    EvaluationCache c(path_, "fp1", 3);
    EXPECT_TRUE(c.loaded().empty());
    c.Append({{"k_a", a}, {"k_b", b}});
  }
  EvaluationCache c(path_, "fp1", 3);
  ASSERT_EQ(c.loaded().size(), 2u);
  EXPECT_EQ(c.dropped(), 0u);
  const PointValue& ra = c.loaded().at("k_a");
  EXPECT_TRUE(ra.ok);
  EXPECT_TRUE(SameBits(ra.f, a.f));
  for (std::size_t j = 0; j < 3; ++j) EXPECT_TRUE(SameBits(ra.g[j], a.g[j])) << j;
  const PointValue& rb = c.loaded().at("k_b");
  EXPECT_FALSE(rb.ok);
  EXPECT_EQ(rb.reason, b.reason);
}

// Issue 22: auto's parallel basins append in an interleaved order; the published copy is the
// same for either order (rows sorted, a point two basins both simulated once) and reads back.
TEST_F(EvaluationCacheTest, ThePublishedCopyDoesNotDependOnTheAppendOrder) {
  const std::vector<std::pair<std::string, PointValue>> a = {{"k2", Value(2.5, {0.5})},
                                                             {"k1", Value(1.5, {-0.5})}};
  const std::vector<std::pair<std::string, PointValue>> b = {{"k3", Value(3.5, {0.25})},
                                                             {"k2", Value(2.5, {0.5})}};
  std::string copies[2];
  for (int order = 0; order < 2; ++order) {
    const std::string path = (dir_ / ("c" + std::to_string(order) + ".csv")).string();
    {
      EvaluationCache c(path, "fp1", 1);
      c.Append(order == 0 ? a : b);
      c.Append(order == 0 ? b : a);
      c.Publish((dir_ / "copy.csv").string());
    }
    copies[order] = ReadText(dir_ / "copy.csv");
  }
  EXPECT_EQ(copies[0], copies[1]);
  EXPECT_EQ(copies[0], EvaluationCache::Header("fp1", 1) +
                           EvaluationCache::FormatRow("k1", Value(1.5, {-0.5})) +
                           EvaluationCache::FormatRow("k2", Value(2.5, {0.5})) +
                           EvaluationCache::FormatRow("k3", Value(3.5, {0.25})));
  EvaluationCache back((dir_ / "back.csv").string(), "fp1", 1, (dir_ / "copy.csv").string());
  EXPECT_EQ(back.loaded().size(), 3u);
  EXPECT_EQ(back.dropped(), 0u);
}

TEST_F(EvaluationCacheTest, ATornRowIsDetectedAtEveryByte) {
  const std::string row = EvaluationCache::FormatRow("3fd0000000000000:4072c00000000000",
                                                     Value(2.69783, {-0.25, 0.125}));
  ASSERT_EQ(row.back(), '\n');
  std::string key;
  PointValue v;
  EXPECT_TRUE(EvaluationCache::ParseRow(row.substr(0, row.size() - 1), 2, &key, &v));
  // Every prefix of the line (a write cut at any byte) fails the check.
  for (std::size_t n = 0; n + 1 < row.size(); ++n)
    EXPECT_FALSE(EvaluationCache::ParseRow(row.substr(0, n), 2, &key, &v)) << n << ": " << row.substr(0, n);
  // So does any one changed character (a digit of the objective, of the key, of the checksum).
  for (std::size_t i = 0; i + 1 < row.size(); ++i) {
    std::string bad = row.substr(0, row.size() - 1);
    bad[i] = bad[i] == '7' ? '8' : '7';
    EXPECT_FALSE(EvaluationCache::ParseRow(bad, 2, &key, &v)) << i << ": " << bad;
  }
  // The wrong number of constraints, too.
  EXPECT_FALSE(EvaluationCache::ParseRow(row.substr(0, row.size() - 1), 3, &key, &v));
}

TEST_F(EvaluationCacheTest, ATornFileKeepsItsWholeRowsAndAppendsStartOnAFreshLine) {
  {
    EvaluationCache c(path_, "fp1", 1);
    c.Append({{"k1", Value(1.5, {0.5})}, {"k2", Value(2.5, {-0.5})}});
  }
  // A write cut in the middle of the third row (`ulimit -f`, a kill), then a fourth row that an
  // older version appended onto the torn one.
  const std::string third = EvaluationCache::FormatRow("k3", Value(3.5, {0.25}));
  const std::string fourth = EvaluationCache::FormatRow("k4", Value(4.5, {0.75}));
  {
    std::ofstream o(path_, std::ios::app | std::ios::binary);
    o << third.substr(0, third.size() / 2) << fourth;
  }
  {
    EvaluationCache c(path_, "fp1", 1);
    EXPECT_EQ(c.loaded().size(), 2u);  // k1, k2; the merged line is dropped
    EXPECT_EQ(c.dropped(), 1u);
    EXPECT_EQ(c.loaded().count("k3"), 0u);
    EXPECT_EQ(c.loaded().count("k4"), 0u);
    c.Append({{"k3", Value(3.5, {0.25})}});
  }
  EvaluationCache c(path_, "fp1", 1);
  EXPECT_EQ(c.loaded().size(), 3u);
  EXPECT_EQ(c.dropped(), 0u) << "the rewrite left no torn line behind";
  EXPECT_EQ(c.loaded().at("k3").f, 3.5);
}

TEST_F(EvaluationCacheTest, ACacheOfAnotherProblemOrAnOldFormatContributesNothing) {
  {
    EvaluationCache c(path_, "fp1", 1);
    c.Append({{"k1", Value(1.5, {0.5})}});
  }
  EvaluationCache other(path_, "fp2", 1);
  EXPECT_TRUE(other.loaded().empty());
  // Version 1 rows had no checksum: never trusted.
  std::ofstream(path_) << "# wedgeshift optimise evaluation cache, problem fp1\nx_bits,ok,objective,g0,reason\n"
                          "k1,1,2.6865,0.1,\n";
  EvaluationCache old(path_, "fp1", 1);
  EXPECT_TRUE(old.loaded().empty());
}

TEST_F(EvaluationCacheTest, TheSeedIsReadOnlyWhenTheCacheIsMissing) {
  const std::string seed = (dir_ / "published.csv").string();
  {
    EvaluationCache c(seed, "fp1", 1);
    c.Append({{"k1", Value(1.5, {0.5})}});
  }
  {
    EvaluationCache c(path_, "fp1", 1, seed);
    EXPECT_EQ(c.loaded().size(), 1u);
    c.Append({{"k2", Value(2.5, {0.5})}});
  }
  EvaluationCache c(path_, "fp1", 1, seed);
  EXPECT_EQ(c.loaded().size(), 2u);
}

TEST_F(EvaluationCacheTest, AWriteErrorIsFatalAndNamesTheFile) {
  EvaluationCache c(path_, "fp1", 1);
  // A file-size limit just above the header: the append fails with EFBIG (SIGXFSZ ignored, as
  // the CLI does), and the limit is restored for the rest of the tests.
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = fs::file_size(path_) + 40;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::vector<std::pair<std::string, PointValue>> rows;
  for (int i = 0; i < 10; ++i) rows.emplace_back("k" + std::to_string(i), Value(i, {0.5}));
  ExpectInputError([&] { c.Append(rows); },
                   {path_, "cannot write the evaluation cache", "File too large"});
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  // What the failed write left is torn: the next open drops it and keeps nothing wrong.
  EvaluationCache next(path_, "fp1", 1);
  for (const auto& [key, v] : next.loaded()) EXPECT_EQ(v.f, std::stod(key.substr(1))) << key;
  EXPECT_LE(next.loaded().size(), 1u);
}

}  // namespace
}  // namespace wedgeshift
