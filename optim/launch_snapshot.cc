#include "optim/launch_snapshot.h"

#include <algorithm>

#include "core/common/parameter_path.h"

namespace wedgeshift {

std::string LaunchNotSharedReason(const std::vector<std::string>& parameters) {
  // The fields of a shift phase (core/shift/shift_calibration.h, ShiftPhase) that the model
  // reads only while the phase commands (PowertrainModel::CommandContext: after the command).
  static const std::vector<std::string> kPhaseFields = {
      "duration_s",        "oncoming_current",  "offgoing_current", "oncoming_pressure",
      "offgoing_pressure", "oncoming_force",    "offgoing_force"};
  for (const std::string& p : parameters) {
    const std::vector<std::string> s = SplitParameterPath(p);
    const bool phase_field = s.size() >= 5 && s[0] == "powertrain" && s[1] == "shift" &&
                             s[2] == "phases" &&
                             std::find(kPhaseFields.begin(), kPhaseFields.end(), s[4]) !=
                                 kPhaseFields.end() &&
                             (s[4] == "duration_s" ? s.size() == 5 : s.size() >= 6);
    if (!phase_field)
      return "variable " + p + " may act before the shift command (only a shift phase's "
             "duration_s and its command profiles' knots are known not to)";
  }
  return "";
}

}  // namespace wedgeshift
