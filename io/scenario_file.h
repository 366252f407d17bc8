#pragma once
// Scenario files, including derived ones: a file of the form
//
//   base: a_upshift_1_2_slope_a.yaml      # relative to this file
//   set:                                   # overrides, as with --set
//     name: b_upshift_1_2_slope_b
//     powertrain.shift.wrong_slope: true
//
// is the base scenario with those overrides (the paper's variants of one shift differ in one or
// two keys; copying the whole file would let them drift apart). Command-line overrides apply
// on top. Any other file is an ordinary scenario.
#include <string>

#include "io/overrides.h"
#include "core/sim/scenario.h"

namespace wedgeshift {

void LoadScenarioFile(const std::string& path, Scenario* out, const Overrides& overrides = {});
// The same for scenario text held in memory (studies, the fuzz tests); `path` names it in
// messages and is the base for its relative file names (`base:`, component files).
void LoadScenarioString(const std::string& text, const std::string& path, Scenario* out,
                        const Overrides& overrides = {});

}  // namespace wedgeshift
