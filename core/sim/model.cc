#include "core/sim/model.h"

#include <stdexcept>

#include "core/common/error.h"
#include "core/shift/shift_metrics_t.h"

namespace wedgeshift {

void Model::Signals(double t, const double* x, std::vector<double>* values,
                    std::vector<double>* /*xdot*/) const {
  *values = Signals(t, x);
}

void Model::Signals(double, const SensAD*, std::vector<SensAD>*, std::vector<SensAD>*) const {
  throw SimulationError("this model has no parametric sensitivities (no SensAD signal row)");
}

void Model::RestoreRunState(const ModelRunState&) {
  throw std::invalid_argument("this model saves no run state (Model::SaveRunState)");
}

std::vector<shift_metrics_t::MetricT<SensAD>> Model::WindowMetricsAD(
    const std::vector<std::string>&, const std::vector<std::vector<SensAD>>&,
    const std::vector<const double*>&, double) const {
  return {};
}

}  // namespace wedgeshift
