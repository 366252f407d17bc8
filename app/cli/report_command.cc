#include "app/cli/report_command.h"

#include "io/html_report.h"

namespace wedgeshift {

int RunReport(const std::vector<std::string>& run_dirs, const std::string& out_file,
              std::ostream& out, const std::vector<std::string>& extra_signals) {
  const std::string file = out_file.empty() ? "report.html" : out_file;
  ReportOptions options;
  options.extra_signals = extra_signals;
  const std::size_t panels = WriteHtmlReport(run_dirs, file, options);
  out << "report: " << run_dirs.size() << (run_dirs.size() == 1 ? " run, " : " runs, ") << panels
      << (panels == 1 ? " panel" : " panels") << " -> " << file << "\n";
  return 0;
}

}  // namespace wedgeshift
