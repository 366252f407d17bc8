// The sampler registry (core/common/sampler_registry.h): every kind reachable by name and giving
// exactly the points of its algorithm in core/common/samplers.h, its size rule equal to the
// points it gives, the exact errors listing the registered kinds, and the study docs that
// must follow the kinds' option lists.
#include "core/common/sampler_registry.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// Three dimensions: a range (end points on a grid), a 3-level variable, a distribution.
SamplerGrid ThreeDims() {
  SamplerGrid g;
  g.levels = {0, 3, 0};
  g.endpoints = {true, false, false};
  return g;
}

TEST(SamplerRegistry, TheRegisteredKinds) {
  EXPECT_EQ(SamplerKindNames(),
            (std::vector<std::string>{"full_factorial", "lhs", "sobol", "morris", "saltelli"}));
  EXPECT_EQ(SamplerKindNames(/*batch_only=*/true), (std::vector<std::string>{"lhs", "sobol"}));
  for (const SamplerKind* k : SamplerKinds()) {
    EXPECT_TRUE(k->points && k->size) << k->name;
    EXPECT_FALSE(k->title.empty()) << k->name;
    EXPECT_EQ(FindSamplerKind(k->name), k);
    // Every option a kind reads is described, and a kind without points says what sizes it.
    for (const std::string& key : k->options) {
      bool described = false;
      for (const SamplerOption& o : SamplerOptions()) described = described || o.key == key;
      EXPECT_TRUE(described) << k->name << ": " << key;
    }
    EXPECT_EQ(k->Uses("points"), k->without_points.empty()) << k->name;
  }
  EXPECT_EQ(FindSamplerKind("grid"), nullptr);
}

// Every kind by name gives its algorithm's points, bit for bit, and as many as its size says.
TEST(SamplerRegistry, EveryKindGivesItsAlgorithmsPoints) {
  const SamplerGrid g = ThreeDims();
  SamplerSettings s;
  s.points = 6;
  s.seed = 11;
  s.grid_levels = 4;
  s.maximin_candidates = 3;
  const std::map<std::string, UnitPoints> direct = {
      {"full_factorial", FullFactorial({4, 3, 4}, g.endpoints)},
      {"lhs", LatinHypercube(3, 6, 11, 3)},
      {"sobol", SobolPoints(3, 6, true, 11)},
      {"morris", MorrisTrajectories(3, 6, 4, 11, nullptr)},
      {"saltelli", SaltelliDesign(3, 6, true, 11)}};
  for (const std::string& name : SamplerKindNames()) {
    s.kind = name;
    std::vector<int> changed;
    const UnitPoints u = SamplePoints(s, g, &changed);
    EXPECT_EQ(u, direct.at(name)) << name;
    std::string how = "sampler.points = 6";
    EXPECT_EQ(FindSamplerKind(name)->size(s, g, &how), static_cast<double>(u.size())) << name;
    EXPECT_EQ(changed.empty(), name != "morris") << name;
  }
  EXPECT_EQ(SpaceFillingBatch("lhs", 3, 6, 11), LatinHypercube(3, 6, 11, 1));
  EXPECT_EQ(SpaceFillingBatch("sobol", 3, 6, 11), SobolPoints(3, 6, true, 11));
}

TEST(SamplerRegistry, UnknownKindListsTheRegisteredOnes) {
  SamplerSettings s;
  s.kind = "grid";
  EXPECT_EQ(ErrorOf([&] { SamplePoints(s, ThreeDims()); }),
            "sampler kind 'grid': unknown; allowed: full_factorial, lhs, sobol, morris, saltelli");
  EXPECT_EQ(ErrorOf([] { SpaceFillingBatch("morris", 2, 4, 1); }),
            "sampler kind 'morris': not a space-filling batch kind; allowed: lhs, sobol");
  s.kind = "saltelli";
  s.points = 4;
  SamplerGrid wide;
  wide.levels.assign(11, 0);
  wide.endpoints.assign(11, false);
  EXPECT_EQ(ErrorOf([&] { SamplePoints(s, wide); }),
            "sampler saltelli supports at most 10 dimensions (11 given)");
}

TEST(SamplerRegistry, OptionRules) {
  for (const SamplerOption& o : SamplerOptions()) {
    EXPECT_TRUE(o.set) << o.key;
    EXPECT_FALSE(SamplerKindsUsing(o.key).empty()) << o.key << ": read by no kind";
  }
  const SamplerOption& levels = SamplerOptions()[4];
  ASSERT_EQ(levels.key, "morris_levels");
  EXPECT_EQ(levels.check(5), "must be even (Morris' step p/(2(p-1)))");
  EXPECT_EQ(levels.check(6), "");
  SamplerSettings s;
  s.kind = "lhs";
  s.points = kMaxMaximinPoints + 1;
  s.maximin_candidates = 2;
  EXPECT_EQ(FindSamplerKind("lhs")->check(s).first, "maximin_candidates");
  s.maximin_candidates = 1;
  EXPECT_EQ(FindSamplerKind("lhs")->check(s).first, "");
}

// data/studies/README.md (the study format's key list) follows the registry: the kinds in
// order, and each option's line "# <kinds that read it>: <doc>".
TEST(SamplerRegistry, StudyDocsFollowTheRegistry) {
  std::ifstream in(std::string(WEDGESHIFT_SOURCE_DIR) + "/data/studies/README.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  std::string kinds;
  for (const std::string& k : SamplerKindNames()) kinds += (kinds.empty() ? "" : " | ") + k;
  EXPECT_NE(doc.find("  kind: lhs           # " + kinds + "\n"), std::string::npos) << kinds;
  for (const SamplerOption& o : SamplerOptions()) {
    const std::string line = "# " + JoinList(SamplerKindsUsing(o.key)) + ": " + o.doc + "\n";
    const std::size_t at = doc.find(line);
    ASSERT_NE(at, std::string::npos) << "data/studies/README.md lacks: " << line;
    const std::size_t start = doc.rfind('\n', at) + 1;
    EXPECT_NE(doc.substr(start, at - start).find(o.key + ":"), std::string::npos) << line;
  }
}

}  // namespace
}  // namespace wedgeshift
