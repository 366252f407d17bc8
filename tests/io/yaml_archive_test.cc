#include "io/yaml_archive.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

namespace wedgeshift {
namespace {

const std::string kData = std::string(WEDGESHIFT_SOURCE_DIR) + "/tests/data/io/";

// ---- Test structs: one of each descriptor kind --------------------------------------------

struct Motor {
  std::string name = "m";
  double R = 1.0;
  double L = 1e-4;
  template <class A>
  void Serialize(A* a) {
    a->Visit(Text{"name", &name, "motor name"});
    a->Visit(Quantity{"R_Ohm", &R, kUnit, 0.01, 100.0, "winding resistance R (Table 1)"});
    a->Visit(Quantity{"L_mH", &L, 1e-3, 0.001, 100.0, "inductance L (Table 1)", false});
  }
  bool operator==(const Motor& o) const { return name == o.name && R == o.R && L == o.L; }
};

struct Actuator {
  double alpha = 10 * kDeg;
  double k_wp = 1e6;
  int n_plates = 4;
  bool check_self_locking = true;
  std::string mode = "position";
  std::vector<double> K = {1.5};
  std::vector<std::vector<double>> map = {{1.0}};
  std::vector<std::string> locked;
  Motor motor;
  template <class A>
  void Serialize(A* a) {
    a->Visit(Quantity{"alpha_deg", &alpha, kDeg, 1.0, 45.0, "wedge angle α, Table 1"});
    a->Visit(Quantity{"k_wp_N_per_m", &k_wp, kUnit, 1e3, 1e9, "wedge-plate stiffness (eq. 7)"});
    a->Visit(Count{"n_plates", &n_plates, 1, 12, "friction plates"});
    a->Visit(Flag{"check_self_locking", &check_self_locking, "self-locking margin check"});
    a->Visit(Choice{"mode", &mode, {"position", "current"}, "control mode"});
    a->Visit(Series{"K", &K, kUnit, 1.1, 5.0, "planetary ratios"});
    a->Visit(Grid{"map_Nm", &map, kUnit, 0.0, 500.0, "torque map"});
    a->Visit(TextList{"locked", &locked, "locked clutches"});
    a->Visit(Nested<Motor>{"motor", &motor, "motor"});
  }
  // Cross-field check: current control drives at most 8 plates.
  void Validate(const std::string& where) const {
    if (mode == "current" && n_plates > 8)
      throw InputError(FieldWhere(where, "n_plates") + ": " + std::to_string(n_plates) +
                       " plates in current mode; at most 8");
  }
  bool operator==(const Actuator& o) const {
    return alpha == o.alpha && k_wp == o.k_wp && n_plates == o.n_plates &&
           check_self_locking == o.check_self_locking && mode == o.mode && K == o.K &&
           map == o.map && locked == o.locked && motor == o.motor;
  }
};

struct Gear {
  std::string name;
  std::vector<std::string> locked;
  double ratio = 1.0;
  template <class A>
  void Serialize(A* a) {
    a->Visit(Text{"name", &name, "gear name"});
    a->Visit(TextList{"locked", &locked, "clutches locked in this gear"});
    a->Visit(Quantity{"ratio", &ratio, kUnit, 0.1, 10.0, "gear ratio"});
  }
  bool operator==(const Gear& o) const {
    return name == o.name && locked == o.locked && ratio == o.ratio;
  }
};

struct Scenario {
  Actuator actuator;
  std::vector<Gear> gears;
  Profile current;
  Profile throttle = Profile::Constant(0.0);
  double t_end = 1.0;
  Motor spare;
  template <class A>
  void Serialize(A* a) {
    a->Visit(Nested<Actuator>{"actuator", &actuator, "the actuator"});
    a->Visit(NestedList<Gear>{"gears", &gears, "gears"});
    a->Visit(ProfileField{"current", &current, "current_A", kUnit, -20.0, 20.0,
                          "motor current command"});
    a->Visit(ProfileField{"throttle", &throttle, "throttle_pct", kPercent, 0.0, 100.0,
                          "throttle pedal", false});
    a->Visit(Quantity{"t_end_s", &t_end, kUnit, 0.01, 100.0, "end time"});
    a->Visit(Nested<Motor>{"spare", &spare, "spare motor", false});
  }
  bool operator==(const Scenario& o) const {
    return actuator == o.actuator && gears == o.gears && current.time == o.current.time &&
           current.value == o.current.value && throttle.time == o.throttle.time &&
           throttle.value == o.throttle.value && t_end == o.t_end && spare == o.spare;
  }
};

// A complete inline scenario; tests replace one line to provoke one error.
const char* kInline = R"(actuator:
  alpha_deg: 12.5
  k_wp_N_per_m: 1.0e6
  n_plates: 6
  mode: current
  K: [1.6, 2.1]
  map_Nm: [[0, 1], [2, 3]]
  locked: [CB26]
  motor: {name: M1, R_Ohm: 0.5}
gears:
  - {name: G1, locked: [C1234, CB1R], ratio: 3.5}
  - {name: G2, locked: [C1234, CB26], ratio: 2.2}
  - {name: G3, locked: [C1234, C35R], ratio: 1.5}
current: {time_s: [0, 0.1, 0.3], current_A: [0, 4, 4]}
t_end_s: 0.5
)";

// kInline with the first line containing `from` replaced by `to`.
std::string Edit(const std::string& from, const std::string& to) {
  std::string s = kInline;
  const std::size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

// Loads `text` as "<fixtures>/bench.yaml" and returns the InputError message ("" if none).
std::string LoadError(const std::string& text, const Overrides& o = {}) {
  Scenario s;
  try {
    LoadYamlString(text, kData + "bench.yaml", &s, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string FileError(const std::string& file, const Overrides& o = {}) {
  Scenario s;
  try {
    LoadYamlFile(file, &s, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_HAS(msg, part) EXPECT_NE(std::string(msg).find(part), std::string::npos) << (msg)

// ---- Reading --------------------------------------------------------------------------------

TEST(YamlReader, LoadsInlineScenarioInSi) {
  Scenario s;
  LoadYamlString(kInline, "bench.yaml", &s);
  EXPECT_DOUBLE_EQ(s.actuator.alpha, 12.5 * kDeg);
  EXPECT_EQ(s.actuator.n_plates, 6);
  EXPECT_TRUE(s.actuator.check_self_locking);  // optional flag keeps its default
  EXPECT_EQ(s.actuator.mode, "current");
  EXPECT_EQ(s.actuator.K, (std::vector<double>{1.6, 2.1}));
  EXPECT_EQ(s.actuator.map[1][0], 2.0);
  EXPECT_EQ(s.actuator.motor.name, "M1");
  EXPECT_DOUBLE_EQ(s.actuator.motor.L, 1e-4);  // optional, default
  ASSERT_EQ(s.gears.size(), 3u);
  EXPECT_EQ(s.gears[2].name, "G3");
  EXPECT_EQ(s.gears[0].locked, (std::vector<std::string>{"C1234", "CB1R"}));
  EXPECT_EQ(s.current.time, (std::vector<double>{0, 0.1, 0.3}));
  EXPECT_DOUBLE_EQ(s.current(0.05), 2.0);
  EXPECT_EQ(s.throttle.time.size(), 1u);  // optional profile absent: default constant
}

TEST(YamlReader, LoadsComponentFilesRelativeToTheFileThatNamesThem) {
  Scenario s;
  LoadYamlFile(kData + "scenario.yaml", &s);
  EXPECT_DOUBLE_EQ(s.actuator.alpha, 9 * kDeg);
  EXPECT_FALSE(s.actuator.check_self_locking);
  EXPECT_EQ(s.actuator.motor.name, "EC45");  // components/motor.yaml, named by actuator.yaml
  EXPECT_DOUBLE_EQ(s.actuator.motor.L, 0.12e-3);
  EXPECT_EQ(s.actuator.map.size(), 2u);
  ASSERT_EQ(s.current.time.size(), 3u);  // CSV with comment and blank lines
  EXPECT_EQ(s.current.value[2], 4.0);
  EXPECT_DOUBLE_EQ(s.throttle(0.5), 0.5);  // % -> fraction
}

TEST(YamlReader, ProfileForms) {
  Scenario s;
  LoadYamlString(Edit("current: {time_s: [0, 0.1, 0.3], current_A: [0, 4, 4]}", "current: 2.5"),
                 "bench.yaml", &s);
  EXPECT_EQ(s.current.time, (std::vector<double>{0.0}));
  EXPECT_EQ(s.current(7.0), 2.5);
  LoadYamlString(Edit("current: {time_s: [0, 0.1, 0.3], current_A: [0, 4, 4]}",
                      "current: {csv: profiles/current.csv, value_column: I2_A}"),
                 kData + "bench.yaml", &s);
  EXPECT_EQ(s.current.value, (std::vector<double>{1, 1, 1}));
  LoadYamlString(Edit("current: {time_s: [0, 0.1, 0.3], current_A: [0, 4, 4]}",
                      "current: {time_s: [0.2], current_A: [-3]}"),
                 "bench.yaml", &s);
  EXPECT_EQ(s.current(0.0), -3.0);
}

TEST(YamlReader, ValidateIsCalledWithFileAndKeyPath) {
  EXPECT_EQ(LoadError(Edit("n_plates: 6", "n_plates: 10")),
            kData + "bench.yaml: actuator.n_plates: 10 plates in current mode; at most 8");
  // In a component file the message names that file, with the path inside it.
  const std::string m =
      LoadError(Edit("actuator:\n  alpha_deg: 12.5\n  k_wp_N_per_m: 1.0e6\n  n_plates: 6\n"
                     "  mode: current\n  K: [1.6, 2.1]\n  map_Nm: [[0, 1], [2, 3]]\n"
                     "  locked: [CB26]\n  motor: {name: M1, R_Ohm: 0.5}\n",
                     "actuator: components/current_mode_actuator.yaml\n"));
  // ... and the key that named the file (one file may serve several keys).
  EXPECT_EQ(m, kData + "components/current_mode_actuator.yaml (for actuator): n_plates: 10 "
                       "plates in current mode; at most 8");
}

// ---- Every error a user can meet ------------------------------------------------------------

TEST(YamlReaderErrors, OutOfRangeNamesFileKeyRangeAndUnit) {
  EXPECT_EQ(LoadError(Edit("alpha_deg: 12.5", "alpha_deg: 60")),
            kData + "bench.yaml: actuator.alpha_deg: 60 is out of range [1, 45] deg "
                    "(wedge angle α, Table 1)");
  EXPECT_HAS(LoadError(Edit("k_wp_N_per_m: 1.0e6", "k_wp_N_per_m: 1")),
             "actuator.k_wp_N_per_m: 1 is out of range [1000, 1000000000] N/m");
}

TEST(YamlReaderErrors, UnknownKeySuggestsAndListsAllowedKeys) {
  const std::string m = LoadError(Edit("alpha_deg: 12.5", "alpha_dg: 12.5"));
  EXPECT_HAS(m, kData + "bench.yaml: actuator.alpha_dg: unknown key (did you mean alpha_deg?)");
  EXPECT_HAS(m, "allowed keys: alpha_deg, k_wp_N_per_m, n_plates, check_self_locking, mode, K, "
                "map_Nm, locked, motor");
  // Top level, no close match: still lists the keys.
  const std::string top = LoadError(std::string(kInline) + "colour: red\n");
  EXPECT_HAS(top, "bench.yaml: colour: unknown key; allowed keys: actuator, gears,");
}

TEST(YamlReaderErrors, MissingRequiredKey) {
  const std::string m = LoadError(Edit("  n_plates: 6\n", ""));
  EXPECT_HAS(m, "bench.yaml: actuator.n_plates: missing required key; expected an integer in "
                "[1, 12] (friction plates)");
  EXPECT_HAS(LoadError(Edit("t_end_s: 0.5\n", "")), "bench.yaml: t_end_s: missing required key");
}

TEST(YamlReaderErrors, WrongTypes) {
  EXPECT_HAS(LoadError(Edit("alpha_deg: 12.5", "alpha_deg: \"12.5\"")),
             "bench.yaml: actuator.alpha_deg: expected a number in [1, 45] deg, got the text "
             "'12.5'");
  EXPECT_HAS(LoadError(Edit("alpha_deg: 12.5", "alpha_deg: [12.5]")),
             "actuator.alpha_deg: expected a number in [1, 45] deg, got a list");
  EXPECT_HAS(LoadError(Edit("K: [1.6, 2.1]", "K: {a: 1}")),
             "actuator.K: expected a list of at least 1 numbers in [1.1, 5], got a map");
  EXPECT_HAS(LoadError(Edit("n_plates: 6", "n_plates: 6.5")),
             "actuator.n_plates: expected an integer in [1, 12], got the number 6.5");
  EXPECT_HAS(LoadError(Edit("mode: current\n", "mode: current\n  check_self_locking: maybe\n")),
             "actuator.check_self_locking: expected true or false, got the text 'maybe'");
  EXPECT_HAS(LoadError(Edit("locked: [CB26]", "locked: CB26")),
             "actuator.locked: expected a list of words, got the text 'CB26'");
  EXPECT_HAS(LoadError(Edit("locked: [CB26]", "locked: [[CB26]]")),
             "actuator.locked[0]: expected a word, got a list");
  EXPECT_HAS(LoadError(Edit("motor: {name: M1, R_Ohm: 0.5}", "motor: [1]")),
             "actuator.motor: expected a map of keys (name, R_Ohm, L_mH) or the name of a YAML "
             "file holding them, got a list");
  EXPECT_HAS(LoadError(Edit("  - {name: G1, locked: [C1234, CB1R], ratio: 3.5}", "  - 7")),
             "gears[0]: expected a map of keys (name, locked, ratio)");
  EXPECT_HAS(LoadError("- 1\n- 2\n"), "bench.yaml: expected a map of keys (actuator, gears,");
}

TEST(YamlReaderErrors, ListElementsInPaths) {
  EXPECT_HAS(LoadError(Edit("ratio: 2.2", "ratio: 20")),
             "bench.yaml: gears[1].ratio: 20 is out of range [0.1, 10] (gear ratio)");
  EXPECT_HAS(LoadError(Edit("K: [1.6, 2.1]", "K: [1.6, 9]")),
             "actuator.K[1]: 9 is out of range [1.1, 5] (planetary ratios)");
  EXPECT_HAS(LoadError(Edit("map_Nm: [[0, 1], [2, 3]]", "map_Nm: [[0, 1], [2, 3, 4]]")),
             "actuator.map_Nm[1]: has 3 values, row 0 has 2; all rows must have equal length");
  EXPECT_HAS(LoadError(Edit("map_Nm: [[0, 1], [2, 3]]", "map_Nm: [[0, 1], [2, 600]]")),
             "actuator.map_Nm[1][1]: 600 is out of range [0, 500]");
}

TEST(YamlReaderErrors, ChoiceCountSeriesSize) {
  EXPECT_HAS(LoadError(Edit("mode: current", "mode: curent")),
             "actuator.mode: 'curent' is not allowed (did you mean current?); allowed: position, "
             "current (control mode)");
  EXPECT_HAS(LoadError(Edit("n_plates: 6", "n_plates: 13")),
             "actuator.n_plates: 13 is out of range [1, 12] (friction plates)");
  EXPECT_HAS(LoadError(Edit("K: [1.6, 2.1]", "K: []")),
             "actuator.K: has 0 values; expected a list of at least 1 numbers");
}

TEST(YamlReaderErrors, DuplicateKeyAndSyntax) {
  EXPECT_HAS(LoadError(std::string(kInline) + "t_end_s: 0.7\n"),
             "bench.yaml: t_end_s: duplicate key");
  EXPECT_HAS(LoadError("actuator: [1, 2\nt_end_s: 1\n"), "bench.yaml: line ");
  EXPECT_HAS(LoadError("actuator: [1, 2\nt_end_s: 1\n"), "invalid YAML");
  EXPECT_HAS(FileError(kData + "no_such.yaml"), "no_such.yaml: cannot open YAML file");
}

TEST(YamlReaderErrors, ADirectoryWhereAFileIsExpectedIsAClearError) {
  // Fuzz finding (scenario_fuzz): a folder opened as a stream, and reading it threw
  // std::ios_base::failure ("basic_filebuf::underflow error reading the file: Is a
  // directory") out of yaml-cpp, past every InputError handler.
  EXPECT_EQ(FileError(kData + "components"),
            kData + "components: cannot open YAML file (it is a directory; expected a YAML file)");
  EXPECT_EQ(LoadError(Edit("motor: {name: M1, R_Ohm: 0.5}", "motor: components")),
            kData + "bench.yaml: actuator.motor: cannot open component file '" + kData +
                "components' (it is a directory; expected a YAML file); a file name is relative to " +
                kData.substr(0, kData.size() - 1));
}

TEST(YamlReaderErrors, ErrorsInComponentFilesNameThatFile) {
  const std::string m =
      LoadError("actuator: components/bad_actuator.yaml\ngears: []\ncurrent: 1\nt_end_s: 1\n");
  EXPECT_EQ(m, kData + "components/bad_actuator.yaml (for actuator): alpha_deg: 60 is out of "
                       "range [1, 45] deg (wedge angle α, Table 1)");
  const std::string nested = LoadError(Edit("motor: {name: M1, R_Ohm: 0.5}",
                                            "motor: components/bad_motor.yaml"));
  EXPECT_HAS(nested, kData + "components/bad_motor.yaml (for actuator.motor): L_mh: unknown key "
                             "(did you mean L_mH?)");
  const std::string missing = LoadError(Edit("motor: {name: M1, R_Ohm: 0.5}",
                                             "motor: components/none.yaml"));
  EXPECT_EQ(missing, kData + "bench.yaml: actuator.motor: cannot open component file '" + kData +
                         "components/none.yaml' (No such file or directory); a file name is "
                         "relative to " + kData.substr(0, kData.size() - 1));
}

TEST(YamlReaderErrors, ProfileErrors) {
  const std::string line = "current: {time_s: [0, 0.1, 0.3], current_A: [0, 4, 4]}";
  EXPECT_HAS(LoadError(Edit(line, "current: {time_s: [0, 0.1], current_A: [0, 4, 4]}")),
             "bench.yaml: current: time_s has 2 values and current_A has 3; they must have "
             "equal length");
  EXPECT_HAS(LoadError(Edit(line, "current: {time_s: [0, 0.1, 0.1], current_A: [0, 4, 4]}")),
             "bench.yaml: current.time_s[2]: 0.1 repeats 0.1; time must be strictly increasing");
  EXPECT_HAS(LoadError(Edit(line, "current: {time_s: [0, 0.1, 0.3], current_A: [0, 40, 4]}")),
             "bench.yaml: current.current_A[1]: 40 is out of range [-20, 20] A");
  EXPECT_HAS(LoadError(Edit(line, "current: {time_s: [], current_A: []}")),
             "current.time_s: empty list; a profile needs at least one point");
  EXPECT_HAS(LoadError(Edit(line, "current: {time_s: [0], current: [1]}")),
             "bench.yaml: current.current: unknown key (did you mean current_A?); allowed keys: "
             "time_s, current_A (inline) or csv, time_column, value_column");
  EXPECT_HAS(LoadError(Edit(line, "current: {time_s: [0]}")),
             "current.current_A: missing required key");
  EXPECT_HAS(LoadError(Edit(line, "current: [1, 2]")),
             "bench.yaml: current: expected a number in [-20, 20] A (constant), {time_s: [...], "
             "current_A: [...]} or {csv:");
  EXPECT_HAS(LoadError(Edit(line, "current: 25")), "current: 25 is out of range [-20, 20] A");
  // From CSV files.
  EXPECT_EQ(LoadError(Edit(line, "current: {csv: profiles/dup_time.csv}")),
            kData + "profiles/dup_time.csv: line 4: time_s 0.1 repeats 0.1 on line 3; time_s "
                    "must be strictly increasing");
  EXPECT_HAS(LoadError(Edit(line, "current: {csv: profiles/back_time.csv}")),
             "profiles/back_time.csv: line 4: time_s 0.05 goes back from 0.1 on line 3");
  EXPECT_EQ(LoadError(Edit(line, "current: {csv: profiles/out_of_range.csv}")),
            kData + "profiles/out_of_range.csv: line 3: current_A: 99 is out of range [-20, 20] A "
                    "(motor current command)");
  EXPECT_HAS(LoadError(Edit(line, "current: {csv: profiles/current.csv, value_column: I_A}")),
             "profiles/current.csv: no column 'I_A' (did you mean I2_A?); columns: time_s, "
             "current_A, I2_A");
  EXPECT_HAS(LoadError(Edit(line, "current: {csv: profiles/nothing.csv}")),
             "bench.yaml: current.csv: cannot open CSV file '" + kData + "profiles/nothing.csv'");
  // A name the OS refuses (longer than NAME_MAX) is an input error naming the key, not a
  // std::filesystem_error escaping the loader (the profile fuzzer's finding of stop 29).
  EXPECT_HAS(LoadError(Edit(line, "current: {csv: " + std::string(300, 'R') + ".csv}")),
             "current.csv: cannot open CSV file '");
  EXPECT_HAS(LoadError(Edit(line, "current: {csv: profiles}")), "it is a directory");
  EXPECT_HAS(LoadError(Edit(line, "current: {csv: profiles/bad_cell.csv}")),
             "profiles/bad_cell.csv: line 3: column current_A: 'abc' is not a finite number");
}

// ---- Writing --------------------------------------------------------------------------------

// `set:` (OverrideMap): a map of dotted key to value everywhere; the optimiser's older list
// of "key=value" strings reads to the same overrides.
struct PointWithSet {
  std::vector<std::string> set;
  template <class A>
  void Serialize(A* a) {
    a->Visit(OverrideMap{"set", &set, "overrides", false});
  }
};

TEST(YamlReader, SetIsAMapAndTheOldListFormReadsTheSame) {
  PointWithSet m, l;
  LoadYamlString("set: {powertrain.throttle: 30, t_end_s: 0.9}\n", "p.yaml", &m);
  EXPECT_EQ(m.set, (std::vector<std::string>{"powertrain.throttle=30", "t_end_s=0.9"}));
  LoadYamlString("set: [\"powertrain.throttle=30\", \"t_end_s=0.9\"]\n", "p.yaml", &l);
  EXPECT_EQ(l.set, m.set);
  PointWithSet bad;
  try {
    LoadYamlString("set: 3\n", "p.yaml", &bad);
    FAIL() << "a scalar set: was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.yaml: set"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("map of dotted parameter keys"), std::string::npos)
        << e.what();
  }
}

TEST(YamlWriter, RoundTripIsExact) {
  Scenario a;
  LoadYamlFile(kData + "scenario.yaml", &a);
  const std::string text = ToYaml(a);
  Scenario b;
  LoadYamlString(text, "written.yaml", &b);
  EXPECT_TRUE(a == b) << text;
  EXPECT_EQ(ToYaml(b), text);
  // Components are inlined, profiles inline.
  EXPECT_EQ(text.find(".yaml"), std::string::npos) << text;
  EXPECT_EQ(text.find("csv"), std::string::npos) << text;
}

TEST(YamlWriter, RoundTripOfAwkwardValues) {
  Scenario a;
  LoadYamlString(kInline, "bench.yaml", &a);
  // Values whose key-unit form is not short, and texts YAML would misread unquoted.
  Overrides o = Overrides::Parse({"actuator.alpha_deg=1.0000000000000002",
                                  "actuator.motor.L_mH=0.1234567890123456789",
                                  "actuator.motor.name='yes'", "gears[0].name='a: b'",
                                  "actuator.locked=['', 'null', '-1', '#x']"});
  LoadYamlString(kInline, "bench.yaml", &a, o);
  for (int i = 0; i < 50; ++i) a.actuator.K.push_back(1.1 + 0.0137 * i);
  // Set as a loader would (key value × to_si): 0.7 itself has no exact %-preimage (70 × 0.01
  // is 0.70000000000000007), so an SI value set in code may come back 1 ulp off.
  a.throttle = Profile{{0.0, 0.25}, {0.3 * kPercent, 70 * kPercent}};
  const std::string text = ToYaml(a);
  Scenario b;
  LoadYamlString(text, "written.yaml", &b);
  EXPECT_TRUE(a == b) << text;
  EXPECT_EQ(b.actuator.motor.name, "yes");
  EXPECT_EQ(b.actuator.locked.size(), 4u);
}

TEST(YamlWriter, WriteYamlFileThenLoad) {
  Scenario a;
  LoadYamlFile(kData + "scenario.yaml", &a);
  const std::string path = ::testing::TempDir() + "wedgeshift_io_written.yaml";
  WriteYamlFile(path, a);
  Scenario b;
  LoadYamlFile(path, &b);
  EXPECT_TRUE(a == b);
  std::remove(path.c_str());
  EXPECT_THROW(WriteYamlFile("/nonexistent_dir/x.yaml", a), InputError);
}

// ---- Overrides ------------------------------------------------------------------------------

TEST(YamlOverrides, SetsValuesListsAndStrings) {
  Scenario s;
  LoadYamlString(kInline, "bench.yaml", &s,
                 Overrides::Parse({"actuator.alpha_deg=9.5", "gears[0].locked=[C1234,CB1R,X]",
                                   "actuator.mode=position", "actuator.K[1]=3"}));
  EXPECT_DOUBLE_EQ(s.actuator.alpha, 9.5 * kDeg);
  EXPECT_EQ(s.gears[0].locked.size(), 3u);
  EXPECT_EQ(s.actuator.mode, "position");
  EXPECT_EQ(s.actuator.K, (std::vector<double>{1.6, 3.0}));
}

TEST(YamlOverrides, ListElementsByIndexAndByName) {
  Scenario s;
  Overrides o;
  o.Set("gears.1.ratio", 2.5);
  o.Set("gears.G3.ratio", 1.25);
  o.Set("gears.G1.locked", "[CB26]");
  LoadYamlString(kInline, "bench.yaml", &s, o);
  EXPECT_EQ(s.gears[1].ratio, 2.5);
  EXPECT_EQ(s.gears[2].ratio, 1.25);
  EXPECT_EQ(s.gears[0].locked, (std::vector<std::string>{"CB26"}));
  // A whole element.
  LoadYamlString(kInline, "bench.yaml", &s,
                 Overrides::Parse({"gears[2]={name: G3b, locked: [], ratio: 1.1}"}));
  EXPECT_EQ(s.gears[2].name, "G3b");
}

TEST(YamlOverrides, AppliesWhenKeyIsAbsentAndLaterWins) {
  Scenario s;
  LoadYamlString(Edit("t_end_s: 0.5\n", ""), "bench.yaml", &s,
                 Overrides::Parse({"t_end_s=2", "t_end_s=3"}));
  EXPECT_EQ(s.t_end, 3.0);
  // An optional group absent from the file starts from its defaults.
  LoadYamlString(kInline, "bench.yaml", &s, Overrides::Parse({"spare.R_Ohm=7"}));
  EXPECT_EQ(s.spare.R, 7.0);
  EXPECT_EQ(s.spare.name, "m");
  // Optional profile absent from the file.
  LoadYamlString(kInline, "bench.yaml", &s,
                 Overrides::Parse({"throttle={time_s: [0, 1], throttle_pct: [0, 30]}"}));
  EXPECT_DOUBLE_EQ(s.throttle(1.0), 0.3);
}

TEST(YamlOverrides, ReachIntoReferencedFiles) {
  Scenario s;
  LoadYamlFile(kData + "scenario.yaml", &s,
               Overrides::Parse({"actuator.motor.R_Ohm=0.4", "actuator.alpha_deg=11",
                                 "gears.G2.ratio=2.0"}));
  EXPECT_EQ(s.actuator.motor.R, 0.4);  // motor.yaml named by actuator.yaml named by scenario
  EXPECT_DOUBLE_EQ(s.actuator.alpha, 11 * kDeg);
  EXPECT_EQ(s.gears[1].ratio, 2.0);
  // A whole component replaced by another file (relative to the working directory).
  LoadYamlFile(kData + "scenario.yaml", &s,
               Overrides::Parse({"actuator.motor=" + kData + "components/motor.yaml"}));
  EXPECT_EQ(s.actuator.motor.name, "EC45");
}

TEST(YamlOverrides, ByNameIntoListElementFromAFile) {
  Scenario s;
  LoadYamlString(Edit("  - {name: G2, locked: [C1234, CB26], ratio: 2.2}",
                      "  - components/gear_g2.yaml"),
                 kData + "bench.yaml", &s, Overrides::Parse({"gears.G2.ratio=2.4"}));
  EXPECT_EQ(s.gears[1].name, "G2");
  EXPECT_EQ(s.gears[1].ratio, 2.4);
  EXPECT_HAS(LoadError(Edit("  - {name: G2, locked: [C1234, CB26], ratio: 2.2}",
                            "  - components/gear_g2.yaml"),
                       Overrides::Parse({"gears.G2.ratio=20"})),
             "--set: gears[1].ratio: 20 is out of range [0.1, 10]");
}

TEST(YamlOverrides, Errors) {
  EXPECT_EQ(LoadError(kInline, Overrides::Parse({"actuator.alpa_deg=9.5"})),
            kData + "bench.yaml: unknown key in --set: 'actuator.alpa_deg' (did you mean "
                    "actuator.alpha_deg?)");
  EXPECT_HAS(LoadError(kInline, Overrides::Parse({"gears.G4.ratio=1"})),
             "unknown key in --set: 'gears.G4.ratio' (did you mean gears.G");
  EXPECT_HAS(LoadError(kInline, Overrides::Parse({"zzz=1"})),
             "unknown key in --set: 'zzz'; top-level keys: actuator, gears, current, throttle, "
             "t_end_s, spare");
  EXPECT_EQ(LoadError(kInline, Overrides::Parse({"actuator.alpha_deg=60"})),
            "--set: actuator.alpha_deg: 60 is out of range [1, 45] deg (wedge angle α, Table 1)");
  EXPECT_HAS(LoadError(kInline, Overrides::Parse({"gears.G2.ratio=abc"})),
             "--set: gears[1].ratio: expected a number in [0.1, 10], got the text 'abc'");
  EXPECT_HAS(LoadError(kInline, Overrides::Parse({"actuator.K[5]=2"})),
             "--set: actuator.K[5]: index 5 is out of range; K has 2 values");
  EXPECT_HAS(LoadError(kInline, Overrides::Parse({"actuator.K=[1, 2"})),
             "--set: actuator.K: cannot read '[1, 2' as YAML");
  EXPECT_HAS(LoadError(kInline, Overrides::Parse({"actuator..K=1"})), "--set: invalid parameter path");
  // Validate() sees overridden values.
  EXPECT_HAS(LoadError(kInline, Overrides::Parse({"actuator.n_plates=9"})),
             "bench.yaml: actuator.n_plates: 9 plates in current mode; at most 8");
}

}  // namespace
}  // namespace wedgeshift
