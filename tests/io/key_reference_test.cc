#include "io/key_reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <regex>
#include <string>
#include <vector>

#include "core/sim/scenario.h"
#include "io/scenario_file.h"

namespace wedgeshift {
namespace {

// ---- Test structs: one of each descriptor kind, a list, and a value branch -----------------

struct Plate {
  std::string name = "p";
  double mu = 0.12;
  template <class A>
  void Serialize(A* a) {
    a->Visit(Text{"name", &name, "plate name"});
    a->Visit(Quantity{"mu", &mu, kUnit, 0.0, 1.0, "friction | coefficient", false});
  }
};

struct Rig {
  std::string kind = "bench";
  double alpha = 10 * kDeg;
  double speed = 50 * kRpm;  // 50 rpm in SI: does not map back onto exactly 50
  double factor = std::numeric_limits<double>::quiet_NaN();  // unset: falls back to another
  int n_plates = 8;
  bool check = true;
  std::string label = "rig";
  std::vector<double> K = {1.5, 2.0};
  std::vector<std::vector<double>> map = {{1.0, 2.0}, {3.0, 4.0}};
  std::vector<std::string> locked = {"CB26"};
  Profile current = Profile::Constant(2.0);
  Plate plate;
  std::vector<Plate> plates;
  Plate only_dyno;
  template <class A>
  void Serialize(A* a) {
    a->Visit(Choice{"kind", &kind, {"bench", "dyno"}, "which rig"});
    a->Visit(Quantity{"alpha_deg", &alpha, kDeg, 0.5, 45.0, "wedge angle α"});
    a->Visit(Quantity{"speed_rpm", &speed, kRpm, -100.0, 100.0, "plate speed", false});
    a->Visit(Quantity{"factor", &factor, kUnit, 0.1, 5.0, "factor", false});
    a->Visit(Count{"n_plates", &n_plates, 1, 20, "plates", false});
    a->Visit(Flag{"check", &check, "check self-locking"});
    a->Visit(Text{"label", &label, "label", false});
    a->Visit(Series{"K", &K, kUnit, 1.0, 5.0, "ratios", false, 2});
    a->Visit(Grid{"map_Nm", &map, kUnit, -500.0, 500.0, "torque map", false});
    a->Visit(TextList{"locked", &locked, "locked clutches", false});
    a->Visit(ProfileField{"current", &current, "current_A", 1.0, -10.0, 10.0, "I_cmd(t)", false});
    a->Visit(Nested<Plate>{"plate", &plate, "the plate"});
    a->Visit(NestedList<Plate>{"plates", &plates, "more plates", false});
    if (kind == "dyno" || ListsAllKeys<A>::value)
      a->Visit(Nested<Plate>{"dyno_plate", &only_dyno, "only on the dyno", false});
  }
};

const KeyRow& Row(const std::vector<KeyRow>& rows, const std::string& key) {
  for (const KeyRow& r : rows)
    if (r.key == key) return r;
  ADD_FAILURE() << "no row " << key;
  static const KeyRow none;
  return none;
}

TEST(KeyReference, EveryDescriptorKindGivesItsTypeRangeDefaultAndDoc) {
  const std::vector<KeyRow> rows = ListKeys<Rig>();
  const KeyRow& alpha = Row(rows, "alpha_deg");
  EXPECT_EQ(alpha.type, "number");
  EXPECT_EQ(alpha.range, "[0.5, 45]");  // in the key's unit: its suffix
  EXPECT_TRUE(alpha.required);
  EXPECT_EQ(alpha.default_value, "");  // required: no default shown
  EXPECT_EQ(alpha.doc, "wedge angle α");
  // Optional quantities show their default in key units, not SI.
  EXPECT_EQ(Row(rows, "speed_rpm").default_value, "50");
  EXPECT_EQ(Row(rows, "speed_rpm").range, "[-100, 100]");
  EXPECT_FALSE(Row(rows, "speed_rpm").required);
  EXPECT_EQ(Row(rows, "factor").default_value, "none");
  EXPECT_EQ(Row(rows, "n_plates").type, "integer");
  EXPECT_EQ(Row(rows, "n_plates").range, "[1, 20]");
  EXPECT_EQ(Row(rows, "n_plates").default_value, "8");
  EXPECT_EQ(Row(rows, "check").type, "true or false");
  EXPECT_EQ(Row(rows, "label").default_value, "`rig`");
  EXPECT_EQ(Row(rows, "kind").type, "one of `bench`, `dyno`");
  EXPECT_EQ(Row(rows, "K").default_value, "[1.5, 2]");
  EXPECT_EQ(Row(rows, "K").range, "[1, 5], at least 2 values");
  EXPECT_EQ(Row(rows, "map_Nm").default_value, "[[1, 2], [3, 4]]");
  EXPECT_EQ(Row(rows, "map_Nm").range, "[-500, 500]");
  EXPECT_EQ(Row(rows, "locked").default_value, "[CB26]");
  const KeyRow& current = Row(rows, "current");
  EXPECT_NE(current.type.find("current_A: [...]"), std::string::npos) << current.type;
  EXPECT_EQ(current.range, "[-10, 10] current_A");  // the key has no suffix
  EXPECT_EQ(current.default_value, "2");
}

TEST(KeyReference, NestedSectionsAndListElementsAreWalkedWithTheirPaths) {
  const std::vector<KeyRow> rows = ListKeys<Rig>();
  EXPECT_NE(Row(rows, "plate").type.find("section"), std::string::npos);
  EXPECT_TRUE(Row(rows, "plate.name").required);
  EXPECT_EQ(Row(rows, "plate.mu").default_value, "0.12");
  EXPECT_EQ(Row(rows, "plates").default_value, "[]");
  EXPECT_EQ(Row(rows, "plates[].mu").doc, "friction | coefficient");
  // A branch on a value is listed whatever the default (the lister lists all keys).
  EXPECT_EQ(Row(rows, "dyno_plate.mu").default_value, "0.12");
}

TEST(KeyReference, MarkdownTableHasOneRowPerKeyWithPipesEscaped) {
  const std::vector<KeyRow> rows = ListKeys<Rig>();
  const std::string md = KeyTableMarkdown(rows);
  EXPECT_EQ(md.rfind("| key | type | range | default | required | description |\n", 0), 0u);
  EXPECT_EQ(static_cast<std::size_t>(std::count(md.begin(), md.end(), '\n')), rows.size() + 2);
  EXPECT_NE(md.find("| `plates[].mu` | number | [0, 1] | 0.12 | no | friction \\| coefficient |"),
            std::string::npos)
      << md;
}

// The reference is complete: every parameter path of the shipped scenarios (every Quantity,
// Series element and Grid cell the strict reader fills), with list indices as `[]`, has a row.
TEST(KeyReference, ScenarioReferenceCoversEveryParameterOfTheShippedScenarios) {
  std::vector<std::string> keys;
  for (const KeyRow& r : ListKeys<Scenario>()) keys.push_back(r.key);
  const std::regex index(R"(\[[0-9]+\])");
  for (const char* file : {"a_upshift_1_2_slope_a.yaml", "c_upshift_1_2_hydraulic.yaml",
                           "f_bench_slope_a.yaml", "coupled_clutches.yaml"}) {
    Scenario sc;
    LoadScenarioFile(std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/" + file, &sc);
    for (const std::string& path : ListParameters(&sc, false)) {
      const std::string key = std::regex_replace(path, index, "[]");
      EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << file << ": " << key;
    }
  }
}

}  // namespace
}  // namespace wedgeshift
