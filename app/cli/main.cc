// wedgeshift: simulate dual-wedge clutch actuators and the AT powertrain from config files.
#include <csignal>
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "app/cli/commands.h"
#include "app/cli/design_command.h"
#include "app/cli/fit_command.h"
#include "app/cli/gradient_command.h"
#include "app/cli/keys_command.h"
#include "app/cli/optimise_command.h"
#include "app/cli/paper_command.h"
#include "app/cli/report_command.h"
#include "app/cli/study_command.h"
#include "core/common/error.h"

int main(int argc, char** argv) {
  using namespace wedgeshift;
  // A file-size limit (ulimit -f) must fail the write (EFBIG: an error naming the file) instead
  // of killing the process with SIGXFSZ half-way through a row (issue 21 §1).
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"wedgeshift: dual-wedge clutch actuator and automatic-transmission simulator"};
  app.require_subcommand(1);
  // Parse errors on one line, like every other error of the tool.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("wedgeshift: error: ") + e.what() + "\n";
  });

  SimulateArgs sim;
  CLI::App* simulate = app.add_subcommand("simulate", "Run a scenario; write trajectory.csv, "
                                                      "metrics.json and config.yaml to a run folder");
  simulate->add_option("SCENARIO", sim.scenario, "scenario YAML file (e.g. data/scenarios/*.yaml)")
      ->required()->check(CLI::ExistingFile);
  simulate->add_option("--set", sim.sets,
                       "override a parameter by its dotted name, e.g. "
                       "--set bench.actuator.alpha_deg=9.5 (repeatable; see `params`)");
  simulate->add_option("--out", sim.out_dir, "run folder (default runs/<scenario name>)");
  simulate->add_option("--max-output-GB", sim.max_output_GB,
                       "largest trajectory.csv to write, estimated before the run as "
                       "(t_end_s x sample_rate_Hz + 1) rows x columns x 12 bytes (default 2)")
      ->check(CLI::PositiveNumber);

  std::string gearbox_file;
  bool gears_json = false;
  CLI::App* gears = app.add_subcommand("gears", "Ratio of every gear, clutch slips per unit input "
                                                "speed, locked-clutch torques per unit input torque");
  gears->add_option("GEARBOX", gearbox_file, "gearbox YAML (e.g. data/gearbox/6t40.yaml)")
      ->required()->check(CLI::ExistingFile);
  gears->add_flag("--json", gears_json, "print JSON instead of a table");

  std::string actuator_file;
  bool statics_json = false;
  CLI::App* statics = app.add_subcommand("statics", "Wedge statics (paper eqs 4-5): F_n per ampere "
                                                    "for both slopes and slip signs, self-locking margin");
  statics->add_option("ACTUATOR", actuator_file,
                      "dual-wedge actuator YAML (e.g. data/actuators/dual_wedge_consistent.yaml)")
      ->required()->check(CLI::ExistingFile);
  statics->add_flag("--json", statics_json, "print JSON instead of text");

  std::string params_file;
  CLI::App* params = app.add_subcommand("params", "List every parameter path of a scenario (what "
                                                  "--set accepts) with its value in key units");
  params->add_option("SCENARIO", params_file, "scenario YAML file")->required()->check(CLI::ExistingFile);

  std::vector<std::string> report_dirs, report_signals;
  std::string report_out = "report.html";
  CLI::App* report = app.add_subcommand("report", "One self-contained HTML file with the plots of "
                                                  "paper Figs 11-13 overlaying several runs, and "
                                                  "their metrics");
  report->add_option("RUN_DIR", report_dirs, "run folders written by `simulate`")
      ->required()->check(CLI::ExistingDirectory);
  report->add_option("--out", report_out, "HTML file to write (default report.html)");
  report->add_option("--signal", report_signals,
                     "extra trajectory column to plot, e.g. engine_speed_rpm (repeatable)");

  std::string paper_data, paper_out = "runs/paper";
  CLI::App* paper = app.add_subcommand("paper", "Run the paper's scenarios (a)-(g), write their run "
                                                "folders and report.html, and print the paper's "
                                                "headline numbers beside ours");
  paper->add_option("--data", paper_data,
                    "data folder holding scenarios/ (default: ./data, else the installed "
                    "share/wedgeshift/data, else the source tree's data/)")
      ->check(CLI::ExistingDirectory);
  paper->add_option("--out", paper_out, "output folder (default runs/paper)");

  AddCalibCommands(app);  // fit, synth-log (calib/)
  StudyCommands studies = AddStudyCommands(app);
  const auto optimise = AddOptimiseCommand(app);
  const auto design = AddDesignCommand(app);
  const auto gradient = AddGradientCommand(app);
  const auto keys = AddKeysCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (studies.Selected()) return studies.Run(std::cout);
    if (*simulate) return RunSimulate(sim, std::cout);
    if (*gears) return RunGears(gearbox_file, gears_json, std::cout);
    if (*statics) return RunStatics(actuator_file, statics_json, std::cout);
    if (*params) return RunParams(params_file, std::cout);
    if (*paper) return RunPaper(PaperDataDir(paper_data, argv[0]), paper_out, std::cout);
    if (*report) return RunReport(report_dirs, report_out, std::cout, report_signals);
    if (const int rc = optimise(); rc >= 0) return rc;
    if (const int rc = design(); rc >= 0) return rc;
    if (const int rc = gradient(); rc >= 0) return rc;
    if (const int rc = keys(); rc >= 0) return rc;
  } catch (const std::exception& e) {
    std::cerr << "wedgeshift: error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
