#pragma once
// Config overrides: `--set key=value` on the command line, and the way optimisers and studies
// change a loaded scenario without editing its file. Applied by the YAML reader
// (io/yaml_archive.h) while it visits the field with that full dotted path, so the value
// is checked exactly like a value in the file (type, range, choices, Validate()).
//
//   Overrides o = Overrides::Parse({"actuator.alpha_deg=9.5", "gears[0].locked=[C1234,CB1R]"});
//   o.Set("clutches.CB26.mu", 0.12);          // by element name; numbers at %.17g
//   LoadYamlFile("bench.yaml", &scenario, o);
//
// Paths: keys joined by '.', list elements by index (`gears[2]` or `gears.2`) or by the
// element's `name` (`actuators.CB26.x`), Series elements by index (`planetary.K[1]`). The
// value text is parsed as YAML: `9.5`, `[1, 2]`, `{time_s: [0, 1], current_A: [0, 4]}`,
// `other_actuator.yaml` (a component file, relative to the working directory).
#include <string>
#include <vector>

namespace wedgeshift {

struct Override {
  std::string path;   // dotted key path from the root of the loaded file
  std::string value;  // YAML text
  // Where it was written, for messages: "" = the command line (shown as "--set"), else e.g.
  // "data/scenarios/b.yaml: set" (a derived scenario's set: entry).
  std::string origin;
  // Base directory of a component file name in `value` ("" = the working directory).
  std::string dir;
};

struct Overrides {
  std::vector<Override> items;  // applied in order; a later one for the same path wins

  // Parses "path=value" (split at the first '='). Throws InputError on a missing '=' or an
  // empty path.
  static Override ParseOne(const std::string& assignment);
  static Overrides Parse(const std::vector<std::string>& assignments);

  void Add(const std::string& assignment) { items.push_back(ParseOne(assignment)); }
  void Set(const std::string& path, const std::string& yaml_value);
  void Set(const std::string& path, double value);  // written with %.17g: exact
  bool empty() const { return items.empty(); }
};

}  // namespace wedgeshift
