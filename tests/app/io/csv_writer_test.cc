// CsvWriter writes what WriteCsv writes (a streamed trajectory.csv reads like a kept one) and
// reports a short row or a failed write naming the file.
#include "app/io/csv_writer.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "app/io/csv.h"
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

}  // namespace
}  // namespace wedgeshift
