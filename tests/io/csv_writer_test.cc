// CsvWriter writes what WriteCsv writes (a streamed trajectory.csv reads like a kept one) and
// reports a short row or a failed write naming the file.
#include "io/csv_writer.h"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "io/csv.h"
#include "tests/core/test_support/expect_input_error.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CsvWriter, WritesWhatWriteCsvWrites) {
  const fs::path dir = fs::temp_directory_path() / ("wedgeshift_csv_writer_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::vector<std::string> cols = {"time_s", "x_m", "y_N"};
  const std::vector<std::vector<double>> rows = {
      {0.0, 1.0 / 3.0, -2e-300}, {0.001, 123456789.123, std::nan("")}, {0.002, -0.0, 1e22}};
  WriteCsv((dir / "a.csv").string(), cols, rows);
  {
    CsvWriter w((dir / "b.csv").string(), cols);
    for (const auto& r : rows) w.Row(r);
    EXPECT_EQ(w.rows(), 3u);
    w.Close();
  }
  EXPECT_EQ(ReadText(dir / "b.csv"), ReadText(dir / "a.csv"));
  {
    CsvWriter w((dir / "c.csv").string(), cols);
    test_support::ExpectInputError([&] { w.Row({1.0, 2.0}); },
                                   {"c.csv", "row 0 has 2 values for 3 columns"});
  }
  fs::remove_all(dir);
}

TEST(CsvWriter, AFullDiskIsAnErrorNamingTheFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  test_support::ExpectInputError(
      [] {
        CsvWriter w("/dev/full", {"time_s", "x_m"});
        for (int i = 0; i < 100000; ++i) w.Row({1.0 * i, 2.0});
        w.Close();
      },
      {"/dev/full", "error while writing"});
}

// Every finite double, written and read back (ReadCsv), is the same double bit for bit: the
// shortest round-trip text of std::to_chars, where %.10g kept 10 digits.
TEST(CsvWriter, DoublesRoundTripBitExactly) {
  const fs::path dir = fs::temp_directory_path() / ("wedgeshift_csv_rt_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::vector<double> values = {0.0, -0.0, 0.1, 1.0 / 3.0, 2.0 / 3.0, -1e-300, 1e22, 123456789.123,
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::max(),
                                -std::numeric_limits<double>::max(),
                                std::nextafter(1.0, 2.0), std::nextafter(0.1, 1.0),
                                0.30000000000000004, 4.35, 9.5000000000000018};
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-300, 300);
  for (int k = 0; k < 3000; ++k) values.push_back(std::ldexp(u(rng), e(rng)));
  for (int k = 0; k < 1000; ++k) {  // random bit patterns: every exponent and mantissa
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
  }
  {
    CsvWriter w((dir / "rt.csv").string(), {"time_s", "x_m"});
    for (std::size_t k = 0; k < values.size(); ++k) w.Row({static_cast<double>(k), values[k]});
    w.Close();
  }
  const CsvTable t = ReadCsv((dir / "rt.csv").string());
  ASSERT_EQ(t.rows.size(), values.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    const double back = t.rows[k][1];
    EXPECT_EQ(std::memcmp(&back, &values[k], sizeof back), 0)
        << FormatCsvNumber(values[k]) << " read back as " << FormatCsvNumber(back);
  }
  fs::remove_all(dir);
}

TEST(CsvWriter, NumbersAreShortest) {
  EXPECT_EQ(FormatCsvNumber(0.1), "0.1");
  EXPECT_EQ(FormatCsvNumber(0.78), "0.78");
  EXPECT_EQ(FormatCsvNumber(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(FormatCsvNumber(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FormatCsvNumber(1508), "1508");
  EXPECT_EQ(FormatCsvNumber(1e22), "1e+22");
  EXPECT_EQ(FormatCsvNumber(-0.0), "-0");
  EXPECT_EQ(FormatCsvNumber(std::nan("")), "nan");
  EXPECT_EQ(FormatCsvNumber(-1.0 / 0.0), "-inf");
}

// Text and numbers in one row (the paper's comparison table): texts quoted, quotes doubled;
// ReadCsv-style readers and spreadsheets split the row at the right commas.
TEST(CsvWriter, MixedRowsQuoteTextAndReplaceAtomically) {
  const fs::path dir = fs::temp_directory_path() / ("wedgeshift_csv_mixed_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "table.csv").string();
  {
    std::ofstream old(path);
    old << "old\n";
  }
  {
    CsvWriter w(path, {"quantity", "paper", "unit"}, "", /*replace_atomically=*/true);
    w.MixedRow(std::vector<CsvCell>{std::string("(a) shift time, \"A\""), 0.78, std::string("s")});
    EXPECT_EQ(ReadText(path), "old\n");  // untouched until Close()
    w.Close();
  }
  EXPECT_EQ(ReadText(path), "quantity,paper,unit\n\"(a) shift time, \"\"A\"\"\",0.78,\"s\"\n");
  {
    CsvWriter w(path, {"quantity"}, "", true);
    w.MixedRow(std::vector<CsvCell>{std::string("never closed")});
  }
  EXPECT_EQ(ReadText(path).rfind("quantity,paper,unit\n", 0), 0u);  // an unfinished file is dropped
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wedgeshift
