#include "core/powertrain/engine.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/autodiff.h"
#include "core/common/error.h"

namespace wedgeshift {
namespace {

struct KeyCollector {
  std::vector<std::string> keys;
  std::vector<double> to_si;
  void Visit(const Quantity& q) { keys.push_back(q.key); to_si.push_back(q.to_si); }
  void Visit(const Series& s) { keys.push_back(s.key); to_si.push_back(s.to_si); }
  void Visit(const Grid& g) { keys.push_back(g.key); to_si.push_back(g.to_si); }
};

// A 3-speed × 2-throttle map (SI): 1000/2000/3000 rpm, 0 / 100 %.
EngineParams SmallMap() {
  EngineParams p;
  p.speed = {1000 * kRpm, 2000 * kRpm, 3000 * kRpm};
  p.throttle = {0.0, 1.0};
  p.torque = {{-10.0, -20.0, -30.0}, {150.0, 200.0, 220.0}};
  return p;
}

std::string ErrorOf(const EngineParams& p) {
  try {
    p.Validate("engine.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Engine, SerializeKeysAndUnits) {
  EngineParams p;
  KeyCollector c;
  p.Serialize(&c);
  const std::vector<std::string> expected = {"J_e_kgm2", "speed_rpm", "throttle_pct",
                                             "torque_Nm"};
  EXPECT_EQ(c.keys, expected);
  EXPECT_DOUBLE_EQ(c.to_si[1], 3.14159265358979323846 / 30.0);
  EXPECT_DOUBLE_EQ(c.to_si[2], 0.01);
  EXPECT_DOUBLE_EQ(p.J_e, 0.137);  // Table 2
}

TEST(Engine, ValuesAtNodesAndMonotoneCubicBetween) {
  const EngineParams p = SmallMap();
  EXPECT_DOUBLE_EQ(EngineTorque(p, 2000 * kRpm, 1.0), 200.0);
  EXPECT_DOUBLE_EQ(EngineTorque(p, 3000 * kRpm, 0.0), -30.0);
  // Two throttle rows: linear in throttle (a pchip through two points is the chord).
  EXPECT_NEAR(EngineTorque(p, 2000 * kRpm, 0.25), 0.75 * -20.0 + 0.25 * 200.0, 1e-12);
  // The 0 % row is linear in speed (−10, −20, −30): the pchip keeps it linear.
  EXPECT_NEAR(EngineTorque(p, 2500 * kRpm, 0.0), -25.0, 1e-12);
  // The 100 % row (150, 200, 220), worked by hand (equal spacing h): knot slopes 65/h at
  // 1000 rpm (three-point end formula (3·50 − 20)/2), 2·50·20/70 /h at 2000 rpm (harmonic
  // mean); at 1500 rpm the cubic is the mean plus (65 − 200/7)/8 = 179.55 (bilinear: 175).
  const double full = 175.0 + (65.0 - 200.0 / 7.0) / 8.0;
  EXPECT_NEAR(EngineTorque(p, 1500 * kRpm, 1.0), full, 1e-10);
  EXPECT_NEAR(EngineTorque(p, 1500 * kRpm, 0.5), 0.5 * (-15.0 + full), 1e-10);
}

// The real map (data/engine/gasoline_2p4l.yaml's shape: increasing in throttle at every speed)
// stays increasing in throttle between the rows: no overshoot from the cubic.
TEST(Engine, MonotoneInThrottleWhereTheMapIs) {
  const EngineParams p = SmallMap();
  for (double rpm : {1000.0, 1300.0, 2000.0, 2700.0}) {
    double prev = EngineTorque(p, rpm * kRpm, 0.0);
    for (int k = 1; k <= 100; ++k) {
      const double t = EngineTorque(p, rpm * kRpm, k / 100.0);
      EXPECT_GE(t, prev) << rpm;
      prev = t;
    }
  }
}

TEST(Engine, ClampedBeyondTheMap) {
  const EngineParams p = SmallMap();
  EXPECT_DOUBLE_EQ(EngineTorque(p, 0.0, 1.0), 150.0);
  EXPECT_DOUBLE_EQ(EngineTorque(p, 9000 * kRpm, 1.0), 220.0);
  EXPECT_DOUBLE_EQ(EngineTorque(p, 2000 * kRpm, 1.3), 200.0);
  EXPECT_DOUBLE_EQ(EngineTorque(p, 2000 * kRpm, -0.2), -20.0);
  // Zero slope outside, finite values.
  const AD w(9000 * kRpm, 2, 0), a(1.3, 2, 1);
  const AD T = EngineTorque(p, w, a);
  EXPECT_DOUBLE_EQ(T.value(), 220.0);
  EXPECT_EQ(T.derivatives()(0), 0.0);
  EXPECT_EQ(T.derivatives()(1), 0.0);
}

TEST(Engine, AutoDiffMatchesCentralDifferences) {
  const EngineParams p = SmallMap();
  const double hw = 1e-4, ha = 1e-7;
  for (double rpm : {1200.0, 1850.0, 2600.0}) {
    for (double th : {0.1, 0.55, 0.9}) {
      const double w = rpm * kRpm;
      const AD x(w, 2, 0), a(th, 2, 1);
      const AD T = EngineTorque(p, x, a);
      const double d_w = (EngineTorque(p, w + hw, th) - EngineTorque(p, w - hw, th)) / (2 * hw);
      const double d_a = (EngineTorque(p, w, th + ha) - EngineTorque(p, w, th - ha)) / (2 * ha);
      EXPECT_NEAR(T.value(), EngineTorque(p, w, th), 1e-12);
      EXPECT_NEAR(T.derivatives()(0), d_w, 1e-6) << rpm << " " << th;
      EXPECT_NEAR(T.derivatives()(1), d_a, 1e-5) << rpm << " " << th;
    }
  }
}

TEST(Engine, ValidateAcceptsSmallMap) { EXPECT_EQ(ErrorOf(SmallMap()), ""); }

TEST(Engine, ValidateRejectsNonIncreasingSpeed) {
  EngineParams p = SmallMap();
  p.speed[2] = p.speed[1];
  EXPECT_EQ(ErrorOf(p), "engine.yaml: speed_rpm: axis must be strictly increasing (entry 2)");
}

TEST(Engine, ValidateRejectsShortThrottleAxis) {
  EngineParams p = SmallMap();
  p.throttle = {0.0};
  p.torque.resize(1);
  EXPECT_EQ(ErrorOf(p), "engine.yaml: throttle_pct: axis needs at least 2 points, got 1");
}

TEST(Engine, ValidateRejectsNonIncreasingThrottle) {
  EngineParams p = SmallMap();
  p.throttle = {1.0, 0.0};
  EXPECT_EQ(ErrorOf(p),
            "engine.yaml: throttle_pct: axis must be strictly increasing (entry 1)");
}

TEST(Engine, ValidateRejectsWrongRowCount) {
  EngineParams p = SmallMap();
  p.torque.pop_back();
  const std::string e = ErrorOf(p);
  EXPECT_NE(e.find("engine.yaml: torque_Nm"), std::string::npos) << e;
  EXPECT_NE(e.find("has 1 rows for 2 row-axis points"), std::string::npos) << e;
}

TEST(Engine, ValidateRejectsWrongRowLength) {
  EngineParams p = SmallMap();
  p.torque[1].push_back(1.0);
  const std::string e = ErrorOf(p);
  EXPECT_NE(e.find("engine.yaml: torque_Nm"), std::string::npos) << e;
  EXPECT_NE(e.find("row 1 has 4 values for 3 column-axis points"), std::string::npos) << e;
}

}  // namespace
}  // namespace wedgeshift
