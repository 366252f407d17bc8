// The fit's job API (calib/fit_job.h, issue 19): options validated before any work, the
// brief report and progress through the observer, the summary from memory equal to the
// summary.json it writes, and nothing written when asked so.
#include "calib/fit_job.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "calib/fit_problem.h"
#include "core/common/error.h"

namespace wedgeshift {
namespace {

const std::string kProblem = std::string(WEDGESHIFT_SOURCE_DIR) + "/data/fits/bench_fit.yaml";

std::string TempDir(const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / "wedgeshift_fit_job" / name;
  std::filesystem::remove_all(d);
  return d.string();
}

TEST(FitJob, ValidateNamesTheOption) {
  std::string why;
  FitOptions o;
  EXPECT_TRUE(o.Validate(&why));
  o.threads = -1;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_EQ(why.rfind("threads -1: ", 0), 0u) << why;
  o.threads = 0;
  o.max_iterations = -2;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_EQ(why.rfind("max_iterations -2: ", 0), 0u) << why;
  // RunFit refuses them before reading a log.
  try {
    (void)RunFit(o, LoadFitProblem(kProblem));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("fit: max_iterations -2: ", 0), 0u) << e.what();
  }
}

TEST(FitJob, ReportsThroughTheObserverAndWritesWhatItReturns) {
  FitOptions o;
  o.max_iterations = 2;
  o.threads = 2;
  o.out_dir = TempDir("written");
  std::vector<std::string> messages;
  std::vector<JobProgress> progress;
  JobObserver ob;
  ob.message = [&](const std::string& line) { messages.push_back(line); };
  ob.progress = [&](const JobProgress& p) { progress.push_back(p); };
  const FitSummary s = RunFit(o, LoadFitProblem(kProblem), ob);
  ASSERT_FALSE(messages.empty());
  EXPECT_EQ(messages[0], s.BriefReport() + "\n");
  EXPECT_EQ(s.BriefReport().rfind("bench_fit: 4 logs, ", 0), 0u) << s.BriefReport();
  EXPECT_EQ(messages.size(), 1 + s.data_warnings.size());
  ASSERT_FALSE(progress.empty());
  EXPECT_TRUE(progress.back().final);
  EXPECT_EQ(progress.back().done, s.result.iterations);
  for (const JobProgress& p : progress) EXPECT_EQ(p.total, 2);
  EXPECT_LE(s.result.iterations, 2);
  EXPECT_EQ(s.dir, o.out_dir);
  std::ifstream f(o.out_dir + "/summary.json");
  std::stringstream text;
  text << f.rdbuf();
  EXPECT_EQ(text.str(), s.summary_json);
  EXPECT_TRUE(std::filesystem::exists(o.out_dir + "/fitted.yaml"));
  EXPECT_NE(s.FullReport().find("-> " + o.out_dir + "/"), std::string::npos);
  EXPECT_EQ(s.ExitCode(), s.result.trustworthy ? 0 : 3);
}

TEST(FitJob, WritesNothingWhenAskedAndTheSummaryIsTheSame) {
  FitOptions o;
  o.max_iterations = 1;
  o.threads = 2;
  o.progress = false;
  o.write_outputs = false;
  o.out_dir = TempDir("not_written");
  int reports = 0;
  JobObserver ob;
  ob.progress = [&](const JobProgress&) { ++reports; };
  const FitSummary s = RunFit(o, LoadFitProblem(kProblem), ob);
  EXPECT_EQ(reports, 0);  // progress off
  EXPECT_TRUE(s.dir.empty());
  EXPECT_FALSE(std::filesystem::exists(o.out_dir));
  EXPECT_FALSE(s.summary_json.empty());
  EXPECT_EQ(s.FullReport().find("(fitted.yaml, summary.json"), std::string::npos);
  EXPECT_EQ(s.logs, 4u);
  EXPECT_EQ(s.variables, s.result.parameters.size());
}

}  // namespace
}  // namespace wedgeshift
