#pragma once
// The one place that knows the scenario kinds (issue 19): `kind` → the model that implements
// core/sim/model.h. A new kind is its model class and one row in model_factory.cc.
#include <memory>
#include <string>
#include <vector>

#include "core/sim/model.h"
#include "core/sim/scenario.h"

namespace wedgeshift {

// The model of sc.kind, built on sc's config section (it points into `sc`: keep sc alive and
// unmoved while the model lives). Throws InputError for an unknown kind (naming the allowed
// ones) and whatever the model's constructor throws for an inconsistent config.
std::unique_ptr<Model> MakeModel(const Scenario& sc);

// The kinds MakeModel builds, in the order errors list them; with_sensitivities: only those
// whose model has parametric sensitivities (Model::sensitivity_system()).
std::vector<std::string> ModelKinds(bool with_sensitivities = false);

}  // namespace wedgeshift
