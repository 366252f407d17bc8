// The driveline's shift metrics (core/driveline/driveline_shift.h) on a hand-made window with
// known answers: the driveline's columns mapped onto the shift metrics', the timeline from the
// clutch events, the output torque's pre-shift level, dip and overshoot, the jerk of a linear
// acceleration, the input's flare and the tie-up of two crossing clutch torques; then the
// section's errors.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/driveline/driveline_shift.h"
#include "core/driveline/driveline_spec.h"

namespace wedgeshift {
namespace {

constexpr double kPi = 3.14159265358979323846;

DrivelineShift Shift() {
  DrivelineShift s;
  s.oncoming = "C2";
  s.offgoing = "B1";
  s.command_time = 0.2;
  s.vehicle = "car";
  s.input = "motor";
  s.output = "carrier";
  s.time_limit = 0.5;
  s.after_lock = 0.1;
  return s;
}

double Get(const std::vector<Metric>& m, const std::string& key) {
  for (const Metric& x : m)
    if (x.key == key) return x.value;
  ADD_FAILURE() << "no metric " << key;
  return std::nan("");
}

// Samples every 1 ms from 0.198 s (the two rows before the command) to 0.45 s, in the
// driveline's own column names, with
//   T_v(t)  = 300 + 50 sin(2π 10 (t − 0.2))     (after the command; 300 before)
//   a_v(t)  = 1 + 2 (t − 0.2)                    → jerk 2 m/s³ everywhere
//   ω_motor = 300 + 10 sin(2π 5 (t − 0.2))       → flare 10 rad/s at 0.25 s
//   T_C2    = 1000 (t − 0.2), T_B1 = 200 − 4000 (t − 0.2) (clipped at 0): equal at 0.24 s, 40 N·m
Trajectory Window() {
  Trajectory w;
  w.columns = {"time_s",       "motor_w_rad_s",  "carrier_w_rad_s",   "B1_mode",
               "B1_torque_Nm", "B1_fn_N",        "C2_torque_Nm",      "C2_fn_N",
               "car_shaft_torque_Nm", "car_speed_kmh", "car_accel_m_s2"};
  for (int k = 198; k <= 450; ++k) {
    const double t = k * 1e-3, s = std::max(0.0, t - 0.2);
    const double T = 300.0 + 50.0 * std::sin(2.0 * kPi * 10.0 * s);
    const double w_in = 300.0 + 10.0 * std::sin(2.0 * kPi * 5.0 * s);
    w.rows.push_back({t, w_in, 100.0, 0.0, std::max(0.0, 200.0 - 4000.0 * s), 5000.0,
                      1000.0 * s, 3000.0 + 1000.0 * s, T, 30.0, 1.0 + 2.0 * (t - 0.2)});
  }
  return w;
}

TEST(DrivelineShift, TimelineTakesTheLastLockOfAStuckOncomingAndTheFirstRelease) {
  const DrivelineShift s = Shift();
  const std::vector<ModelEvent> ev = {{0.1, "C2", "lock", 0.0},  // before the command
                                      {0.21, "C2", "engage forward", 0.0},
                                      {0.25, "B1", "break-away forward", 0.0},
                                      {0.27, "C2", "lock", 0.0},
                                      {0.28, "C2", "break-away forward", 0.0},
                                      {0.3, "C2", "lock", 0.0},
                                      {0.31, "B1", "free", 0.0}};
  const ShiftTimeline tl = DrivelineShiftTimeline(s, ev, /*oncoming_stuck=*/true);
  EXPECT_TRUE(tl.active);
  EXPECT_EQ(tl.lock_time, 0.3);
  EXPECT_EQ(tl.release_time, 0.25);
  EXPECT_EQ(DrivelineShiftTimeline(s, ev, /*oncoming_stuck=*/false).lock_time, -1.0);
  DrivelineShift none;
  EXPECT_FALSE(DrivelineShiftTimeline(none, ev, true).active);
}

TEST(DrivelineShift, MetricsOfAHandMadeWindowMatchTheirClosedForms) {
  const DrivelineShift s = Shift();
  const std::vector<ModelEvent> ev = {{0.25, "B1", "break-away forward", 0.0},
                                      {0.3, "C2", "lock", 0.0}};
  const ShiftTimeline tl = DrivelineShiftTimeline(s, ev, true);
  std::string error;
  const std::vector<Metric> m = DrivelineShiftMetrics(Window(), s, tl, /*t_end=*/1.0, &error);
  EXPECT_EQ(error, "");
  EXPECT_EQ(Get(m, "shift.completed"), 1.0);
  EXPECT_NEAR(Get(m, "shift.shift_time_s"), 0.1, 1e-15);
  EXPECT_NEAR(Get(m, "shift.offgoing_release_s"), 0.05, 1e-15);
  EXPECT_NEAR(Get(m, "shift.window_end_s"), 0.4, 1e-15);  // lock + after_lock
  // T_v: 300 at the command, 350 at its crest (0.225 s), 250 at its trough (0.275 s).
  EXPECT_NEAR(Get(m, "shift.output_torque_pre_Nm"), 300.0, 1e-9);
  EXPECT_NEAR(Get(m, "shift.output_torque_dip_Nm"), 50.0, 1e-9);
  EXPECT_NEAR(Get(m, "shift.output_torque_overshoot_Nm"), 50.0, 1e-9);
  // The jerk of a linear acceleration: its slope, exactly, by central differences.
  EXPECT_NEAR(Get(m, "shift.jerk_rms_m_s3"), 2.0, 1e-9);
  EXPECT_NEAR(Get(m, "shift.jerk_peak_m_s3"), 2.0, 1e-9);
  // The flare: 10 rad/s above the input speed at the command, in rpm.
  EXPECT_NEAR(Get(m, "shift.engine_flare_rpm"), 10.0 * 30.0 / kPi, 1e-6);
  // Tie-up: min(|T_C2|, |T_B1|) peaks where the two lines cross, 0.24 s: 40 N·m.
  EXPECT_NEAR(Get(m, "shift.tie_up_torque_Nm"), 40.0, 1e-9);
  EXPECT_NEAR(Get(m, "shift.oncoming_peak_F_n_N"), 3200.0, 1e-9);  // at the window's end
  EXPECT_NEAR(Get(m, "shift.offgoing_peak_F_n_N"), 5000.0, 1e-9);

  // Not locked: no shift time, not completed, the window to the last row.
  const ShiftTimeline open = DrivelineShiftTimeline(s, ev, false);
  const std::vector<Metric> mo = DrivelineShiftMetrics(Window(), s, open, 1.0, &error);
  EXPECT_EQ(Get(mo, "shift.completed"), 0.0);
  for (const Metric& x : mo) EXPECT_NE(x.key, "shift.shift_time_s");
  // A run that ends before lock + after_lock: the metrics say so.
  DrivelineShiftMetrics(Window(), s, tl, /*t_end=*/0.35, &error);
  EXPECT_NE(error.find("raise t_end_s to at least 0.4 s"), std::string::npos) << error;
}

TEST(DrivelineShift, AMissingColumnIsNamed) {
  DrivelineShift s = Shift();
  s.vehicle = "truck";
  try {
    DrivelineShiftTrajectory(Window(), s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'truck_shaft_torque_Nm'"), std::string::npos)
        << e.what();
  }
}

// A minimal driveline with a vehicle for the section's checks.
DrivelineConfig Config() {
  DrivelineConfig d;
  d.members = {{"motor", 0.05, 100.0, 0.0}, {"wheel", 1.0, 100.0, 0.0}};
  DrivelineClutch c;
  c.name = "C2";
  c.a = "motor";
  c.b = "wheel";
  d.clutches = {c};
  DrivelineClutch b = c;
  b.name = "B1";
  b.b = "ground";
  d.clutches.push_back(b);
  DrivelineVehicle v;
  v.name = "car";
  v.output = "motor";
  v.member = "wheel";
  d.vehicles = {v};
  d.shift = Shift();
  d.shift.output = "wheel";
  return d;
}

std::string ErrorOf(const DrivelineConfig& d) {
  try {
    d.Validate("driveline");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DrivelineShift, TheSectionsReferencesAreChecked) {
  EXPECT_EQ(ErrorOf(Config()), "");
  DrivelineConfig d = Config();
  d.shift.oncoming = "C9";
  EXPECT_EQ(ErrorOf(d), "driveline.shift.oncoming: unknown clutch 'C9'; allowed: a clutch name");
  d = Config();
  d.shift.offgoing = "C2";
  EXPECT_EQ(ErrorOf(d),
            "driveline.shift.offgoing: the same clutch as oncoming; allowed: another clutch");
  d = Config();
  d.shift.vehicle = "bus";
  EXPECT_EQ(ErrorOf(d),
            "driveline.shift.vehicle: unknown vehicle 'bus'; allowed: a name under vehicles");
  d = Config();
  d.shift.input = "rotor";
  EXPECT_EQ(ErrorOf(d), "driveline.shift.input: unknown member 'rotor'; allowed: motor, wheel, "
                        "ground");
  d = Config();
  d.locked = {"C2"};
  d.clutches[0].fn = ForceSignal{};
  EXPECT_EQ(ErrorOf(d),
            "driveline.shift.oncoming: clutch 'C2' is locked; allowed: a clutch that may slip");
}

}  // namespace
}  // namespace wedgeshift
