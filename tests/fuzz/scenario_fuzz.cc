// Fuzz target: the scenario loader with overrides. The input is a scenario file's text, read
// as if it were data/scenarios/fuzz_input.yaml (so `base:` and component names such as
// ../engine/gasoline_2p4l.yaml resolve to the shipped files); its lines starting with
// "#set " (YAML comments) are --set assignments applied on top.
// Promised: InputError or a scenario whose written YAML (config.yaml of a run folder) loads
// back to the same text, and whose every listed parameter resolves.
#include <cstdio>

#include "io/overrides.h"
#include "io/scenario_file.h"
#include "io/yaml_archive.h"
#include "core/common/parameter_path.h"
#include "core/sim/scenario.h"
#include "tests/fuzz/fuzz_support.h"

using namespace wedgeshift;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = fuzz::AsText(data, size);
  const std::string path = fuzz::DataDir() + "/scenarios/fuzz_input.yaml";
  Scenario sc;
  try {
    LoadScenarioString(text, path, &sc, Overrides::Parse(fuzz::PrefixedLines(text, "#set ")));
  } catch (const InputError&) {
    return 0;  // a clear refusal is the expected outcome for most inputs
  }
  // config.yaml round trip: the resolved scenario written out reads back exactly.
  const std::string written = ToYaml(sc);
  Scenario again;
  try {
    LoadYamlString(written, path, &again);
  } catch (const InputError& e) {
    std::fprintf(stderr, "written scenario does not load back: %s\n%s", e.what(), written.c_str());
    WEDGESHIFT_FUZZ_CHECK(false);
  }
  WEDGESHIFT_FUZZ_CHECK(ToYaml(again) == written);
  // The optimisers' API: every listed parameter resolves, reads and takes its own value back.
  for (const std::string& p : ListParameters(&sc, true)) {
    const ParameterRef ref = ResolveParameter(&sc, p);
    const double v = ref.GetInKeyUnits();
    try {
      ref.SetInKeyUnits(v);
    } catch (const InputError& e) {
      std::fprintf(stderr, "%s: loaded value rejected by SetInKeyUnits: %s\n", p.c_str(), e.what());
      WEDGESHIFT_FUZZ_CHECK(false);
    }
  }
  return 0;
}
