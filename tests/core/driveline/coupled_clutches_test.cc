// MSL's Rotational.Examples.CoupledClutches on the driveline model (issue 25), against
//  (1) an independent reference written here: the same equations in the form of the chain
//      (stuck clutches merge neighbouring inertias into groups; a stuck clutch's torque from
//      the torque balance of the inertias on its one side), fixed-step RK4 at h = 1e-4 s,
//      every event located by bisection of a partial RK4 step, its own mode logic;
//  (2) the Modelica Association's own reference result of the example (Dymola 2020x, DASSL,
//      tolerance 1e-6; github:modelica/MAP-LIB_ReferenceResults, branch v4.0.0,
//      Modelica/Mechanics/Rotational/Examples/CoupledClutches/CoupledClutches.csv): its mode
//      changes and a few samples of its speeds, copied below.
// The parameters are those of data/scenarios/coupled_clutches.yaml (see its header for where
// each comes from); tests/io checks that the shipped file loads to this same driveline.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/driveline/driveline_model.h"
#include "core/sim/simulate.h"

namespace wedgeshift {
namespace {

constexpr double kPi = 3.14159265358979323846;

DrivelineConfig CoupledClutches() {
  DrivelineConfig d;
  for (int i = 1; i <= 4; ++i) d.members.push_back({"J" + std::to_string(i), 1.0, 0.0, 0.0});
  d.members[0].w0 = 10.0;
  for (int k = 1; k <= 3; ++k) {
    DrivelineClutch c;
    c.name = "clutch" + std::to_string(k);
    c.a = "J" + std::to_string(k + 1);  // slip = MSL's w_rel = flange_b.w − flange_a.w
    c.b = "J" + std::to_string(k);
    c.friction.law = "table";
    c.friction.table_w = {0.0};
    c.friction.table_mu = {0.5};
    c.friction.peak = 1.1;
    if (k == 1) {
      c.fn.kind = "sine";
      c.fn.amplitude = 20.0;
      c.fn.f = 0.2;
      c.fn.phase = kPi / 2;
    } else {
      c.fn.kind = "step";
      c.fn.height = 20.0;
      c.fn.start = k == 2 ? 0.4 : 0.9;
    }
    d.clutches.push_back(c);
  }
  DrivelineTorque tq;
  tq.member = "J1";
  tq.torque.kind = "sine";
  tq.torque.amplitude = 10.0;
  tq.torque.f = 5.0;
  d.torques.push_back(tq);
  return d;
}

// ---- The independent reference -------------------------------------------------------
// Chain J0 – c0 – J1 – c1 – J2 – c2 – J3 (0-based), w_rel_k = w_{k+1} − w_k, MSL's tau_k
// acting +tau on J_k and −tau on J_{k+1}. Modes as MSL: −1, 0 (stuck), +1, 2 (free).
struct Reference {
  static constexpr double kMu = 0.5, kPeak = 1.1, kFnMax = 20.0;
  std::array<double, 4> w{10.0, 0.0, 0.0, 0.0};
  std::array<int, 3> mode{-1, 2, 2};
  double t = 0.0;
  struct Event {
    double t;
    int clutch, mode;
  };
  std::vector<Event> events;

  static double Fn(int k, double t) {
    if (k == 0) return kFnMax * std::sin(2 * kPi * 0.2 * t + kPi / 2);
    return t < (k == 1 ? 0.4 : 0.9) ? 0.0 : kFnMax;
  }
  static double Torque(double t) { return 10.0 * std::sin(2 * kPi * 5.0 * t); }

  // Accelerations and the stuck clutches' torques in the modes `m`.
  static void Dynamics(const std::array<int, 3>& m, double t, const std::array<double, 4>& w,
                       std::array<double, 4>* a, std::array<double, 3>* tau) {
    std::array<double, 4> F{Torque(t), 0.0, 0.0, 0.0};
    for (int k = 0; k < 3; ++k) {
      if (m[k] != 1 && m[k] != -1) continue;
      const double tk = m[k] * kMu * Fn(k, t);
      F[k] += tk;
      F[k + 1] -= tk;
    }
    (void)w;
    int i = 0;
    while (i < 4) {  // groups of inertias joined by stuck clutches
      int j = i;
      while (j < 3 && m[j] == 0) ++j;
      double Fs = 0.0;
      for (int q = i; q <= j; ++q) Fs += F[q];
      const double ag = Fs / (j - i + 1);  // every J = 1
      double left = 0.0;
      for (int q = i; q <= j; ++q) {
        (*a)[q] = ag;
        left += ag - F[q];
        if (q < j) (*tau)[q] = left;  // balance of the group's part up to J_q
      }
      i = j + 1;
    }
    for (int k = 0; k < 3; ++k)
      if (m[k] != 0) (*tau)[k] = 0.0;
  }

  void Rk4(double t0, const std::array<double, 4>& w0, double h, std::array<double, 4>* out) const {
    std::array<double, 4> k1, k2, k3, k4, z;
    std::array<double, 3> tau;
    Dynamics(mode, t0, w0, &k1, &tau);
    for (int i = 0; i < 4; ++i) z[i] = w0[i] + 0.5 * h * k1[i];
    Dynamics(mode, t0 + 0.5 * h, z, &k2, &tau);
    for (int i = 0; i < 4; ++i) z[i] = w0[i] + 0.5 * h * k2[i];
    Dynamics(mode, t0 + 0.5 * h, z, &k3, &tau);
    for (int i = 0; i < 4; ++i) z[i] = w0[i] + h * k3[i];
    Dynamics(mode, t0 + h, z, &k4, &tau);
    for (int i = 0; i < 4; ++i) (*out)[i] = w0[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }

  // Event functions: slip of slipping clutches, capacity margins of stuck ones, F_n.
  std::array<double, 12> Guards(double tt, const std::array<double, 4>& ww) const {
    std::array<double, 4> a;
    std::array<double, 3> tau;
    Dynamics(mode, tt, ww, &a, &tau);
    std::array<double, 12> g;
    for (int k = 0; k < 3; ++k) {
      const double cap = kPeak * kMu * Fn(k, tt);
      g[4 * k] = (mode[k] == 1 || mode[k] == -1) ? ww[k + 1] - ww[k] : 1.0;
      g[4 * k + 1] = mode[k] == 0 ? cap - tau[k] : 1.0;
      g[4 * k + 2] = mode[k] == 0 ? cap + tau[k] : 1.0;
      g[4 * k + 3] = k == 0 ? Fn(0, tt) : 1.0;  // the steps are step boundaries below
    }
    return g;
  }

  // Mode logic at an event at time te (inputs just after it).
  void Switch(double te, const std::array<bool, 3>& crossed, const std::array<bool, 3>& broke) {
    const double tp = te + 1e-9;
    const std::array<int, 3> old = mode;
    std::array<bool, 3> cand{false, false, false};
    for (int k = 0; k < 3; ++k) {
      if (!(Fn(k, tp) > 0.0)) {
        mode[k] = 2;
        continue;
      }
      const double s = w[k + 1] - w[k];
      if (old[k] == 2) {
        if (std::abs(s) > 1e-12) mode[k] = s > 0 ? 1 : -1; else cand[k] = true;
      } else if (old[k] == 0 || crossed[k]) {
        cand[k] = true;
      }
    }
    // Merge the speeds of every candidate group (momentum kept, all J = 1).
    int i = 0;
    while (i < 4) {
      int j = i;
      while (j < 3 && cand[j]) ++j;
      double mean = 0.0;
      for (int q = i; q <= j; ++q) mean += w[q];
      mean /= (j - i + 1);
      for (int q = i; q <= j; ++q) w[q] = mean;
      i = j + 1;
    }
    for (int k = 0; k < 3; ++k)
      if (cand[k]) mode[k] = 0;
    std::array<bool, 3> force = broke;
    while (true) {
      std::array<double, 4> a;
      std::array<double, 3> tau;
      Dynamics(mode, tp, w, &a, &tau);
      int worst = -1;
      double worst_ratio = 1.0 + 1e-9;
      for (int k = 0; k < 3; ++k) {
        if (mode[k] != 0) continue;
        const double r = force[k] ? 1e300 : std::abs(tau[k]) / (kPeak * kMu * Fn(k, tp));
        if (r > worst_ratio) {
          worst_ratio = r;
          worst = k;
        }
      }
      if (worst < 0) break;
      mode[worst] = tau[worst] > 0 ? 1 : -1;
      force[worst] = false;
    }
    for (int k = 0; k < 3; ++k)
      if (mode[k] != old[k]) events.push_back({te, k, mode[k]});
  }

  // Advance to t_target, locating every event on the way.
  void AdvanceTo(double t_target) {
    const double h_max = 1e-4;
    while (t < t_target - 1e-14) {
      double h = std::min(h_max, t_target - t);
      // The steps of clutch2/3's F_n are step boundaries.
      for (double ts : {0.4, 0.9})
        if (t < ts - 1e-14 && t + h > ts) h = ts - t;
      std::array<double, 4> w1;
      Rk4(t, w, h, &w1);
      const std::array<double, 12> g0 = Guards(t, w), g1 = Guards(t + h, w1);
      bool any = false;
      for (int i = 0; i < 12; ++i) any = any || (g0[i] != 0.0 && g0[i] * g1[i] < 0.0);
      if (!any) {
        t += h;
        w = w1;
        for (double ts : {0.4, 0.9})
          if (std::abs(t - ts) < 1e-12) {
            t = ts;
            Switch(t, {false, false, false}, {false, false, false});
          }
        continue;
      }
      // Bisection on the partial step length for the first sign change.
      double lo = 0.0, hi = h;
      for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
        const double mid = 0.5 * (lo + hi);
        std::array<double, 4> wm;
        Rk4(t, w, mid, &wm);
        const std::array<double, 12> gm = Guards(t + mid, wm);
        bool change = false;
        for (int i = 0; i < 12; ++i) change = change || (g0[i] != 0.0 && g0[i] * gm[i] < 0.0);
        (change ? hi : lo) = mid;
      }
      std::array<double, 4> we;
      Rk4(t, w, hi, &we);
      const std::array<double, 12> ge = Guards(t + hi, we);
      std::array<bool, 3> crossed{}, broke{};
      for (int k = 0; k < 3; ++k) {
        crossed[k] = g0[4 * k] * ge[4 * k] <= 0.0 && g0[4 * k] != 0.0;
        broke[k] = (g0[4 * k + 1] * ge[4 * k + 1] <= 0.0 && g0[4 * k + 1] != 0.0) ||
                   (g0[4 * k + 2] * ge[4 * k + 2] <= 0.0 && g0[4 * k + 2] != 0.0);
      }
      t += hi;
      w = we;
      Switch(t, crossed, broke);
    }
  }
};

// MAP-LIB reference (Dymola, see the header): the mode changes and speeds there.
struct MslModeChange {
  double t;
  int clutch, mode;  // clutch 0-based; mode after the change
};
const MslModeChange kMslModes[] = {
    {0.4, 1, -1},
    {0.70962146383288127, 1, 0},
    {0.79165828432025009, 0, 0},
    {0.83110850627033506, 0, -1},
    {0.9, 2, -1},
    {0.90684913754438234, 0, 0},
    {1.0002958601138683, 0, -1},
    {1.1439696304337055, 2, 0},
    {1.25, 0, 2},
};

int NewMode(const std::string& what) {
  if (what == "lock") return 0;
  if (what == "free") return 2;
  if (what.size() >= 7 && what.compare(what.size() - 7, 7, "forward") == 0) return 1;
  if (what.size() >= 8 && what.compare(what.size() - 8, 8, "backward") == 0) return -1;
  return 99;
}

Scenario CoupledClutchesScenario() {
  Scenario sc;
  sc.name = "coupled_clutches";
  sc.kind = "driveline";
  sc.t_end = 1.5;
  sc.sample_rate = 1000.0;
  sc.solver.rtol = 1e-8;
  sc.solver.atol = 1e-10;
  sc.driveline = CoupledClutches();
  return sc;
}

TEST(CoupledClutches, SpeedsAndModesMatchTheIndependentReference) {
  const SimulateOutcome out = Simulate(CoupledClutchesScenario());
  ASSERT_TRUE(out.ok()) << out.error;
  const Trajectory& tr = out.result.trajectory;
  const int c_t = tr.Column("time_s");
  Reference ref;
  double max_err = 0.0;
  int mismatched_modes = 0;
  for (const std::vector<double>& row : tr.rows) {
    const double t = row[c_t];
    if (t < ref.t - 1e-12) continue;  // an extra row at an event time
    ref.AdvanceTo(t);
    for (int i = 0; i < 4; ++i)
      max_err = std::max(max_err,
                         std::abs(row[tr.Column("J" + std::to_string(i + 1) + "_w_rad_s")] - ref.w[i]));
    for (int k = 0; k < 3; ++k) {
      // Modes are compared away from the switches (a sample within 1 µs of one may differ).
      bool near = false;
      for (const auto& e : ref.events) near = near || std::abs(e.t - t) < 1e-6;
      if (!near && row[tr.Column("clutch" + std::to_string(k + 1) + "_mode")] != ref.mode[k])
        ++mismatched_modes;
    }
  }
  EXPECT_LT(max_err, 5e-6) << "max |ω − ω_ref| over 0–1.5 s";
  EXPECT_EQ(mismatched_modes, 0);

  // Every mode change, in order, at the reference's time.
  const std::vector<ModelEvent>& ev = out.result.events;
  ASSERT_EQ(ev.size(), ref.events.size());
  for (std::size_t i = 0; i < ev.size(); ++i) {
    EXPECT_EQ(ev[i].actuator, "clutch" + std::to_string(ref.events[i].clutch + 1)) << i;
    EXPECT_EQ(NewMode(ev[i].what), ref.events[i].mode) << i << ": " << ev[i].what;
    EXPECT_NEAR(ev[i].time_s, ref.events[i].t, 5e-7) << i << ": " << ev[i].what;
  }
  // Both directions of slip, locks and break-aways all occur (the example's point).
  int locks = 0, breaks = 0, frees = 0;
  for (const ModelEvent& e : ev) {
    locks += e.what == "lock";
    breaks += e.what.rfind("break-away", 0) == 0;
    frees += e.what == "free";
  }
  EXPECT_GE(locks, 3);
  EXPECT_GE(breaks, 2);
  EXPECT_EQ(frees, 1);
}

TEST(CoupledClutches, ModeChangesAndSpeedsMatchModelicaReferenceResult) {
  const SimulateOutcome out = Simulate(CoupledClutchesScenario());
  ASSERT_TRUE(out.ok()) << out.error;
  const std::vector<ModelEvent>& ev = out.result.events;
  ASSERT_EQ(ev.size(), std::size(kMslModes));
  for (std::size_t i = 0; i < ev.size(); ++i) {
    EXPECT_EQ(ev[i].actuator, "clutch" + std::to_string(kMslModes[i].clutch + 1)) << i;
    EXPECT_EQ(NewMode(ev[i].what), kMslModes[i].mode) << i;
    // Dymola's DASSL at tolerance 1e-6: its events lie within 4e-6 s of ours here.
    EXPECT_NEAR(ev[i].time_s, kMslModes[i].t, 2e-5) << i << ": " << ev[i].what;
  }
  // J1.w, then w2..w4 from the reference's w_rel columns (time, w1, w2, w3, w4).
  const double kMslSpeeds[][5] = {
      {0.25, 7.859235857, 2.459079107, -4.440892099e-16, 1.607577751e-16},
      {0.5, 5.959117237, 3.67744627, 1, 4.440892099e-16},
      {0.75, 3.880317198, 3.21897625, 3.21897625, 0},
      {1.0, 3.000030672, 3.000030672, 3.000030672, 1},
      {1.2, 2.626112899, 2.457973335, 2.457973335, 2.457973335},
      {1.5, 3.247034565, 2.463207601, 2.463207601, 2.463207601},
  };
  const Trajectory& tr = out.result.trajectory;
  for (const auto& s : kMslSpeeds) {
    const auto row = std::find_if(tr.rows.begin(), tr.rows.end(),
                                  [&](const std::vector<double>& r) { return std::abs(r[0] - s[0]) < 1e-9; });
    ASSERT_NE(row, tr.rows.end()) << s[0];
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR((*row)[tr.Column("J" + std::to_string(i + 1) + "_w_rad_s")], s[i + 1], 1e-4)
          << "t = " << s[0] << ", J" << i + 1;
  }
}

}  // namespace
}  // namespace wedgeshift
