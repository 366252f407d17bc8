#include "io/scenario_file.h"

#include <filesystem>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "io/yaml_archive.h"
#include "core/common/error.h"
#include "core/sim/model_factory.h"

namespace wedgeshift {

namespace {

// The cross-section checks of model assembly (actuators on gearbox clutches, the shift's gears
// and clutches, held clutches, initial speeds) run here, at load, so that their messages can
// name the file and key each value came from (LoadProvenance::Locate) instead of reaching the
// user from the middle of a run with only a key path.
void CheckAssembly(const Scenario& sc, const LoadProvenance& prov) {
  try {
    (void)MakeModel(sc)->InitialState();
  } catch (const InputError& e) {
    throw InputError(prov.Locate(e.what()));
  }
}

// `chain` holds the files of the base chain already being loaded (absolute, normalised): a
// derived scenario whose base leads back to itself is an error, not an endless recursion.
void LoadScenarioChain(const std::string& path, Scenario* out, const Overrides& overrides,
                       std::vector<std::string>* chain);

// `doc` is the parsed text of `path` (from the file, or from memory).
void LoadScenarioDoc(const YAML::Node& doc, const std::string& path, Scenario* out,
                     const Overrides& overrides, std::vector<std::string>* chain) {
  const std::string key = std::filesystem::absolute(path).lexically_normal().string();
  for (const std::string& f : *chain)
    if (f == key)
      throw InputError(path + ": base: the chain of base files leads back to this file; a "
                       "derived scenario's base must be an ordinary scenario or derive from one");
  chain->push_back(key);
  if (!doc.IsMap() || !doc["base"]) {
    LoadProvenance prov;
    LoadYamlNode(doc, path, out, overrides, &prov);
    CheckAssembly(*out, prov);
    return;
  }
  Overrides all;
  for (const auto& kv : doc) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    if (k != "base" && k != "set")
      throw InputError(path + ": " + k + ": unknown key in a derived scenario; allowed keys: "
                                         "base, set");
  }
  const YAML::Node base = doc["base"];
  if (!base.IsScalar())
    throw InputError(path + ": base: expected the name of a scenario file, relative to " + path);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const YAML::Node set = doc["set"];
  if (set) {
    if (!set.IsMap())
      throw InputError(path + ": set: expected a map of dotted keys to values "
                              "(e.g. powertrain.shift.wrong_slope: true)");
    for (const auto& kv : set) {
      if (!kv.first.IsScalar())
        throw InputError(path + ": set: every key must be a dotted parameter name (e.g. "
                                "powertrain.shift.wrong_slope), not a list or map");
      YAML::Emitter e;
      e << YAML::Flow << kv.second;
      // Reported as "<path>: set: <key>", and a file name in the value is relative to `path`.
      all.items.push_back(Override{kv.first.as<std::string>(), std::string(e.c_str()),
                                   path + ": set", dir});
    }
  }
  for (const Override& o : overrides.items) all.items.push_back(o);
  const std::filesystem::path base_path =
      std::filesystem::path(path).parent_path() / base.as<std::string>();
  std::error_code ec;
  if (!std::filesystem::exists(base_path, ec))
    throw InputError(path + ": base: no such file '" + base_path.string() + "'");
  if (std::filesystem::is_directory(base_path, ec))
    throw InputError(path + ": base: '" + base_path.string() +
                     "' is a directory; expected a scenario file (relative to " +
                     (dir.empty() ? std::string("the working directory") : dir) + ")");
  try {
    LoadScenarioChain(base_path.lexically_normal().string(), out, all, chain);
  } catch (const InputError& e) {
    // Name the derived file too: its `set:` may be what the base rejects (unless the message
    // already names it: an error in one of its set: entries).
    const std::string what = e.what();
    if (what.compare(0, path.size() + 2, path + ": ") == 0) throw;
    throw InputError(path + " (base " + base.as<std::string>() + "): " + what);
  }
}

void LoadScenarioChain(const std::string& path, Scenario* out, const Overrides& overrides,
                       std::vector<std::string>* chain) {
  LoadScenarioDoc(yaml_internal::LoadDocument(path, ""), path, out, overrides, chain);
}

}  // namespace

void LoadScenarioFile(const std::string& path, Scenario* out, const Overrides& overrides) {
  std::vector<std::string> chain;
  LoadScenarioChain(path, out, overrides, &chain);
}

void LoadScenarioString(const std::string& text, const std::string& path, Scenario* out,
                        const Overrides& overrides) {
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(path + ": line " + std::to_string(e.mark.line + 1) +
                     ": invalid YAML: " + e.msg);
  }
  std::vector<std::string> chain;
  LoadScenarioDoc(doc, path, out, overrides, &chain);
}

}  // namespace wedgeshift
