#include "io/csv.h"

#include <gtest/gtest.h>

#include <clocale>
#include <cstdio>
#include <fstream>

#include "core/common/error.h"

namespace wedgeshift {
namespace {

const std::string kData = std::string(WEDGESHIFT_SOURCE_DIR) + "/tests/data/io/profiles/";

std::string ReadError(const std::string& path) {
  try {
    ReadCsv(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string Temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(Csv, ReadsHeaderSkipsBlankAndCommentLinesAndCrLf) {
  const CsvTable t = ReadCsv(kData + "current.csv");
  EXPECT_EQ(t.columns, (std::vector<std::string>{"time_s", "current_A", "I2_A"}));
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.lines, (std::vector<int>{3, 5, 7}));
  EXPECT_EQ(t.Column("current_A"), (std::vector<double>{0, 2.5, 4}));
  EXPECT_EQ(t.ColumnIndex("I2_A"), 2u);
  EXPECT_TRUE(t.HasColumn("time_s"));
  EXPECT_NO_THROW(t.CheckStrictlyIncreasing("time_s"));
}

TEST(Csv, BadCellsNameFileLineAndColumn) {
  EXPECT_EQ(ReadError(kData + "bad_cell.csv"),
            kData + "bad_cell.csv: line 3: column current_A: 'abc' is not a finite number; every "
                    "cell must be a number");
  EXPECT_EQ(ReadError(kData + "empty_cell.csv"),
            kData + "empty_cell.csv: line 3: column current_A: empty cell; every cell must be a "
                    "number");
  EXPECT_EQ(ReadError(kData + "ragged.csv"),
            kData + "ragged.csv: line 3: has 3 cells, the header has 2 (time_s, current_A)");
  const std::string nan = Temp("ws_nan.csv", "a,b\n1,nan\n");
  EXPECT_NE(ReadError(nan).find("line 2: column b: 'nan' is not a finite number"),
            std::string::npos);
  std::remove(nan.c_str());
}

TEST(Csv, HeaderAndFileErrors) {
  EXPECT_NE(ReadError(kData + "missing.csv").find("missing.csv: cannot open CSV file"),
            std::string::npos);
  const std::string empty = Temp("ws_empty.csv", "# only a comment\n\n");
  EXPECT_NE(ReadError(empty).find("empty CSV file; expected a header row"), std::string::npos);
  const std::string dup = Temp("ws_dup.csv", "a,b,a\n1,2,3\n");
  EXPECT_NE(ReadError(dup).find("line 1: column 'a' appears twice"), std::string::npos);
  const std::string blank = Temp("ws_blank.csv", "a,,b\n1,2,3\n");
  EXPECT_NE(ReadError(blank).find("line 1: header column 2 has no name"), std::string::npos);
  std::remove(empty.c_str());
  std::remove(dup.c_str());
  std::remove(blank.c_str());
}

TEST(Csv, MissingColumnListsColumns) {
  const CsvTable t = ReadCsv(kData + "current.csv");
  try {
    t.Column("curent_A");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), kData + "current.csv: no column 'curent_A' (did you mean "
                                             "current_A?); columns: time_s, current_A, I2_A");
  }
}

TEST(Csv, TimeColumnMustIncrease) {
  try {
    ReadCsv(kData + "dup_time.csv").CheckStrictlyIncreasing("time_s");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), kData + "dup_time.csv: line 4: time_s 0.1 repeats 0.1 on "
                                             "line 3; time_s must be strictly increasing");
  }
  EXPECT_THROW(ReadCsv(kData + "back_time.csv").CheckStrictlyIncreasing("time_s"), InputError);
}

TEST(Csv, QuotedFieldKeepsItsCommaAndLocaleDoesNotMatter) {
  const std::string p = Temp("quoted.csv", "time_s,\"force, total [N]\"\n0,\"1.5\"\n1,2.25\n");
  const char* set = std::setlocale(LC_NUMERIC, "de_DE.UTF-8");  // strtod would read 1.5 as 1
  const CsvTable t = ReadCsv(p);
  if (set) std::setlocale(LC_NUMERIC, "C");
  ASSERT_EQ(t.columns.size(), 2u);
  EXPECT_EQ(t.columns[1], "force, total [N]");
  EXPECT_DOUBLE_EQ(t.rows[0][1], 1.5);
  EXPECT_DOUBLE_EQ(t.rows[1][1], 2.25);
}

TEST(Csv, WriteThenRead) {
  const std::string path = ::testing::TempDir() + "ws_write.csv";
  WriteCsv(path, {"time_s", "x"}, {{0.0, 1.0 / 3.0}, {0.001, -2.5e-12}});
  const CsvTable t = ReadCsv(path);
  EXPECT_EQ(t.columns, (std::vector<std::string>{"time_s", "x"}));
  EXPECT_EQ(t.rows[0][1], 1.0 / 3.0);  // every digit (shortest round trip), not %.10g
  EXPECT_EQ(t.rows[1][1], -2.5e-12);
  EXPECT_THROW(WriteCsv(path, {"a", "b"}, {{1.0}}), InputError);
  EXPECT_THROW(WriteCsv("/nonexistent_dir/x.csv", {"a"}, {}), InputError);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace wedgeshift
