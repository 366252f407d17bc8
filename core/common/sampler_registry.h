#pragma once
// The sampler registry (issue 19): every sampler kind of core/common/samplers.h behind one
// interface, its options described once. A kind is one SamplerKind, defined in its own file
// (core/common/sampler_kinds.cc for the shipped ones) and registered by one X(...) entry of
// WEDGESHIFT_SAMPLER_KINDS (sampler_registry.cc). Studies read and check a file's `sampler:`
// section from it (studies/study_spec.cc) and build their points through it
// (studies/design.cc); design's `solver.sampler` and the optimiser's multi-start points take a
// space-filling batch from the kinds that give one (SpaceFillingBatch).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/common/samplers.h"

namespace wedgeshift {

// Maximin Latin hypercubes compare every pair of points of every candidate: at most this many
// points with maximin_candidates > 1 (checked when a file is read).
constexpr long kMaxMaximinPoints = 20000;

// The settings of any kind (each kind reads the options it lists in SamplerKind::options).
struct SamplerSettings {
  std::string kind;        // full_factorial | lhs | sobol | morris | saltelli
  long points = 0;         // lhs, sobol: points; saltelli: base samples N; morris: trajectories r
  std::uint64_t seed = 1;
  int maximin_candidates = 1;  // lhs: keep the best of this many designs (1: plain LHS)
  int grid_levels = 5;         // full_factorial: values per range/distribution variable
  int morris_levels = 4;       // morris: grid levels p (even)
  bool scramble = true;        // sobol, saltelli
  int bootstrap = 500;         // saltelli: bootstrap resamples for the intervals
};

// One option of the `sampler:` section, described once: its key, what it takes, its doc (the
// kinds that use it are read from the kinds' lists), how it is stored.
struct SamplerOption {
  std::string key;
  long min = 0, max = 0;   // an integer in [min, max]
  bool boolean = false;    // true/false instead
  bool required = false;   // required by the kinds that use it (points)
  std::string doc;         // data/studies/README.md: "# <kinds>: <doc>"
  std::function<void(SamplerSettings*, long value)> set;
  // A rule beyond the range: the message when `value` breaks it, else empty.
  std::function<std::string(long value)> check;
};

// The dimensions to sample: per dimension its own level count (a `levels` variable; 0: none,
// full_factorial then takes grid_levels) and whether a grid includes its end points (a range).
struct SamplerGrid {
  std::vector<int> levels;
  std::vector<bool> endpoints;
  int dims() const { return static_cast<int>(levels.size()); }
};

struct SamplerKind {
  std::string name;
  std::string title;                 // for reports and docs ("Latin hypercube")
  std::vector<std::string> options;  // the option keys it reads (SamplerOptions())
  std::string without_points;        // a kind without `points`: what sets its size instead
  int max_dims = 0;                  // 0: any number of dimensions
  // Gives exactly `points` unstructured points (a space-filling batch: design's sampled
  // global stage, the optimiser's multi-start points).
  bool batch = false;
  // The points it gives for `grid` (the size check before anything runs); `how` comes in as
  // "sampler.points = N" and says how the count arises when it is not N.
  std::function<double(const SamplerSettings&, const SamplerGrid& grid, std::string* how)> size;
  // A rule on the settings beyond each option's (lhs: maximin's pair limit): the option key and
  // the message when broken, else an empty key.
  std::function<std::pair<std::string, std::string>(const SamplerSettings&)> check;
  // The points in [0, 1]^dims; `changed` (morris): the coordinate changed by each step.
  std::function<UnitPoints(const SamplerSettings&, const SamplerGrid& grid,
                           std::vector<int>* changed)>
      points;
  bool Uses(const std::string& key) const;
};

// Every registered kind, in registry order, and the options they read.
const std::vector<const SamplerKind*>& SamplerKinds();
const std::vector<SamplerOption>& SamplerOptions();
// Null when `name` is not registered.
const SamplerKind* FindSamplerKind(const std::string& name);
// The kind names (batch_only: those that give a space-filling batch), in registry order.
std::vector<std::string> SamplerKindNames(bool batch_only = false);
// The kinds that read `key`, in registry order.
std::vector<std::string> SamplerKindsUsing(const std::string& key);

// The points of settings.kind for `grid`. Throws InputError for an unknown kind or more
// dimensions than it takes.
UnitPoints SamplePoints(const SamplerSettings& settings, const SamplerGrid& grid,
                        std::vector<int>* changed = nullptr);

// n points of a batch kind (lhs: plain, one candidate; sobol: scrambled) in [0, 1]^dims, the
// kind's defaults otherwise.
UnitPoints SpaceFillingBatch(const std::string& kind, int dims, long n, std::uint64_t seed);

}  // namespace wedgeshift
