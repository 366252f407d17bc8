// Shift calibration: phase order by kind (paper §4.1–4.2) and its errors; the sequencer's times.
#include "core/shift/shift_calibration.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/shift/shift_sequencer.h"
#include "tests/core/test_support/expect_input_error.h"

namespace wedgeshift {
namespace {

ShiftCalibration Cal(const std::string& kind, const std::vector<std::string>& names) {
  ShiftCalibration c;
  c.name = "test";
  c.kind = kind;
  c.from_gear = "1";
  c.to_gear = "2";
  c.command_time = 1.0;
  for (const auto& n : names) {
    ShiftPhase p;
    p.name = n;
    p.duration = 0.1;
    c.phases.push_back(p);
  }
  return c;
}

void ExpectError(const ShiftCalibration& c, const std::vector<std::string>& parts) {
  test_support::ExpectInputError([&] { c.Validate("shift.yaml"); }, parts);
}

TEST(ShiftCalibration, PhaseOrderDiffersForUpAndDownshift) {
  EXPECT_EQ(PhaseOrder("upshift"), (std::vector<std::string>{"fill", "torque", "inertia", "end"}));
  EXPECT_EQ(PhaseOrder("downshift"),
            (std::vector<std::string>{"fill", "inertia", "torque", "end"}));
  EXPECT_NO_THROW(Cal("upshift", PhaseOrder("upshift")).Validate("x"));
  EXPECT_NO_THROW(Cal("downshift", PhaseOrder("downshift")).Validate("x"));
}

TEST(ShiftCalibration, WrongOrderCountAndConditionAreRejected) {
  ExpectError(Cal("downshift", PhaseOrder("upshift")),
              {"shift.yaml: phases[1].name", "fill, inertia, torque, end"});
  ExpectError(Cal("upshift", {"fill", "torque"}), {"shift.yaml: phases", "has 4 phases"});
  ShiftCalibration same = Cal("upshift", PhaseOrder("upshift"));
  same.to_gear = "1";
  ExpectError(same, {"to_gear", "same gear"});
  ShiftCalibration cond = Cal("upshift", PhaseOrder("upshift"));
  cond.phases[0].end_when = "oncoming_slip_below";
  ExpectError(cond, {"phases[0].end_when", "inertia phase"});
}

TEST(ShiftSequencer, WalksThePhasesAndReportsItsTimes) {
  ShiftCalibration c = Cal("upshift", PhaseOrder("upshift"));
  c.phases[1].oncoming_current = Profile{{0.0, 0.05, 0.1}, {1.0, 2.0, 2.0}};
  ShiftSequencer s(&c);
  EXPECT_FALSE(s.commanded());
  EXPECT_DOUBLE_EQ(s.PhaseEndTime(), 1.0);  // the command
  double g[kShiftRoots];
  s.Roots(0.5, g);
  EXPECT_DOUBLE_EQ(g[0], -0.5);
  s.Advance(1.0);  // fill
  EXPECT_EQ(s.command_phase().name, "fill");
  EXPECT_DOUBLE_EQ(s.PhaseEndTime(), 1.1);
  s.Advance(1.1);  // torque: its profile kinks at 1.15 and 1.2
  EXPECT_NEAR(s.NextKink(1.1), 1.15, 1e-12);
  EXPECT_NEAR(s.NextKink(1.15), 1.2, 1e-12);
  EXPECT_NEAR(s.PhaseTime(1.13), 0.03, 1e-12);
  s.Advance(1.18);  // ended early (a condition)
  s.Advance(1.3);
  s.Advance(1.4);
  EXPECT_TRUE(s.done());
  EXPECT_EQ(s.command_phase().name, "end");  // its commands hold after the end
  EXPECT_TRUE(std::isinf(s.PhaseEndTime()));
  EXPECT_DOUBLE_EQ(s.phase_starts()[2], 1.18);
  EXPECT_DOUBLE_EQ(s.phase_starts()[4], 1.4);
}

// The kink root must cross zero at every kink of the phase's profiles (so the integrator
// stops and restarts there, CONVENTIONS.md), and be continuous between them. It was
// t − NextKink(t), which jumps from 0⁻ to the next gap and never changes sign.
TEST(ShiftSequencer, KinkRootChangesSignAtEveryKink) {
  ShiftCalibration c = Cal("upshift", PhaseOrder("upshift"));
  c.phases[1].oncoming_current = Profile{{0.0, 0.02, 0.05}, {1.0, 2.0, 2.0}};
  c.phases[1].offgoing_force = Profile{{0.0, 0.08}, {0.0, 5.0}};
  ShiftSequencer s(&c);
  double g[kShiftRoots];
  s.Roots(0.5, g);
  EXPECT_EQ(g[2], -1.0);  // before the command: no kinks
  s.Advance(1.0);
  s.Roots(1.05, g);
  EXPECT_EQ(g[2], -1.0);  // fill has constant commands
  s.Advance(1.1);         // torque: kinks at 1.12, 1.15, 1.18
  const std::vector<double> kinks = {1.12, 1.15, 1.18};
  double sign_before = 0.0;
  for (std::size_t i = 0; i < kinks.size(); ++i) {
    double lo[kShiftRoots], at[kShiftRoots], hi[kShiftRoots];
    s.Roots(kinks[i] - 1e-4, lo);
    s.Roots(kinks[i], at);
    s.Roots(kinks[i] + 1e-4, hi);
    EXPECT_LT(lo[2] * hi[2], 0.0) << "kink " << kinks[i];
    EXPECT_NEAR(at[2], 0.0, 1e-12) << "kink " << kinks[i];
    EXPECT_NEAR(lo[2], -hi[2], 1e-9) << "kink " << kinks[i];
    if (i > 0) EXPECT_EQ(lo[2] > 0, sign_before > 0) << "no crossing between kinks";
    sign_before = hi[2];
  }
  s.Roots(1.11, g);
  EXPECT_NEAR(g[2], -0.01, 1e-12);  // before the first kink: t − k_0
  s.Roots(1.3, g);
  EXPECT_NEAR(g[2], 0.12, 1e-12);  // after the last: keeps its sign, no further crossing
  s.Advance(1.2);  // inertia: constant commands again
  s.Roots(1.25, g);
  EXPECT_EQ(g[2], -1.0);
}

}  // namespace
}  // namespace wedgeshift
