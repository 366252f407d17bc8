#pragma once
// Where the one CVODE loop (core/sim/cvode_stop_loop.h) stands at a root return, before the
// switch there: what a run saved at that root (core/sim/simulate.h, RunSnapshot) needs besides
// the state to go on exactly as the saved run would have. No SUNDIALS type, so the snapshot's
// holders need not include CVODE.
#include <cstddef>
#include <vector>

namespace wedgeshift {

struct StopLoopPosition {
  double t = 0.0;             // the root's time (CVODE's)
  long sample_index = 0;      // the next sample row due: t0 + sample_index · sample_dt
  double last_emitted = 0.0;  // time of the last row emitted
  std::size_t next_stop = 0;  // index of the next stop (breakpoint or t_end)
  std::vector<int> dirs;      // which roots crossed, as CVodeGetRootInfo gave them
};

}  // namespace wedgeshift
