#include <iomanip>

#include "app/cli/commands.h"
#include "app/cli/run_output.h"
#include "app/io/overrides.h"
#include "app/io/scenario_file.h"
#include "app/io/yaml_archive.h"
#include "core/common/parameter_path.h"
#include "core/sim/scenario.h"
#include "core/sim/simulate.h"
#include "core/common/error.h"

namespace wedgeshift {

int RunSimulate(const SimulateArgs& args, std::ostream& out) {
  Scenario sc;
  LoadScenarioFile(args.scenario, &sc, Overrides::Parse(args.sets));
  const std::string dir = args.out_dir.empty() ? "runs/" + sc.name : args.out_dir;
  SimulateOutcome r;
  try {
    r = Simulate(sc);
  } catch (const InputError& e) {
    throw InputError(args.scenario + ": " + e.what());
  }
  // Written whether or not the run finished: a partial trajectory is kept, not lost.
  WriteRunFolder(dir, sc, r);
  const SolverStats& s = r.result.stats;
  out << sc.name << ": " << (r.ok() ? "done" : "FAILED") << ", " << r.result.trajectory.rows.size()
      << " samples, " << s.steps << " steps, " << s.rhs_evals << " RHS, " << s.jac_evals
      << " Jacobians, " << s.events << " events, " << std::setprecision(3)
      << r.result.wall_time_s * 1e3 << " ms -> " << dir << "/\n";
  if (!r.ok()) throw SimulationError(r.error + " (partial results in " + dir + "/)");
  return 0;
}

int RunParams(const std::string& scenario_file, std::ostream& out) {
  Scenario sc;
  LoadScenarioFile(scenario_file, &sc);
  // Every real parameter (profile knots and named phases included), then the integer counts.
  std::vector<std::pair<std::string, int>> counts;
  for (const std::string& path : ListAllParameters(&sc, &counts)) {
    const ParameterRef p = ResolveParameter(&sc, path);
    out << path << " = " << std::setprecision(10) << p.GetInKeyUnits() << "\n";
  }
  for (const auto& [path, value] : counts) out << path << " = " << value << "  (integer)\n";
  return 0;
}

}  // namespace wedgeshift
