// The common progress line (io/progress.h): its wording, rate and ETA, and how it behaves
// on a terminal (one line redrawn with \r ESC[K, ended by Finish) and off one (plain lines,
// throttled by plain_interval_s, never a \r).
#include "io/progress.h"

#include <gtest/gtest.h>

#include <sstream>

namespace wedgeshift {
namespace {

ProgressOptions Opts(bool tty, double plain_interval_s = 5.0, double tty_interval_s = 0.1) {
  ProgressOptions o;
  o.label = "study";
  o.unit = "points";
  o.total = 100;
  o.done_before = 10;
  o.tty = tty;
  o.plain_interval_s = plain_interval_s;
  o.tty_interval_s = tty_interval_s;
  return o;
}

int Count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(Progress, DurationsInSecondsMinutesHours) {
  EXPECT_EQ(FormatDuration(0), "0 s");
  EXPECT_EQ(FormatDuration(59.4), "59 s");
  EXPECT_EQ(FormatDuration(119), "119 s");
  EXPECT_EQ(FormatDuration(150), "2.5 min");
  EXPECT_EQ(FormatDuration(9000), "2.5 h");
  EXPECT_EQ(FormatDuration(-1), "-");
  EXPECT_EQ(FormatDuration(1.0 / 0.0), "-");
}

TEST(Progress, LineHasCountPercentRateEtaAndDetail) {
  // 40 fresh points (50 − 10 done before) in 20 s: 2 points/s; 50 left: ETA 25 s.
  EXPECT_EQ(FormatProgressLine(Opts(false), 50, 20.0, "1 failed, 2 infeasible"),
            "study: 50/100 points (50.0 %), 2.0 points/s, ETA 25 s, 1 failed, 2 infeasible");
  EXPECT_EQ(FormatProgressLine(Opts(false), 100, 45.0),
            "study: 100/100 points (100.0 %), 2.0 points/s, ETA 0 s");
  // Nothing new yet: no rate, no ETA.
  EXPECT_EQ(FormatProgressLine(Opts(false), 10, 3.0),
            "study: 10/100 points (10.0 %), 0.0 points/s, ETA -");
}

TEST(Progress, WithoutTotalShowsCountRateAndElapsed) {
  ProgressOptions o;
  o.label = "fit";
  o.unit = "iterations";
  EXPECT_EQ(FormatProgressLine(o, 6, 3.0, "cost 1.5"),
            "fit: 6 iterations, 2.0 iterations/s, 3 s, cost 1.5");
}

TEST(Progress, TerminalRedrawsOneLineAndFinishEndsIt) {
  std::ostringstream out;
  {
    Progress p(&out, Opts(true, 5.0, 0.0));  // redraw on every update
    p.Update(20);
    p.Update(30, "x");
    p.Finish(40, "done");
  }
  const std::string s = out.str();
  EXPECT_EQ(Count(s, "\r\033[K"), 3) << s;
  EXPECT_EQ(Count(s, "\n"), 1) << s;  // only the final line ends
  EXPECT_EQ(s.back(), '\n');
  EXPECT_EQ(s.rfind("\r\033[Kstudy: 20/100 points (20.0 %), ", 0), 0u) << s;
  EXPECT_NE(s.find("study: 40/100 points (40.0 %), "), std::string::npos) << s;
  EXPECT_NE(s.find(", done\n"), std::string::npos) << s;
}

TEST(Progress, TerminalLineLeftOpenIsEndedByTheDestructor) {
  std::ostringstream out;
  {
    Progress p(&out, Opts(true, 5.0, 0.0));
    p.Update(20);
    EXPECT_EQ(out.str().find('\n'), std::string::npos);
  }
  EXPECT_EQ(out.str().back(), '\n');
}

TEST(Progress, TerminalRedrawIsThrottled) {
  std::ostringstream out;
  Progress p(&out, Opts(true, 0.0, 3600.0));
  for (long k = 11; k < 60; ++k) p.Update(k);
  EXPECT_EQ(out.str(), "");  // within the first redraw interval
  p.Finish(60);
  EXPECT_EQ(Count(out.str(), "\r\033[K"), 1);
}

TEST(Progress, PlainOutputPrintsWholeLinesWithoutControlCodes) {
  std::ostringstream out;
  Progress p(&out, Opts(false, 0.0));
  p.Update(50, "1 failed");
  p.Update(70);
  p.Finish(100);
  const std::string s = out.str();
  EXPECT_EQ(s.find('\r'), std::string::npos);
  EXPECT_EQ(s.find('\033'), std::string::npos);
  EXPECT_EQ(Count(s, "\n"), 3) << s;
  EXPECT_NE(s.find("study: 50/100 points (50.0 %), "), std::string::npos) << s;
  EXPECT_NE(s.find(", 1 failed\n"), std::string::npos) << s;
  EXPECT_NE(s.find("study: 100/100 points (100.0 %), "), std::string::npos) << s;
}

TEST(Progress, PlainOutputIsPeriodicNotPerUpdate) {
  std::ostringstream out;
  Progress p(&out, Opts(false, 3600.0));
  for (long k = 11; k < 100; ++k) p.Update(k);
  EXPECT_EQ(out.str(), "");  // a short job leaves one line in a log, not one per point
  p.Finish(100);
  EXPECT_EQ(Count(out.str(), "\n"), 1);
}

TEST(Progress, NullStreamIsSilent) {
  Progress p(nullptr, Opts(true, 0.0, 0.0));
  p.Update(20);
  p.Finish(30);  // nothing to check but that it does not crash
}

}  // namespace
}  // namespace wedgeshift
