// The shipped sampler kinds (core/common/sampler_registry.h) on the algorithms of
// core/common/samplers.h; each registered by one X(...) of WEDGESHIFT_SAMPLER_KINDS.
#include <string>
#include <utility>

#include "core/common/sampler_registry.h"

namespace wedgeshift {
namespace sampler_kinds {
namespace {

double PlainSize(const SamplerSettings& s, const SamplerGrid&, std::string*) {
  return static_cast<double>(s.points);
}

// points × (d + extra) rows, `what` the points' name: Morris' trajectories, Saltelli's rows.
std::function<double(const SamplerSettings&, const SamplerGrid&, std::string*)> BlockSize(
    int extra, const char* what) {
  return [extra, what](const SamplerSettings& s, const SamplerGrid& g, std::string* how) {
    *how += std::string(" ") + what + " x (" + std::to_string(g.dims()) + " variables + " +
            std::to_string(extra) + ")";
    return static_cast<double>(s.points) * (g.dims() + static_cast<double>(extra));
  };
}

using PointsFn = std::function<UnitPoints(const SamplerSettings&, const SamplerGrid&,
                                           std::vector<int>*)>;

SamplerKind Make(const char* name, const char* title, std::vector<std::string> options,
                 decltype(SamplerKind::size) size, PointsFn points, int max_dims = 0,
                 bool batch = false) {
  SamplerKind s;
  s.name = name;
  s.title = title;
  s.options = std::move(options);
  s.size = std::move(size);
  s.points = std::move(points);
  s.max_dims = max_dims;
  s.batch = batch;
  return s;
}

// Maximin compares every pair of points of every candidate.
std::pair<std::string, std::string> MaximinLimit(const SamplerSettings& o) {
  if (o.maximin_candidates > 1 && o.points > kMaxMaximinPoints)
    return {"maximin_candidates",
            "maximin needs every pair of points: at most " + std::to_string(kMaxMaximinPoints) +
                " points with maximin_candidates > 1 (sampler.points = " +
                std::to_string(o.points) + "); use maximin_candidates: 1 for more points"};
  return {};
}

}  // namespace

const SamplerKind& FullFactorialSampler() {
  static const SamplerKind k = [] {
    SamplerKind s = Make(
        "full_factorial", "full factorial", {"seed", "grid_levels"},
        [](const SamplerSettings& o, const SamplerGrid& g, std::string* how) {
          *how = "the product of the variables' levels (sampler.grid_levels = " +
                 std::to_string(o.grid_levels) +
                 " for a range, or the length of variables[i].levels)";
          double points = 1.0;
          for (const int l : g.levels) points *= l > 0 ? l : o.grid_levels;
          return points;
        },
        [](const SamplerSettings& o, const SamplerGrid& g, std::vector<int>*) {
          std::vector<int> counts;
          for (const int l : g.levels) counts.push_back(l > 0 ? l : o.grid_levels);
          return FullFactorial(counts, g.endpoints);
        });
    s.without_points = "use grid_levels or levels";
    return s;
  }();
  return k;
}

const SamplerKind& LatinHypercubeSampler() {
  static const SamplerKind k = [] {
    SamplerKind s = Make("lhs", "Latin hypercube", {"points", "seed", "maximin_candidates"},
                         PlainSize,
                         [](const SamplerSettings& o, const SamplerGrid& g, std::vector<int>*) {
                           return LatinHypercube(g.dims(), o.points, o.seed, o.maximin_candidates);
                         },
                         0, /*batch=*/true);
    s.check = MaximinLimit;
    return s;
  }();
  return k;
}

const SamplerKind& SobolSampler() {
  static const SamplerKind k =
      Make("sobol", "Sobol' sequence, scrambled by default", {"points", "seed", "scramble"},
           PlainSize,
           [](const SamplerSettings& o, const SamplerGrid& g, std::vector<int>*) {
             return SobolPoints(g.dims(), o.points, o.scramble, o.seed);
           },
           kSobolMaxDims, /*batch=*/true);
  return k;
}

const SamplerKind& MorrisSampler() {
  static const SamplerKind k =
      Make("morris", "Morris trajectories", {"points", "seed", "morris_levels"},
           BlockSize(1, "trajectories"),
           [](const SamplerSettings& o, const SamplerGrid& g, std::vector<int>* changed) {
             return MorrisTrajectories(g.dims(), o.points, o.morris_levels, o.seed, changed);
           });
  return k;
}

// Its base rows are 2d-dimensional Sobol' points: at most half Sobol's dimensions.
const SamplerKind& SaltelliSampler() {
  static const SamplerKind k =
      Make("saltelli", "Saltelli's scheme", {"points", "seed", "scramble", "bootstrap"},
           BlockSize(2, "base rows"),
           [](const SamplerSettings& o, const SamplerGrid& g, std::vector<int>*) {
             return SaltelliDesign(g.dims(), o.points, o.scramble, o.seed);
           },
           kSobolMaxDims / 2);
  return k;
}

}  // namespace sampler_kinds
}  // namespace wedgeshift
