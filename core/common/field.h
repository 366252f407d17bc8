#pragma once
// Field descriptors for config structs (Drake-style Serialize(Archive*)).
//
// Every config struct lists its fields once:
//
//   template <class Archive> void Serialize(Archive* a) {
//     a->Visit(Quantity{"alpha_deg", &alpha, kDeg, 1.0, 45.0, "wedge angle α (Table 1)"});
//     a->Visit(Nested<EngineParams>{"engine", &engine});
//   }
//
// and every archive (strict YAML reader, YAML writer, dotted-name resolver used by --set and
// by the optimisers) implements Visit() for each descriptor below. The value behind a
// Quantity is stored in SI; `to_si` converts from the key's unit (the suffix of the key) to
// SI, and min/max are in the key's unit, inclusive.
#include <string>
#include <type_traits>
#include <vector>

#include "core/common/profile.h"

namespace wedgeshift {

// An archive that lists keys rather than values (the strict reader's key check) sets
// `static constexpr bool kListsAllKeys = true`; a Serialize() that branches on a value it has
// just visited (Scenario's `kind`) must then visit every branch.
template <class A, class = void>
struct ListsAllKeys : std::false_type {};
template <class A>
struct ListsAllKeys<A, std::void_t<decltype(A::kListsAllKeys)>>
    : std::bool_constant<A::kListsAllKeys> {};

// A section that the current branch does not use: it has no keys, so any content is rejected
// by the strict reader as unknown keys instead of being silently ignored.
struct NoKeys {
  template <class Archive>
  void Serialize(Archive*) {}
};

// Unit conversion factors: key unit -> SI.
inline constexpr double kUnit = 1.0;
inline constexpr double kDeg = 3.14159265358979323846 / 180.0;
inline constexpr double kRpm = 3.14159265358979323846 / 30.0;   // rpm -> rad/s
inline constexpr double kPercent = 0.01;                         // % -> fraction
inline constexpr double kMm = 1e-3;                              // mm -> m
inline constexpr double kGramM2 = 1e-3;                          // g·m² -> kg·m²
inline constexpr double kKmh = 1.0 / 3.6;                        // km/h -> m/s
inline constexpr double kBar = 1e5;                              // bar -> Pa
inline constexpr double kMs = 1e-3;                              // ms -> s

// A real number with a unit. *value is SI; the YAML holds value/to_si.
struct Quantity {
  const char* key;
  double* value;
  double to_si;
  double min;   // in key units, inclusive
  double max;   // in key units, inclusive
  const char* doc;
  bool required = true;  // false: keeps the struct's default when the key is absent
};

// An integer count (plates, interfaces, ...).
struct Count {
  const char* key;
  int* value;
  int min;
  int max;
  const char* doc;
  bool required = true;
};

struct Flag {
  const char* key;
  bool* value;
  const char* doc;
  bool required = false;
};

// Free text (names of members, clutches, files).
struct Text {
  const char* key;
  std::string* value;
  const char* doc;
  bool required = true;
};

// One of a fixed set of words.
struct Choice {
  const char* key;
  std::string* value;
  std::vector<std::string> allowed;
  const char* doc;
  bool required = true;
};

// A list of reals with one unit (e.g. K of each planetary set, table axes).
struct Series {
  const char* key;
  std::vector<double>* value;
  double to_si;
  double min;
  double max;
  const char* doc;
  bool required = true;
  int min_size = 1;
};

// A list of rows of reals (e.g. an engine torque map); all rows must have equal length.
struct Grid {
  const char* key;
  std::vector<std::vector<double>>* value;
  double to_si;
  double min;
  double max;
  const char* doc;
  bool required = true;
};

// A list of words (e.g. locked clutches).
struct TextList {
  const char* key;
  std::vector<std::string>* value;
  const char* doc;
  bool required = true;
};

// `set:` — overrides of a base scenario, the same everywhere (scenario files, study scenarios,
// optimiser operating points): a map of dotted key to value, {powertrain.throttle: 15}, as
// `--set key=value` gives them. Held as "key=value" strings. The older list form
// ["key=value", ...] of the optimiser's problem files is still read, with a deprecation note.
struct OverrideMap {
  const char* key;
  std::vector<std::string>* value;
  const char* doc;
  bool required = true;
};

// A nested struct with its own Serialize().
template <class S>
struct Nested {
  const char* key;
  S* value;
  const char* doc = "";
  bool required = true;
};

// A list of structs, each with its own Serialize(). If S has a `name` Text field, the
// dotted-name resolver also accepts the element's name in place of its index.
template <class S>
struct NestedList {
  const char* key;
  std::vector<S>* value;
  const char* doc = "";
  bool required = true;
};

// A time series input (current, pressure, throttle, plate speed): piecewise linear in time.
// YAML: inline  {time_s: [0, 0.1], current_A: [0, 4]}  (value column named `value_key`),
// or from CSV  {csv: file.csv, time_column: time_s, value_column: current_A}  (columns default
// to time_s and value_key; path relative to the YAML file that names it).
struct ProfileField {
  const char* key;
  Profile* value;
  const char* value_key;  // e.g. "current_A", "throttle_pct", "plate_speed_rpm"
  double to_si;
  double min;  // value range in value_key units, inclusive
  double max;
  const char* doc;
  bool required = true;
};

// The descriptors above that an archive takes one by one, listed once: a file-format archive
// (io/yaml_archive.h's reader and writer, io/key_reference.h's lister) declares its Visit of
// each with WEDGESHIFT_FIELD_VISITS() and defines them in its .cc, so a new descriptor is one
// entry here and the build names every archive that does not handle it yet. (Nested,
// NestedList and NoKeys are templates or special cases each archive writes inline.)
#define WEDGESHIFT_FOR_EACH_FIELD(X) \
  X(Quantity) X(Count) X(Flag) X(Text) X(Choice) X(Series) X(Grid) X(TextList) X(OverrideMap) \
  X(ProfileField)
#define WEDGESHIFT_DECLARE_FIELD_VISIT(Field) void Visit(const Field& f);
#define WEDGESHIFT_FIELD_VISITS() WEDGESHIFT_FOR_EACH_FIELD(WEDGESHIFT_DECLARE_FIELD_VISIT)

}  // namespace wedgeshift
