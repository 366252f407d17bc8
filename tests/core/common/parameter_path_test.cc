#include "core/common/parameter_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace wedgeshift {
namespace {

struct Clutch {
  std::string name;
  double mu = 0.1;
  int plates = 4;
  template <class A>
  void Serialize(A* a) {
    a->Visit(Text{"name", &name, "clutch name"});
    a->Visit(Quantity{"mu", &mu, kUnit, 0.01, 0.5, "friction coefficient μ"});
    a->Visit(Count{"plates", &plates, 1, 12, "plates"});
  }
};

struct Wedge {
  double alpha = 10 * kDeg;
  template <class A>
  void Serialize(A* a) {
    a->Visit(Quantity{"alpha_deg", &alpha, kDeg, 1.0, 45.0, "wedge angle α, Table 1"});
  }
};

struct Config {
  Wedge actuator;
  std::vector<Clutch> clutches = {{"CB26", 0.12, 4}, {"C35R", 0.14, 6}};
  std::vector<double> K = {1.6, 2.1};
  std::vector<std::vector<double>> map = {{1, 2}, {3, 4}};
  double speed = 100 * kRpm;
  template <class A>
  void Serialize(A* a) {
    a->Visit(Nested<Wedge>{"actuator", &actuator});
    a->Visit(NestedList<Clutch>{"clutches", &clutches});
    a->Visit(Series{"K", &K, kUnit, 1.1, 5.0, "planetary ratios"});
    a->Visit(Grid{"map_Nm", &map, kUnit, 0.0, 500.0, "torque map"});
    a->Visit(Quantity{"speed_rpm", &speed, kRpm, 0.0, 8000.0, "input speed"});
  }
};

std::string ResolveError(Config* c, const std::string& path) {
  try {
    ResolveParameter(c, path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParameterPath, SetAndGetInKeyUnits) {
  Config c;
  const ParameterRef p = ResolveParameter(&c, "actuator.alpha_deg");
  EXPECT_EQ(p.value, &c.actuator.alpha);
  EXPECT_EQ(p.unit, "deg");
  p.SetInKeyUnits(9.5);
  EXPECT_DOUBLE_EQ(c.actuator.alpha, 9.5 * kDeg);
  EXPECT_EQ(p.GetInKeyUnits(), 9.5);  // exact, not just close
  const ParameterRef s = ResolveParameter(&c, "speed_rpm");
  s.SetInKeyUnits(3000.0);
  EXPECT_EQ(s.GetInKeyUnits(), 3000.0);
}

TEST(ParameterPath, RangeErrorNamesPathAndRange) {
  Config c;
  const ParameterRef p = ResolveParameter(&c, "actuator.alpha_deg");
  try {
    p.SetInKeyUnits(60.0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "actuator.alpha_deg: 60 is out of range [1, 45] deg (wedge angle α, Table 1)");
  }
  EXPECT_DOUBLE_EQ(c.actuator.alpha, 10 * kDeg);  // unchanged
  EXPECT_THROW(p.SetInKeyUnits(std::nan("")), InputError);
}

TEST(ParameterPath, ListElementsByIndexAndNameAndSeriesElements) {
  Config c;
  EXPECT_EQ(ResolveParameter(&c, "clutches[1].mu").value, &c.clutches[1].mu);
  EXPECT_EQ(ResolveParameter(&c, "clutches.1.mu").value, &c.clutches[1].mu);
  EXPECT_EQ(ResolveParameter(&c, "clutches.CB26.mu").value, &c.clutches[0].mu);
  EXPECT_EQ(ResolveParameter(&c, "K[1]").value, &c.K[1]);
  EXPECT_EQ(ResolveParameter(&c, "map_Nm[1][0]").value, &c.map[1][0]);
  ResolveParameter(&c, "K[0]").SetInKeyUnits(2.0);
  EXPECT_EQ(c.K[0], 2.0);
}

TEST(ParameterPath, UnknownPathsSuggest) {
  Config c;
  EXPECT_EQ(ResolveError(&c, "actuator.alpa_deg"),
            "unknown parameter 'actuator.alpa_deg' (did you mean actuator.alpha_deg?)");
  EXPECT_EQ(ResolveError(&c, "clutches.CB26.muu"),
            "unknown parameter 'clutches.CB26.muu' (did you mean clutches.CB26.mu?)");
  EXPECT_EQ(ResolveError(&c, "zzz"),
            "unknown parameter 'zzz'; parameters start with one of: actuator, clutches, K, "
            "map_Nm, speed_rpm");
  EXPECT_EQ(ResolveError(&c, "clutches[0].plates"),
            "parameter 'clutches[0].plates' is an integer count, not a real-valued parameter");
  EXPECT_EQ(ResolveError(&c, "K[2]"), "parameter 'K[2]' index 2 is out of range (K has 2 elements)");
  EXPECT_EQ(ResolveError(&c, "K"), "parameter 'K' is a list; address one element, e.g. K[0]");
  EXPECT_EQ(ResolveError(&c, "actuator"),
            "parameter 'actuator' is a group of parameters, not one parameter");
  EXPECT_NE(ResolveError(&c, "a[").find("invalid parameter path 'a['"), std::string::npos);
}

TEST(ParameterPath, ListParameters) {
  Config c;
  EXPECT_EQ(ListParameters(&c), (std::vector<std::string>{"actuator.alpha_deg", "clutches[0].mu",
                                                         "clutches[1].mu", "speed_rpm"}));
  const std::vector<std::string> all = ListParameters(&c, true);
  EXPECT_EQ(all.size(), 10u);
  EXPECT_EQ(all[3], "K[0]");
}

TEST(ParameterPathHelpers, SplitUnitsNumbers) {
  EXPECT_EQ(SplitParameterPath("a.b[2].c"), (std::vector<std::string>{"a", "b", "2", "c"}));
  EXPECT_EQ(SplitParameterPath("map[1][0]"), (std::vector<std::string>{"map", "1", "0"}));
  EXPECT_THROW(SplitParameterPath("a..b"), InputError);
  EXPECT_THROW(SplitParameterPath("a.b."), InputError);
  EXPECT_THROW(SplitParameterPath("a]"), InputError);
  EXPECT_THROW(SplitParameterPath(""), InputError);
  EXPECT_EQ(UnitOfKey("alpha_deg"), "deg");
  EXPECT_EQ(UnitOfKey("k_wp_N_per_m"), "N/m");
  EXPECT_EQ(UnitOfKey("c_wp_Ns_per_m"), "Ns/m");  // not "m": Ns is a unit token
  EXPECT_EQ(UnitOfKey("c_v_Nms_per_rad"), "Nms/rad");
  EXPECT_EQ(UnitOfKey("J_m_kgm2"), "kgm2");
  EXPECT_EQ(UnitOfKey("slip_rad_s"), "rad/s");
  EXPECT_EQ(UnitOfKey("throttle_pct"), "%");
  EXPECT_EQ(UnitOfKey("mu"), "");
  EXPECT_EQ(UnitOfKey("n_w"), "");
  EXPECT_EQ(RangeText(0, 100, "%"), "[0, 100]%");
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(60.0), "60");
  EXPECT_EQ(std::stod(FormatNumber(1.0 / 3.0)), 1.0 / 3.0);
  EXPECT_EQ(FormatRounded(0.1 + 0.2), "0.3");
  EXPECT_EQ(FormatRounded(0.025 * 4.0), "0.1");
  EXPECT_EQ(FormatRounded(1.0 / 3.0), "0.333333");
  EXPECT_EQ(FieldWhere("f.yaml", "k"), "f.yaml: k");
  EXPECT_EQ(FieldWhere("f.yaml: a[1]", "k"), "f.yaml: a[1].k");
  EXPECT_EQ(NearestName("alpa_deg", {"alpha_deg", "k_wp"}), "alpha_deg");
  EXPECT_EQ(NearestName("x", {"alpha_deg", "k_wp"}), "");
}

TEST(ParameterPathHelpers, ToKeyUnitsRoundTripsExactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  for (double f : {kDeg, kRpm, kPercent, kMm, kGramM2, kKmh, kBar, kMs}) {
    for (int i = 0; i < 2000; ++i) {
      const double x = u(rng);
      const double si = x * f;
      EXPECT_EQ(ToKeyUnits(si, f) * f, si) << x << " " << f;
    }
  }
}

}  // namespace
}  // namespace wedgeshift
