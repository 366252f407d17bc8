#pragma once
// What a shift did (the model's record of its events), for the shift metrics: a plain record,
// so core/shift depends on nothing in core/sim (the model includes shift/, not the reverse).
#include <string>
#include <vector>

namespace wedgeshift {

// What a shift did, for the shift metrics.
struct ShiftTimeline {
  bool active = false;
  std::string oncoming, offgoing;       // clutch names
  double command_time = 0.0;
  std::vector<std::string> phase_names;
  std::vector<double> phase_starts;     // NaN if not reached; last entry = end of the last phase
  double lock_time = -1.0;              // on-coming stuck (sync), −1 if never
  double release_time = -1.0;           // off-going broke away, −1 if never
  int oncoming_slope = 0;               // W used by the on-coming actuator (0: hydraulic)
};

}  // namespace wedgeshift
