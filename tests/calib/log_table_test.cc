// The calibration log reader and the mapped log (calib/log_table.h, calib/log_mapping.h):
// separators, decimal commas, quotes, locale independence, gaps, dead sensors, and every
// one-line error a broken log gives (file, column, row).
#include <clocale>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "calib/log_mapping.h"
#include "calib/log_table.h"
#include "calib/resample.h"
#include "core/common/error.h"

namespace wedgeshift {
namespace {

std::string TempFile(const std::string& name, const std::string& text) {
  const std::string dir = (std::filesystem::temp_directory_path() / "wedgeshift_calib_tests").string();
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kMapping =
    "time: {column: \"Zeit [ms]\", scale: 1.0e-3}\n"
    "signals:\n"
    "  current_A: {column: \"Motor_I [mA]\", scale: 1.0e-3}\n"
    "  F_n_N: {column: \"Kraft, gesamt [kN]\", scale: 1000, offset: -5}\n";

TEST(LogNumber, DecimalCommaPointExponentAndGaps) {
  double v = 0;
  EXPECT_TRUE(ParseLogNumber("1,25", true, &v));
  EXPECT_DOUBLE_EQ(v, 1.25);
  EXPECT_TRUE(ParseLogNumber("-3.5e-3", true, &v));
  EXPECT_DOUBLE_EQ(v, -3.5e-3);
  EXPECT_TRUE(ParseLogNumber("+7", false, &v));
  EXPECT_DOUBLE_EQ(v, 7.0);
  EXPECT_TRUE(ParseLogNumber("", false, &v));
  EXPECT_TRUE(std::isnan(v));
  EXPECT_TRUE(ParseLogNumber("NaN", false, &v));
  EXPECT_TRUE(std::isnan(v));
  EXPECT_FALSE(ParseLogNumber("1,25", false, &v));   // comma separator: no decimal comma
  EXPECT_FALSE(ParseLogNumber("1.000,5", true, &v)); // thousands separators are not guessed
  EXPECT_FALSE(ParseLogNumber("12abc", true, &v));
  EXPECT_FALSE(ParseLogNumber("inf", false, &v));
}

TEST(LogNumber, IndependentOfTheProcessLocale) {
  // strtod under a decimal-comma locale reads "1.5" as 1; from_chars does not look.
  const char* set = std::setlocale(LC_NUMERIC, "de_DE.UTF-8");
  double v = 0;
  EXPECT_TRUE(ParseLogNumber("1.5", false, &v));
  EXPECT_DOUBLE_EQ(v, 1.5);
  if (set) std::setlocale(LC_NUMERIC, "C");
}

TEST(LogLine, QuotedFieldsKeepTheirSeparators) {
  std::vector<std::string> c;
  ASSERT_TRUE(SplitLogLine("\"a,b\",2,\"say \"\"hi\"\"\"", ',', &c));
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0], "a,b");
  EXPECT_EQ(c[1], "2");
  EXPECT_EQ(c[2], "say \"hi\"");
  EXPECT_FALSE(SplitLogLine("\"open,1", ',', &c));
}

TEST(LogTable, SemicolonDecimalCommaQuotedHeader) {
  const std::string f = TempFile("semi.csv",
                                 "\xEF\xBB\xBF\"Zeit [ms]\";\"Motor_I [mA]\";\"Kraft, gesamt [kN]\";Status\r\n"
                                 "0;0;0,005;ok\r\n1;1500;1,2;\"läuft; gut\"\r\n2;1500;;ok\r\n");
  const LogTable t = ReadLogTable(f);
  EXPECT_EQ(t.separator, ';');
  ASSERT_EQ(t.columns.size(), 4u);
  EXPECT_EQ(t.columns[2], "Kraft, gesamt [kN]");
  EXPECT_EQ(t.rows(), 3u);
  const std::vector<double> k = t.ParseColumn(2);
  EXPECT_DOUBLE_EQ(k[1], 1.2);
  EXPECT_TRUE(std::isnan(k[2]));
  EXPECT_EQ(t.cells[1][3], "läuft; gut");  // a text column is read, not parsed
}

TEST(MappedLog, ScalesOffsetsAndReportsGaps) {
  const std::string m = TempFile("map.yaml", kMapping);
  const std::string f = TempFile("gaps.csv",
                                 "Zeit [ms];Motor_I [mA];\"Kraft, gesamt [kN]\"\n"
                                 "0;0;0,1\n1;1000;NaN\n2;2000;\n3;2000;1,5\n4;2000;1,6\n");
  const MappedLog log = LoadMappedLog(f, LoadLogMapping(m), {"current_A", "F_n_N"});
  ASSERT_EQ(log.time.size(), 5u);
  EXPECT_DOUBLE_EQ(log.time[3], 0.003);
  EXPECT_DOUBLE_EQ(log.Signal("current_A").value[1], 1.0);
  EXPECT_DOUBLE_EQ(log.Signal("F_n_N").value[3], 1495.0);  // 1.5 kN × 1000 − 5
  EXPECT_EQ(log.Signal("F_n_N").missing, 2u);
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_NE(log.warnings[0].find("'Kraft, gesamt [kN]' (F_n_N): 2 missing cells masked: rows 2-3"),
            std::string::npos)
      << log.warnings[0];
  EXPECT_FALSE(log.Signal("F_n_N").dead);
}

TEST(MappedLog, DeadSensorIsNamed) {
  const std::string m = TempFile("map.yaml", kMapping);
  const std::string f = TempFile("dead.csv",
                                 "Zeit [ms];Motor_I [mA];\"Kraft, gesamt [kN]\"\n"
                                 "0;0;0,2\n1;1000;0,2\n2;2000;0,2\n");
  const MappedLog log = LoadMappedLog(f, LoadLogMapping(m), {"current_A", "F_n_N"});
  EXPECT_TRUE(log.Signal("F_n_N").dead);
  EXPECT_NE(log.Signal("F_n_N").dead_note.find("dead.csv: column 'Kraft, gesamt [kN]' (F_n_N): "
                                               "dead sensor, constant 195"),
            std::string::npos)
      << log.Signal("F_n_N").dead_note;
}

TEST(MappedLog, OneLineErrorsNameFileColumnAndRow) {
  const std::string m = TempFile("map.yaml", kMapping);
  const LogMapping map = LoadLogMapping(m);
  const std::string head = "Zeit [ms];Motor_I [mA];\"Kraft, gesamt [kN]\"\n";
  const std::string repeat = TempFile("repeat.csv", head + "0;0;0\n1;0;0\n1;0;0\n");
  EXPECT_EQ(Message([&] { LoadMappedLog(repeat, map, {"F_n_N"}); }),
            repeat + ": column 'Zeit [ms]', row 3 (line 4): time 0.001 s repeats the previous "
                     "row; time stamps must strictly increase");
  const std::string back = TempFile("back.csv", head + "0;0;0\n2;0;0\n1;0;0\n");
  EXPECT_EQ(Message([&] { LoadMappedLog(back, map, {"F_n_N"}); }),
            back + ": column 'Zeit [ms]', row 3 (line 4): time 0.001 s goes back from 0.002 s; "
                   "time stamps must strictly increase");
  const std::string text = TempFile("text.csv", head + "0;0;0\n1;0;x1\n");
  EXPECT_EQ(Message([&] { LoadMappedLog(text, map, {"F_n_N"}); }),
            text + ": column 'Kraft, gesamt [kN]', row 2 (line 3): 'x1' is not a number; "
                   "allowed: a number with a decimal comma or point, or an empty cell / NaN for "
                   "a gap");
  const std::string missing = TempFile("missing.csv", "Zeit [ms];Motor_I [mA];Kraft [kN]\n0;0;0\n");
  const std::string msg = Message([&] { LoadMappedLog(missing, map, {"F_n_N"}); });
  EXPECT_EQ(msg.rfind(missing + ": no column 'Kraft, gesamt [kN]' (mapped to F_n_N in " + m + ")", 0),
            0u)
      << msg;
  EXPECT_NE(msg.find("columns: Zeit [ms], Motor_I [mA], Kraft [kN]"), std::string::npos) << msg;
  EXPECT_EQ(Message([&] { LoadMappedLog(missing, map, {"theta_m_rad"}); }),
            m + ": signals: no entry for 'theta_m_rad', which the fit uses; mapped: current_A, "
                "F_n_N");
  const std::string cells = TempFile("cells.csv", head + "0;0;0\n1;0\n");
  EXPECT_EQ(Message([&] { LoadMappedLog(cells, map, {"F_n_N"}); }),
            cells + ": row 2 (line 3) has 2 cells, the header has 3 (separator ';')");
  for (const std::string& e : {Message([&] { LoadMappedLog(repeat, map, {"F_n_N"}); }),
                               Message([&] { LoadMappedLog(text, map, {"F_n_N"}); })})
    EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(Resample, LinearWithGapsMasked) {
  const std::vector<double> t{0.0, 1.0, 2.0, 3.0}, v{0.0, 10.0, NAN, 30.0};
  const std::vector<double> r = ResampleLinear(t, v, {0.5, 1.0, 1.5, 2.5, 3.0, 3.5});
  EXPECT_DOUBLE_EQ(r[0], 5.0);
  EXPECT_DOUBLE_EQ(r[1], 10.0);
  EXPECT_TRUE(std::isnan(r[2]));
  EXPECT_TRUE(std::isnan(r[3]));
  EXPECT_DOUBLE_EQ(r[4], 30.0);
  EXPECT_TRUE(std::isnan(r[5]));
}

TEST(Resample, PolylineLeastSquaresThroughTheData) {
  // A noisy constant becomes its mean; a clean ramp is reproduced exactly at its knots.
  const std::vector<double> t{0, 1, 2, 3, 4}, noisy{1.1, 0.9, 1.2, 0.8, 1.0};
  const std::vector<double> c = FitPolylineValues(t, noisy, {0, 4});
  EXPECT_NEAR(c[0], 1.0, 0.2);
  EXPECT_NEAR(0.5 * (c[0] + c[1]), 1.0, 1e-12);  // the line's mean is the data's mean
  const std::vector<double> ramp{0, 2, 4, 4, 4};
  const std::vector<double> r = FitPolylineValues(t, ramp, {0, 2, 4});
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], 4.0, 1e-12);
  EXPECT_NEAR(r[2], 4.0, 1e-12);
  EXPECT_NEAR(FitPolylineValues(t, noisy, {2})[0], 1.0, 1e-12);
}

TEST(Resample, KnotValueCovarianceIsTheLeastSquaresOne) {
  // One knot: the mean of N samples, variance s²/N; s from the MAD of the residuals (all ±a
  // here, so MAD = a) over N − 1 degrees of freedom.
  std::vector<double> t, v;
  for (int k = 0; k < 100; ++k) {
    t.push_back(0.01 * k);
    v.push_back(k % 2 ? 1.2 : 0.8);
  }
  const std::vector<double> c1 = PolylineValueCovariance(t, v, {0.0}, {1.0});
  ASSERT_EQ(c1.size(), 1u);
  const double s2 = std::pow(1.4826 * 0.2, 2) * 100.0 / 99.0;
  EXPECT_NEAR(c1[0], s2 / 100.0, 1e-12);
  // Two knots at 0 and 1, samples at 0, ½, 1: AᵀA = [[1.25, 0.25], [0.25, 1.25]], its inverse
  // [[5/6, −1/6], [−1/6, 5/6]]; residuals ±1 about the zero line, one degree of freedom.
  const std::vector<double> c2 =
      PolylineValueCovariance({0.0, 0.5, 1.0}, {1.0, -1.0, 1.0}, {0.0, 1.0}, {0.0, 0.0});
  ASSERT_EQ(c2.size(), 4u);
  const double s2b = std::pow(1.4826, 2) * 3.0;
  EXPECT_NEAR(c2[0], s2b * 5.0 / 6.0, 1e-9);
  EXPECT_NEAR(c2[1], -s2b / 6.0, 1e-9);
  EXPECT_NEAR(c2[2], -s2b / 6.0, 1e-9);
  EXPECT_NEAR(c2[3], s2b * 5.0 / 6.0, 1e-9);
  // Samples exactly on the polyline (a clean staircase): the knots are exact.
  for (double x : PolylineValueCovariance({0, 1, 2, 3, 4}, {0, 2, 4, 4, 4}, {0, 2, 4}, {0, 4, 4}))
    EXPECT_EQ(x, 0.0);
}

TEST(Resample, SimplifyKeepsTheCornersOfAStaircase) {
  std::vector<double> t, v;
  for (int k = 0; k <= 100; ++k) {
    t.push_back(k * 0.01);
    v.push_back(k < 30 ? 0.0 : (k < 70 ? 2.0 : 1.0));
  }
  const std::vector<std::size_t> keep = SimplifyPolyline(t, v, 1e-3);
  const std::vector<std::size_t> want{0, 29, 30, 69, 70, 100};
  EXPECT_EQ(keep, want);
  const std::vector<double> m = MedianFilter({0, 0, 9, 0, 0}, 3);
  EXPECT_DOUBLE_EQ(m[2], 0.0);  // a one-sample spike is removed
}

}  // namespace
}  // namespace wedgeshift
