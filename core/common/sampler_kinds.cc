// The shipped sampler kinds (core/common/sampler_registry.h) on the algorithms of
// core/common/samplers.h; each registered by one X(...) of WEDGESHIFT_SAMPLER_KINDS.
#include <string>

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

}  // namespace

const SamplerKind& FullFactorialSampler() {
  static const SamplerKind k = [] {
    SamplerKind s;
    s.name = "full_factorial";
    s.title = "full factorial";
    s.options = {"seed", "grid_levels"};
    s.without_points = "use grid_levels or levels";
    s.size = [](const SamplerSettings& o, const SamplerGrid& g, std::string* how) {
      *how = "the product of the variables' levels (sampler.grid_levels = " +
             std::to_string(o.grid_levels) +
             " for a range, or the length of variables[i].levels)";
      double points = 1.0;
      for (const int l : g.levels) points *= l > 0 ? l : o.grid_levels;
      return points;
    };
    s.points = [](const SamplerSettings& o, const SamplerGrid& g, std::vector<int>*) {
      std::vector<int> counts;
      for (const int l : g.levels) counts.push_back(l > 0 ? l : o.grid_levels);
      return FullFactorial(counts, g.endpoints);
    };
    return s;
  }();
  return k;
}

const SamplerKind& LatinHypercubeSampler() {
  static const SamplerKind k = [] {
    SamplerKind s;
    s.name = "lhs";
    s.title = "Latin hypercube";
    s.options = {"points", "seed", "maximin_candidates"};
    s.batch = true;
    s.size = PlainSize;
    s.check = [](const SamplerSettings& o) -> std::pair<std::string, std::string> {
      if (o.maximin_candidates > 1 && o.points > kMaxMaximinPoints)
        return {"maximin_candidates",
                "maximin needs every pair of points: at most " +
                    std::to_string(kMaxMaximinPoints) +
                    " points with maximin_candidates > 1 (sampler.points = " +
                    std::to_string(o.points) + "); use maximin_candidates: 1 for more points"};
      return {};
    };
    s.points = [](const SamplerSettings& o, const SamplerGrid& g, std::vector<int>*) {
      return LatinHypercube(g.dims(), o.points, o.seed, o.maximin_candidates);
    };
    return s;
  }();
  return k;
}

const SamplerKind& SobolSampler() {
  static const SamplerKind k = [] {
    SamplerKind s;
    s.name = "sobol";
    s.title = "Sobol' sequence, scrambled by default";
    s.options = {"points", "seed", "scramble"};
    s.max_dims = kSobolMaxDims;
    s.batch = true;
    s.size = PlainSize;
    s.points = [](const SamplerSettings& o, const SamplerGrid& g, std::vector<int>*) {
      return SobolPoints(g.dims(), o.points, o.scramble, o.seed);
    };
    return s;
  }();
  return k;
}

const SamplerKind& MorrisSampler() {
  static const SamplerKind k = [] {
    SamplerKind s;
    s.name = "morris";
    s.title = "Morris trajectories";
    s.options = {"points", "seed", "morris_levels"};
    s.size = BlockSize(1, "trajectories");
    s.points = [](const SamplerSettings& o, const SamplerGrid& g, std::vector<int>* changed) {
      return MorrisTrajectories(g.dims(), o.points, o.morris_levels, o.seed, changed);
    };
    return s;
  }();
  return k;
}

const SamplerKind& SaltelliSampler() {
  static const SamplerKind k = [] {
    SamplerKind s;
    s.name = "saltelli";
    s.title = "Saltelli's scheme";
    s.options = {"points", "seed", "scramble", "bootstrap"};
    s.max_dims = kSobolMaxDims / 2;  // its base rows are 2d-dimensional Sobol' points
    s.size = BlockSize(2, "base rows");
    s.points = [](const SamplerSettings& o, const SamplerGrid& g, std::vector<int>*) {
      return SaltelliDesign(g.dims(), o.points, o.scramble, o.seed);
    };
    return s;
  }();
  return k;
}

}  // namespace sampler_kinds
}  // namespace wedgeshift
