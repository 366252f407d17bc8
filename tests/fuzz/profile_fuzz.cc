// Fuzz target: the profile reader (a constant, {time_s: [...], current_A: [...]} or
// {csv: ..., time_column: ..., value_column: ...}). The input is YAML for a map with the
// profile under `current` (and an optional second one under `throttle`), then optionally a
// line "#csv" followed by the bytes of a CSV file that the YAML can name as `CSV_FILE`.
// Promised: InputError, or profiles with strictly increasing finite times and values in the
// field's range, whose value at any time lies between the smallest and the largest point.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/yaml_archive.h"
#include "core/common/field.h"
#include "core/common/profile.h"
#include "tests/fuzz/fuzz_support.h"

using namespace wedgeshift;

namespace {

struct ProfileHolder {
  Profile current = Profile::Constant(0.0);
  Profile throttle = Profile::Constant(0.0);
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(ProfileField{"current", &current, "current_A", 1.0, -100.0, 100.0, "current"});
    a->Visit(ProfileField{"throttle", &throttle, "throttle_pct", 1.0, 0.0, 100.0, "throttle",
                          false});
  }
};

void CheckProfile(const Profile& p, double lo, double hi) {
  WEDGESHIFT_FUZZ_CHECK(!p.time.empty() && p.time.size() == p.value.size());
  for (std::size_t i = 0; i < p.time.size(); ++i) {
    WEDGESHIFT_FUZZ_CHECK(std::isfinite(p.time[i]));
    WEDGESHIFT_FUZZ_CHECK(p.value[i] >= lo && p.value[i] <= hi);
    if (i > 0) WEDGESHIFT_FUZZ_CHECK(p.time[i] > p.time[i - 1]);
  }
  const auto [vmin, vmax] = std::minmax_element(p.value.begin(), p.value.end());
  std::vector<double> probes = {-1e300, 0.0, 1e300};
  for (std::size_t i = 0; i < p.time.size(); ++i) {
    probes.push_back(p.time[i]);
    if (i > 0) probes.push_back(0.5 * p.time[i - 1] + 0.5 * p.time[i]);  // cannot overflow
  }
  // Interpolation rounds: allow a few ulps of the larger magnitude.
  const double slack = 1e-12 * std::max(std::fabs(*vmin), std::fabs(*vmax));
  for (double t : probes) {
    const double v = p(t);
    if (!(v >= *vmin - slack && v <= *vmax + slack))
      std::fprintf(stderr, "profile(%.17g) = %.17g, points within [%.17g, %.17g]\n", t, v,
                   *vmin, *vmax);
    WEDGESHIFT_FUZZ_CHECK(v >= *vmin - slack && v <= *vmax + slack);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string yaml = fuzz::AsText(data, size), csv;
  const std::size_t split = yaml.find("\n#csv\n");
  if (split != std::string::npos) {
    csv = yaml.substr(split + 6);
    yaml.resize(split + 1);
  }
  const fuzz::MemFile file(csv);
  for (std::size_t at; (at = yaml.find("CSV_FILE")) != std::string::npos;)
    yaml.replace(at, 8, file.path());
  ProfileHolder h;
  try {
    LoadYamlString(yaml, fuzz::DataDir() + "/scenarios/fuzz_profile.yaml", &h);
  } catch (const InputError&) {
    return 0;
  }
  CheckProfile(h.current, -100.0, 100.0);
  CheckProfile(h.throttle, 0.0, 100.0);
  return 0;
}
