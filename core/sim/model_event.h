#pragma once
// A discrete event of a run (a mode switch, a lock, a phase start), as events.csv lists it,
// and the restart convention after one.
#include <string>

namespace wedgeshift {

struct ModelEvent {
  double time_s;
  std::string actuator;
  std::string what;   // "slope", "contact", "release", "force>0", "force<0", ...
  double value;       // e.g. S_wb at the event, m
};

// "Just after" a restart time (an event or a breakpoint), for reading the command that is
// about to act (s).
inline constexpr double kJustAfter = 1e-9;

}  // namespace wedgeshift
