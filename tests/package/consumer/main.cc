// consumer SCENARIO METRICS_JSON: runs SCENARIO through the installed library and checks that
// its shift completes and that its shift time equals the one in METRICS_JSON (written by the
// installed `wedgeshift simulate` for the same scenario). Exit 0 when they agree.
#include <cstdio>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "io/scenario_file.h"
#include "core/common/error.h"
#include "core/sim/simulate.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: consumer SCENARIO METRICS_JSON\n";
    return 2;
  }
  try {
    wedgeshift::Scenario sc;
    wedgeshift::LoadScenarioFile(argv[1], &sc);
    const wedgeshift::SimulateOutcome r = wedgeshift::Simulate(sc);
    if (!r.ok()) throw wedgeshift::SimulationError(r.error);
    const double completed = r.result.MetricValue("shift.completed");
    const double shift_time = r.result.MetricValue("shift.shift_time_s");
    std::ifstream in(argv[2]);
    const nlohmann::json cli = nlohmann::json::parse(in);
    const double cli_shift_time = cli.at("shift").at("shift_time_s").get<double>();
    std::printf("%s: %zu rows, shift completed %g, shift time %.17g s (CLI %.17g s)\n",
                sc.name.c_str(), r.result.trajectory.rows.size(), completed, shift_time,
                cli_shift_time);
    return completed == 1.0 && shift_time == cli_shift_time ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "consumer: error: " << e.what() << "\n";
    return 1;
  }
}
