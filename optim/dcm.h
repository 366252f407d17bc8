#pragma once
// ASAM DCM 2.0 (KONSERVIERUNG_FORMAT 2.0) export of shift calibrations, the text format INCA
// and CANape import: one KENNLINIE per knot vector (X = time in the phase in s, values = the
// desired F_n in N, the current in A or the pressure in bar), one FESTWERT per phase duration
// and per threshold/gain, each with LANGNAME and units, "*" comments naming the source.
// Several calibrations of one shift at different throttles become KENNFELD maps over
// (knot index, throttle) where the knot times differ, see WriteDcmMaps.
#include <string>
#include <vector>

#include "core/shift/shift_calibration.h"

namespace wedgeshift {

struct DcmOptions {
  std::string comment;  // one or more lines, written as "* ..." at the top
};

// One calibration: names are "<calibration name>.<phase>.<profile>" (KENNLINIE) and
// "<calibration name>.<phase>.duration" / "<calibration name>.<threshold>" (FESTWERT).
// Profiles left at their constant-zero default are not written.
std::string CalibrationDcm(const ShiftCalibration& c, const DcmOptions& o);

// The blocks of one calibration without the file header (to concatenate several).
std::string CalibrationDcmBlocks(const ShiftCalibration& c);

// Calibrations of one shift at several throttles (same phases and knot counts): per profile a
// KENNFELD over X = knot index (0..n-1) and Y = throttle in %, values = the knot values, and a
// second KENNFELD "<...>.time" with the knot times; per phase a KENNLINIE of the duration over
// throttle. `name` replaces the calibration names.
std::string CalibrationMapsDcmBlocks(const std::string& name,
                                     const std::vector<ShiftCalibration>& calibrations,
                                     const std::vector<double>& throttle_pct);

// "KONSERVIERUNG_FORMAT 2.0" header with the comment lines.
std::string DcmHeader(const DcmOptions& o);

}  // namespace wedgeshift
