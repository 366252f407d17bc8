#include "app/io/scenario_file.h"

#include <filesystem>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "app/io/yaml_archive.h"
#include "core/common/error.h"

namespace wedgeshift {

namespace {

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
    LoadYamlNode(doc, path, out, overrides);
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
      all.Set(kv.first.as<std::string>(), std::string(e.c_str()));
    }
  }
  for (const Override& o : overrides.items) all.items.push_back(o);
  const std::filesystem::path base_path =
      std::filesystem::path(path).parent_path() / base.as<std::string>();
  if (!std::filesystem::exists(base_path))
    throw InputError(path + ": base: no such file '" + base_path.string() + "'");
  try {
    LoadScenarioChain(base_path.lexically_normal().string(), out, all, chain);
  } catch (const InputError& e) {
    // Name the derived file too: its `set:` may be what the base rejects.
    throw InputError(path + " (base " + base.as<std::string>() + "): " + e.what());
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
