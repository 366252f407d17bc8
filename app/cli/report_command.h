#pragma once
// `wedgeshift report RUN_DIR... [--out FILE.html]`: one self-contained HTML file over several run
// folders, the paper's Figs 11–13 overlaid per run plus a metrics table (io/html_report.h).
#include <ostream>
#include <string>
#include <vector>

namespace wedgeshift {

// Writes the report to out_file (empty: report.html in the current directory) and prints one
// line naming it. Throws InputError naming the folder or file for a missing or broken run folder.
// `extra_signals`: more panels, one per column name (or suffix, e.g. clutch_torque_Nm), for a
// repeatable `--signal NAME`.
int RunReport(const std::vector<std::string>& run_dirs, const std::string& out_file,
              std::ostream& out, const std::vector<std::string>& extra_signals = {});

}  // namespace wedgeshift
