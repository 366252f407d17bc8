// Fuzz target: the --set parser and the dotted parameter paths behind it. The input is one
// assignment per line ("key=value", as after --set). The first byte picks the scenario they
// apply to (the powertrain scenario (a) or the bench (f), both loaded once with every
// component inlined). Each assignment's key is also resolved with ResolveParameter (the
// optimisers' API) and, when its value is a number, set through it.
// Promised: InputError for anything that is not a valid assignment, and a scenario whose
// written YAML loads back to the same text.
#include <cstdlib>

#include "io/overrides.h"
#include "io/scenario_file.h"
#include "io/yaml_archive.h"
#include "core/common/parameter_path.h"
#include "core/sim/scenario.h"
#include "tests/fuzz/fuzz_support.h"

using namespace wedgeshift;

namespace {

std::string InlinedScenario(const char* name) {
  Scenario sc;
  LoadScenarioFile(fuzz::DataDir() + "/scenarios/" + name, &sc);
  return ToYaml(sc);
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    out.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string kBases[2] = {InlinedScenario("a_upshift_1_2_slope_a.yaml"),
                                        InlinedScenario("f_bench_slope_a.yaml")};
  if (size == 0) return 0;
  const std::string& base = kBases[data[0] & 1];
  const std::string path = fuzz::DataDir() + "/scenarios/fuzz_set.yaml";
  const std::vector<std::string> sets = Lines(fuzz::AsText(data + 1, size - 1));

  Overrides overrides;
  try {
    overrides = Overrides::Parse(sets);
  } catch (const InputError&) {
    return 0;
  }
  Scenario sc;
  try {
    LoadYamlString(base, path, &sc, overrides);
  } catch (const InputError&) {
    return 0;
  }
  const std::string written = ToYaml(sc);
  Scenario again;
  try {
    LoadYamlString(written, path, &again);
  } catch (const InputError& e) {
    std::fprintf(stderr, "written scenario does not load back: %s\n", e.what());
    WEDGESHIFT_FUZZ_CHECK(false);
  }
  WEDGESHIFT_FUZZ_CHECK(ToYaml(again) == written);
  // The same keys through ParameterRef, on the loaded scenario.
  for (const Override& o : overrides.items) {
    try {
      const ParameterRef ref = ResolveParameter(&sc, o.path);
      char* end = nullptr;
      const double v = std::strtod(o.value.c_str(), &end);
      if (!o.value.empty() && end == o.value.c_str() + o.value.size()) ref.SetInKeyUnits(v);
      const double back = ref.GetInKeyUnits();
      (void)back;
    } catch (const InputError&) {
    }
  }
  return 0;
}
