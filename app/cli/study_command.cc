#include "app/cli/study_command.h"

#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <filesystem>
#include <iostream>
#include <thread>

#include "app/cli/job_options.h"
#include "core/common/parallel_for.h"
#include "io/progress.h"
#include "io/run_output.h"
#include "studies/mpi_runner.h"
#include "studies/nested/nested_calibration.h"
#include "studies/study_report.h"
#include "studies/study_runner.h"

namespace wedgeshift {

StudyCommands AddStudyCommands(CLI::App& app) {
  StudyCommands c;
  c.study = app.add_subcommand(
      "study",
      "Design trade study from a study file (data/studies/*.yaml): evaluate every point on "
      "threads (--jobs) or MPI ranks (mpirun -np K wedgeshift study ...), store the results in "
      "DIR/results.sqlite (resumable: rerun the same command), export results.csv, pareto.csv, "
      "sensitivity.csv and report.html");
  AddInputAndOut(c.study, "STUDY", &c.study_file,
                 "study YAML file (e.g. data/studies/alpha_n_1_2_and_5_6.yaml; format in data/studies/README.md)",
                 &c.out_dir, "output folder (default runs/<study file name>)");
  AddJobs(c.study, &c.jobs, "worker threads (default: every core); under mpirun each rank uses one");
  c.study->add_flag("--restart", c.restart,
                    "discard the results already in DIR/results.sqlite and start again (needed "
                    "when the study file changed)");
  c.study->add_flag("--run-folders", c.run_folders,
                    "also write each point's run folders, DIR/runs/<point>/<scenario label>/ "
                    "(trajectory.csv, metrics.json, config.yaml, as `simulate`)");
  c.report = app.add_subcommand("study-report",
                                "Rebuild results.csv, pareto.csv, sensitivity.csv and report.html "
                                "of a study folder from its results.sqlite");
  c.report->add_option("DIR", c.report_dir, "study output folder")->required()->check(CLI::ExistingDirectory);
  return c;
}

int StudyCommands::Run(std::ostream& out) const {
  if (report && *report) {
    const std::vector<std::string> files = RebuildStudyReport(report_dir);
    out << "study-report:";
    for (std::size_t i = 0; i < files.size(); ++i) out << (i ? ", " : " ") << files[i];
    out << "\n";
    return 0;
  }
#ifdef __GLIBC__
  // Thousands of simulations allocate and free the same few MB of trajectory: without this,
  // glibc hands the pages back after each one (madvise) and faults them in again (measured:
  // 100 page faults and ~2 ms of system time per point, about 90 % of it gone with these settings).
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
#endif
  StudyOptions opt;
  opt.study_file = study_file;
  opt.out_dir = out_dir.empty() ? "runs/" + std::filesystem::path(study_file).stem().string() : out_dir;
  opt.jobs = static_cast<int>(ThreadCount(jobs));
  opt.restart = restart;
  opt.observer = TerminalObserver("study", "points", &std::cerr, 5.0);
  opt.calibration = MakeNestedCalibration;  // per-point calibration (studies/nested/)
  if (run_folders) {
    const std::filesystem::path runs = std::filesystem::path(opt.out_dir) / "runs";
    opt.run_folder = [runs](long point, const std::string& label, const Scenario& sc,
                            const SimulateOutcome& outcome) {
      WriteRunFolder((runs / std::to_string(point) / label).string(), sc, outcome);
    };
  }
  if (LaunchedByMpirun()) return RunStudyMpi(opt);
  RunStudy(opt);
  return 0;
}

}  // namespace wedgeshift
