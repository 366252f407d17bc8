#pragma once
// Sharing the launch (issue 22): a calibration problem whose every free variable acts only
// from the shift command on simulates each operating point's launch once, saved at the shift
// command (core/sim/simulate.h, RunSnapshot), and every evaluation goes on from there. The run
// from the snapshot is bit-identical to the full run (tests/optim/launch_snapshot_test.cc),
// so the answers, the cache and the golden outputs do not move; on the dyno problems (a 8 s
// launch before a ~1.5 s shift) an evaluation costs about 0.3 of a full run (optim/README.md:
// ≈ 4 ms against ≈ 14 ms).
//
// The rule is by the variable's key path, and conservative: only the shift's phases —
// powertrain.shift.phases.<phase>.duration_s and the knots (times and values) of the phase's
// six command profiles (on-coming / off-going current, pressure, force), all timed from the
// phase start, which is at or after the command — are known to act only from the command on.
// Anything else (the command time, time_limit_s, the launch, the throttle, any hardware or
// vehicle parameter, the solver settings) means full runs. Simulate also refuses a snapshot
// that visibly does not fit (x(0), the stops, the sample grid, the solver, the metric window).
#include <string>
#include <vector>

namespace wedgeshift {

// "" when every path (dotted parameter paths, problem_file.h's variables[].parameter) acts
// only from the shift command on; else why not, naming the first that may act before it.
std::string LaunchNotSharedReason(const std::vector<std::string>& parameters);

}  // namespace wedgeshift
