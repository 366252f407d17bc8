#pragma once
// What a simulation returns: sampled signals, scalar metrics, solver counters and the events.
#include <string>
#include <vector>

#include "core/sim/cvode_integrator.h"
#include "core/sim/model_event.h"

namespace wedgeshift {

// Unit-suffixed columns (time_s first), one row per sample.
struct Trajectory {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  // Index of a column; throws InputError listing the columns when absent.
  int Column(const std::string& name) const;
  std::vector<double> Series(const std::string& name) const;
  // Mean of a column over the samples with t0 <= time_s <= t1; NaN when none.
  double MeanOver(const std::string& name, double t0, double t1) const;
};

// Dotted, unit-suffixed keys ("clutch.CB26.friction_work_J"); metrics.json nests on the dots.
struct Metric {
  std::string key;
  double value;
};

struct SimResult {
  std::string scenario;
  Trajectory trajectory;
  std::vector<Metric> metrics;
  SolverStats stats;
  std::vector<ModelEvent> events;
  double wall_time_s = 0.0;
  double MetricValue(const std::string& key) const;  // throws InputError when absent
};

}  // namespace wedgeshift
