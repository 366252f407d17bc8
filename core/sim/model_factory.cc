#include "core/sim/model_factory.h"

#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "core/driveline/driveline_model.h"
#include "core/sim/bench_model.h"
#include "core/sim/powertrain_model.h"

namespace wedgeshift {
namespace {

struct Kind {
  const char* name;
  bool sensitivities;  // its model's sensitivity_system() is not null
  std::unique_ptr<Model> (*make)(const Scenario&);
};

// One row per scenario kind.
const Kind kKinds[] = {
    {"bench", true, [](const Scenario& sc) -> std::unique_ptr<Model> {
       return std::make_unique<BenchModel>(sc.bench);
     }},
    {"powertrain", true, [](const Scenario& sc) -> std::unique_ptr<Model> {
       return std::make_unique<PowertrainModel>(sc.powertrain);
     }},
    {"driveline", false, [](const Scenario& sc) -> std::unique_ptr<Model> {
       return std::make_unique<DrivelineModel>(sc.driveline);
     }},
};

}  // namespace

std::vector<std::string> ModelKinds(bool with_sensitivities) {
  std::vector<std::string> names;
  for (const Kind& k : kKinds)
    if (k.sensitivities || !with_sensitivities) names.push_back(k.name);
  return names;
}

std::unique_ptr<Model> MakeModel(const Scenario& sc) {
  for (const Kind& k : kKinds)
    if (sc.kind == k.name) return k.make(sc);
  throw InputError("kind: '" + sc.kind + "' is not a model; allowed: " + JoinList(ModelKinds()));
}

}  // namespace wedgeshift
