#include "app/cli/gradient_command.h"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/overrides.h"
#include "io/output_files.h"
#include "io/scenario_file.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "core/sim/gradient.h"

namespace wedgeshift {
namespace {

struct GradientArgs {
  std::string scenario;
  std::vector<std::string> wrt, metrics, sets;
  std::vector<double> fd_steps;
  double max_memory_GB = 2.0;
  bool json = false;
};

std::string Num(double v) {
  std::ostringstream o;
  o << std::setprecision(10) << v;
  return o.str();
}


// The flags' own errors name the flag, before the scenario is read (issue 21 §4).
void CheckFlags(const GradientArgs& args) {
  for (const std::string& w : args.wrt)
    if (w.find_first_not_of(" \t") == std::string::npos)
      throw InputError("--wrt: an empty parameter name; give dotted names such as "
                       "bench.actuator.alpha_deg (see `wedgeshift params SCENARIO`)");
  for (double h : args.fd_steps)
    if (!(h > 0.0 && h <= 0.5))
      throw InputError("--fd-steps: " + FormatNumber(h) +
                       " is not a relative step; allowed: (0, 0.5], e.g. 1e-3,1e-5");
  if (!(args.max_memory_GB > 0.0))
    throw InputError("--max-memory-GB: " + FormatNumber(args.max_memory_GB) + " must be > 0");
}

int Run(const GradientArgs& args, std::ostream& out) {
  CheckFlags(args);
  Scenario sc;
  LoadScenarioFile(args.scenario, &sc, Overrides::Parse(args.sets));
  GradientRequest rq;
  rq.wrt = args.wrt;
  rq.metrics = args.metrics;
  rq.max_stored_bytes = args.max_memory_GB * (1 << 30);
  GradientResult g;
  try {
    g = ComputeGradient(sc, rq);
  } catch (const InputError& e) {
    throw InputError(args.scenario + ": " + e.what());
  }
  std::vector<std::string> names;
  for (const MetricGradient& m : g.metrics) names.push_back(m.name);
  std::vector<std::vector<std::vector<double>>> fd;  // [step][metric][param]
  for (double h : args.fd_steps) fd.push_back(FiniteDifferenceGradient(sc, args.wrt, names, h));
  const int np = static_cast<int>(args.wrt.size());
  if (args.json) {
    nlohmann::json j;
    j["scenario"] = sc.name;
    j["parameters"] = nlohmann::json::array();
    for (int k = 0; k < np; ++k)
      j["parameters"].push_back({{"path", args.wrt[k]},
                                 {"value", g.parameter_values[k]},
                                 {"unit", g.parameters[k].unit}});
    j["metrics"] = nlohmann::json::array();
    for (std::size_t i = 0; i < g.metrics.size(); ++i) {
      const MetricGradient& m = g.metrics[i];
      nlohmann::json e{{"name", m.name}, {"value", JsonNumber(m.value)},
                       {"differentiable", m.differentiable}};
      if (m.differentiable) {
        nlohmann::json grad = nlohmann::json::object();
        for (int k = 0; k < np; ++k) grad[args.wrt[k]] = JsonNumber(m.gradient[k]);
        e["gradient"] = grad;
      } else {
        e["note"] = m.note;
      }
      if (!fd.empty()) {
        nlohmann::json steps = nlohmann::json::array();
        for (std::size_t s = 0; s < fd.size(); ++s) {
          nlohmann::json row = nlohmann::json::object();
          for (int k = 0; k < np; ++k) row[args.wrt[k]] = JsonNumber(fd[s][i][k]);
          steps.push_back({{"relative_step", args.fd_steps[s]}, {"gradient", row}});
        }
        e["finite_differences"] = steps;
      }
      j["metrics"].push_back(e);
    }
    j["solver"] = {{"steps", g.stats.solver.steps},
                   {"events", g.stats.solver.events},
                   {"sensitivity_rhs_evals", g.stats.sens_rhs_evals},
                   {"jumps", g.stats.jumps},
                   {"tangential_events", g.stats.tangential_events},
                   {"wall_time_s", g.wall_time_s}};
    j["unread_parameters"] = g.unread;
    out << j.dump(2) << "\n";
    return 0;
  }
  out << sc.name << ": gradient of " << g.metrics.size() << " metrics with respect to " << np
      << " parameters (one sensitivity run, " << g.stats.solver.steps << " steps, "
      << g.stats.solver.events << " events, " << std::setprecision(3) << g.wall_time_s * 1e3
      << " ms)\n";
  for (std::size_t i = 0; i < g.metrics.size(); ++i) {
    const MetricGradient& m = g.metrics[i];
    out << m.name << " = " << Num(m.value) << "\n";
    if (!m.differentiable) {
      out << "  " << m.note << "\n";
      continue;
    }
    for (int k = 0; k < np; ++k) {
      const std::string unit = g.parameters[k].unit;
      out << "  d/d " << args.wrt[k] << " = " << Num(m.gradient[k])
          << (unit.empty() ? "" : " per " + unit);
      for (std::size_t s = 0; s < fd.size(); ++s)
        out << (s == 0 ? "   FD(h=" : ", FD(h=") << args.fd_steps[s] << ") " << Num(fd[s][i][k]);
      out << "\n";
    }
  }
  for (const std::string& p : g.unread)
    out << "note: " << p << " was never read by the model's sensitivity evaluations: its "
        << "gradient is 0 (it does not act in this run, e.g. a phase that never started, or the "
        << "model does not carry its sensitivity: docs/gradients.md)\n";
  if (g.stats.tangential_events > 0)
    out << "warning: " << g.stats.tangential_events
        << " events crossed tangentially (g_x f = 0): their time derivative is undefined\n";
  return 0;
}

}  // namespace

std::function<int()> AddGradientCommand(CLI::App& app) {
  auto args = std::make_shared<GradientArgs>();
  CLI::App* sub = app.add_subcommand(
      "gradient", "Exact gradients of a scenario's metrics with respect to parameters by dotted "
                  "name (CVODES forward sensitivities through every event)");
  sub->add_option("SCENARIO", args->scenario, "scenario YAML file (kind: bench or powertrain)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--wrt", args->wrt,
                  "parameters by dotted name, comma-separated, e.g. "
                  "bench.actuator.alpha_deg,bench.current.time_s[1] (see `params`)")
      ->required()
      ->delimiter(',');
  sub->add_option("--metrics", args->metrics,
                  "metrics, comma-separated: final.<signal>, <signal>@<time_s>, max.<signal>, "
                  "min.<signal>, event.<what>.time_s, events.count, a final energy such as "
                  "clutch.friction_work_J, or a shift metric such as shift.shift_time_s, "
                  "shift.jerk_rms_m_s3 (default: a list for the scenario kind)")
      ->delimiter(',');
  sub->add_option("--set", args->sets, "override a parameter, e.g. --set bench.actuator.n=150");
  sub->add_option("--fd-steps", args->fd_steps,
                  "also print central finite differences at these relative steps, "
                  "comma-separated (e.g. 1e-3,1e-5)")
      ->delimiter(',');
  sub->add_option("--max-memory-GB", args->max_memory_GB,
                  "memory the sensitivity run may hold for its sample rows, checked before it "
                  "starts (rows = t_end_s x sample_rate_Hz; default 2 GiB)");
  sub->add_flag("--json", args->json, "print JSON instead of text");
  return [sub, args]() -> int {
    if (!*sub) return -1;
    return Run(*args, std::cout);
  };
}

}  // namespace wedgeshift
