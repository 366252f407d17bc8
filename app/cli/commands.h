#pragma once
// The subcommands of the `wedgeshift` tool. Each prints to `out` and returns the exit code;
// errors are thrown (InputError, SimulationError) and reported by main() on one line.
#include <ostream>
#include <string>
#include <vector>

namespace wedgeshift {

struct SimulateArgs {
  std::string scenario;
  std::vector<std::string> sets;  // "key=value"
  std::string out_dir;            // empty: runs/<scenario name>
  double max_output_GB = 2.0;     // trajectory.csv estimated before the run (issue 21 §3)
};
int RunSimulate(const SimulateArgs& args, std::ostream& out);

// Ratio of every gear, clutch slips per unit input speed, locked-clutch torques per unit
// input torque (MODEL.md §5).
int RunGears(const std::string& gearbox_file, bool json, std::ostream& out);

// Paper eqs 4–5 and MODEL.md §1 for a dual-wedge actuator file.
int RunStatics(const std::string& actuator_file, bool json, std::ostream& out);

// Every parameter path of a scenario (what --set and the optimisers accept), with its value.
int RunParams(const std::string& scenario_file, std::ostream& out);

}  // namespace wedgeshift
