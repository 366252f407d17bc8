// The sampler registry (core/common/sampler_registry.h): the one list of kinds, the options
// they read, and the calls every user makes through it.
#include "core/common/sampler_registry.h"

#include <algorithm>

#include "core/common/error.h"
#include "core/common/parameter_path.h"

// The registered kinds, one X(...) each, in the order files, messages and docs list them.
// X(Foo) expects `const SamplerKind& FooSampler()` defined in the kind's own file.
#define WEDGESHIFT_SAMPLER_KINDS(X) \
  X(FullFactorial) X(LatinHypercube) X(Sobol) X(Morris) X(Saltelli)

namespace wedgeshift {
namespace sampler_kinds {
#define WEDGESHIFT_DECLARE_SAMPLER(Name) const SamplerKind& Name##Sampler();
WEDGESHIFT_SAMPLER_KINDS(WEDGESHIFT_DECLARE_SAMPLER)
#undef WEDGESHIFT_DECLARE_SAMPLER
}  // namespace sampler_kinds

const std::vector<const SamplerKind*>& SamplerKinds() {
#define WEDGESHIFT_SAMPLER_ENTRY(Name) &sampler_kinds::Name##Sampler(),
  static const std::vector<const SamplerKind*> all = {
      WEDGESHIFT_SAMPLER_KINDS(WEDGESHIFT_SAMPLER_ENTRY)};
#undef WEDGESHIFT_SAMPLER_ENTRY
  return all;
}

bool SamplerKind::Uses(const std::string& key) const {
  return std::find(options.begin(), options.end(), key) != options.end();
}

const std::vector<SamplerOption>& SamplerOptions() {
  // In the order a file's section is checked (the first error reported is the first here).
  static const std::vector<SamplerOption> all = [] {
    std::vector<SamplerOption> o(7);
    o[0] = {"points", 1, 10000000, false, true,
            "points; morris: trajectories r (r (d+1) points); saltelli: base rows N (N (d+2) "
            "points)",
            [](SamplerSettings* s, long v) { s->points = v; }, {}};
    o[1] = {"seed", 0, 2147483647, false, false, "every sampler is deterministic from its seed",
            [](SamplerSettings* s, long v) { s->seed = static_cast<std::uint64_t>(v); }, {}};
    o[2] = {"maximin_candidates", 1, 1000, false, false,
            "keep the best (largest minimum distance) of this many",
            [](SamplerSettings* s, long v) { s->maximin_candidates = static_cast<int>(v); }, {}};
    o[3] = {"grid_levels", 2, 10000, false, false, "values per range/distribution variable",
            [](SamplerSettings* s, long v) { s->grid_levels = static_cast<int>(v); }, {}};
    o[4] = {"morris_levels", 2, 1000, false, false, "grid levels p (even), step p / (2 (p - 1))",
            [](SamplerSettings* s, long v) { s->morris_levels = static_cast<int>(v); },
            [](long v) {
              return v % 2 ? std::string("must be even (Morris' step p/(2(p-1)))") : std::string();
            }};
    o[5] = {"scramble", 0, 1, true, false, "linear matrix scramble + digital shift",
            [](SamplerSettings* s, long v) { s->scramble = v != 0; }, {}};
    o[6] = {"bootstrap", 10, 100000, false, false,
            "resamples for the 95 % intervals of the indices",
            [](SamplerSettings* s, long v) { s->bootstrap = static_cast<int>(v); }, {}};
    return o;
  }();
  return all;
}

const SamplerKind* FindSamplerKind(const std::string& name) {
  for (const SamplerKind* k : SamplerKinds())
    if (k->name == name) return k;
  return nullptr;
}

std::vector<std::string> SamplerKindNames(bool batch_only) {
  std::vector<std::string> out;
  for (const SamplerKind* k : SamplerKinds())
    if (k->batch || !batch_only) out.push_back(k->name);
  return out;
}

std::vector<std::string> SamplerKindsUsing(const std::string& key) {
  std::vector<std::string> out;
  for (const SamplerKind* k : SamplerKinds())
    if (k->Uses(key)) out.push_back(k->name);
  return out;
}

UnitPoints SamplePoints(const SamplerSettings& settings, const SamplerGrid& grid,
                        std::vector<int>* changed) {
  const SamplerKind* k = FindSamplerKind(settings.kind);
  if (k == nullptr)
    throw InputError("sampler kind '" + settings.kind + "': unknown; allowed: " +
                     JoinList(SamplerKindNames()));
  if (k->max_dims > 0 && grid.dims() > k->max_dims)
    throw InputError("sampler " + k->name + " supports at most " + std::to_string(k->max_dims) +
                     " dimensions (" + std::to_string(grid.dims()) + " given)");
  std::vector<int> unused;
  return k->points(settings, grid, changed ? changed : &unused);
}

UnitPoints SpaceFillingBatch(const std::string& kind, int dims, long n, std::uint64_t seed) {
  const SamplerKind* k = FindSamplerKind(kind);
  if (k == nullptr || !k->batch)
    throw InputError("sampler kind '" + kind + "': not a space-filling batch kind; allowed: " +
                     JoinList(SamplerKindNames(/*batch_only=*/true)));
  SamplerSettings s;
  s.kind = kind;
  s.points = n;
  s.seed = seed;
  SamplerGrid grid;
  grid.levels.assign(static_cast<std::size_t>(dims), 0);
  grid.endpoints.assign(static_cast<std::size_t>(dims), false);
  return SamplePoints(s, grid);
}

}  // namespace wedgeshift
