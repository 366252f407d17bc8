#pragma once
// `wedgeshift fit PROBLEM.yaml --out DIR`, `wedgeshift synth-log SPEC.yaml --out DIR` and
// `wedgeshift fit-paper-losses` (calib/): registered on the app with one call from main.cc. Each subcommand runs from its
// own callback and ends the parse with its exit code (CLI::Success / CLI::RuntimeError), so
// main's dispatch needs no entry for it.
#include <ostream>
#include <string>

namespace CLI {
class App;
}

namespace wedgeshift {

void AddCalibCommands(CLI::App& app);

struct FitArgs {
  std::string problem;
  std::string out_dir;       // empty: runs/fit_<problem name>
  int threads = 0;           // 0: the problem's solver.threads
  bool quiet = false;
};
// Flags -> RunFit (calib/fit_job.h) -> its report on `out`; the exit code.
int RunFitCommand(const FitArgs& args, std::ostream& out);
// The paper's bench numbers (calib/paper_losses.h), two parameter sets.
int RunFitPaperLosses(const std::string& data_dir, std::ostream& out);
int RunSynthLog(const std::string& spec, const std::string& out_dir, std::ostream& out);

}  // namespace wedgeshift
