#pragma once
// `wedgeshift study STUDY.yaml --out DIR [--jobs N] [--restart]` and
// `wedgeshift study-report DIR` (studies/). main() adds them with one call and dispatches with
// one more:
//   StudyCommands studies = AddStudyCommands(app);
//   if (studies.Selected()) return studies.Run(std::cout);
#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

namespace wedgeshift {

struct StudyCommands {
  CLI::App* study = nullptr;
  CLI::App* report = nullptr;
  std::string study_file, out_dir, report_dir;
  int jobs = 0;
  bool restart = false;
  bool run_folders = false;
  bool Selected() const { return (study && *study) || (report && *report); }
  int Run(std::ostream& out) const;
};

StudyCommands AddStudyCommands(CLI::App& app);

}  // namespace wedgeshift
