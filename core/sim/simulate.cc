#include "core/sim/simulate.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>

#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "core/sim/cvode_integrator.h"
#include "core/sim/model_factory.h"

namespace wedgeshift {
namespace simulate_detail {

// The rows the shift metrics need (simulate.h): the last two samples before the command, then
// every sample up to command + time_limit + after_lock.
class ShiftWindow {
 public:
  ShiftWindow(double t_cmd, double t_cap) : t_cmd_(t_cmd), t_cap_(t_cap) {}
  void Add(const std::vector<double>& row) {
    const double t = row[0];
    if (t < t_cmd_) {
      before_.push_back(row);
      if (before_.size() > 2) before_.pop_front();
    } else if (t <= t_cap_) {
      rows_.emplace_back(row.begin(), row.end());
    }
  }
  Trajectory Take(const std::vector<std::string>& columns) {
    Trajectory tr;
    tr.columns = columns;
    tr.rows.assign(before_.begin(), before_.end());
    tr.rows.insert(tr.rows.end(), std::make_move_iterator(rows_.begin()),
                   std::make_move_iterator(rows_.end()));
    return tr;
  }

 private:
  double t_cmd_, t_cap_;
  std::deque<std::vector<double>> before_;
  std::vector<std::vector<double>> rows_;
};

// max / min / final of every signal column (metrics.json "max", "min", "final"), one row at a
// time. std::min / std::max as before: a NaN sample leaves the extremes as they were.
class SignalExtremes {
 public:
  // `is_final`: the row may be the final one (false for a row at an event, EventRowTap: in
  // the extremes, while the last output row stays the final).
  void Add(const std::vector<double>& r, bool is_final = true) {
    if (lo_.empty()) {
      lo_.assign(r.size(), std::numeric_limits<double>::infinity());
      hi_.assign(r.size(), -std::numeric_limits<double>::infinity());
    }
    for (std::size_t c = 1; c < r.size(); ++c) {
      lo_[c] = std::min(lo_[c], r[c]);
      hi_[c] = std::max(hi_[c], r[c]);
    }
    if (is_final || last_.empty()) last_ = r;
  }
  void Metrics(const std::vector<std::string>& columns, std::vector<Metric>* m) const {
    if (lo_.empty()) return;
    for (std::size_t c = 1; c < columns.size(); ++c) {
      m->push_back({"max." + columns[c], hi_[c]});
      m->push_back({"min." + columns[c], lo_[c]});
      m->push_back({"final." + columns[c], last_[c]});
    }
  }

 private:
  std::vector<double> lo_, hi_, last_;
};

}  // namespace simulate_detail

using simulate_detail::ShiftWindow;
using simulate_detail::SignalExtremes;

struct RunSnapshot::Data {
  IntegratorSnapshot integrator;
  std::shared_ptr<const ModelRunState> model;
  SignalExtremes extremes;
  ShiftWindow shift_rows;
  bool has_rows = false;
  std::vector<std::vector<double>> rows;
  double t_last = 0.0;
  double wall_time_s = 0.0;
  // What a run from it must share (RunSnapshot's checks).
  std::vector<std::string> columns;
  std::vector<double> x0;
  double t_end = 0.0, sample_rate = 0.0;
  SolverOptions solver;
  MetricWindow window;
};

RunSnapshot::RunSnapshot(std::unique_ptr<Data> data) : data_(std::move(data)) {}
RunSnapshot::~RunSnapshot() = default;
double RunSnapshot::time_s() const { return data_->integrator.at.t; }
double RunSnapshot::wall_time_s() const { return data_->wall_time_s; }
bool RunSnapshot::has_rows() const { return data_->has_rows; }

namespace {

// Bytes of one stored row: the doubles plus the vector and the heap block that hold them.
double RowBytes(std::size_t columns) { return 8.0 * static_cast<double>(columns) + 40.0; }

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

bool SameSolver(const SolverOptions& a, const SolverOptions& b) {
  return a.rtol == b.rtol && a.atol == b.atol && a.max_step == b.max_step &&
         a.initial_step == b.initial_step && a.max_steps == b.max_steps &&
         a.max_order == b.max_order && a.restart_at_kinks == b.restart_at_kinks;
}

// What Simulate can check of a run from a snapshot (RunSnapshot): the rest is the caller's.
void CheckFits(const RunSnapshot::Data& d, const Scenario& sc, const SimulateOptions& opt,
               const std::vector<std::string>& columns, const std::vector<double>& x0,
               const MetricWindow& w) {
  const auto differs = [&](const std::string& what) {
    throw std::invalid_argument("scenario '" + sc.name + "' does not fit the saved run: its " +
                                what + " differs");
  };
  if (d.columns != columns) differs("signal columns (model structure)");
  if (!SameBits(d.x0, x0)) differs("initial state x(0)");
  if (d.t_end != sc.t_end) differs("t_end_s");
  if (d.sample_rate != sc.sample_rate) differs("sample_rate_Hz");
  if (!SameSolver(d.solver, sc.solver)) differs("solver section");
  if (d.window.active != w.active || d.window.t_begin != w.t_begin || d.window.t_cap != w.t_cap)
    differs("metric window (shift command, time_limit_s)");
  if ((opt.keep_rows || opt.sink) && !d.has_rows)
    throw std::invalid_argument("a run from a snapshot without rows cannot keep or stream rows");
}

// The model's OdeSystem, with a tap on its switches (issue 20 §4): at every root where the
// model records an event (a lock, a break-away, a phase start, ...; a root that switches
// nothing a user sees is an internal stop), the signal rows just before and just after the
// switch go to the metric window and the extremes, not to the trajectory, which stays on the
// output grid. An extremum on an event (a plastic lock steps ω_out, so the shaft torque steps
// there) is then the value at the event at any output rate, not the nearest sample's. The
// gradient path adds the same two rows (core/sim/gradient.cc), so its values equal the plain
// run's.
class EventRowTap : public OdeSystem {
 public:
  using RowFn = std::function<void(double t, const std::vector<double>& row, bool before_switch)>;
  EventRowTap(Model& model, RowFn add) : model_(model), in_(model.ode()), add_(std::move(add)) {}
  int size() const override { return in_.size(); }
  int num_quadratures() const override { return in_.num_quadratures(); }
  void Rhs(double t, const double* x, double* xdot) override { in_.Rhs(t, x, xdot); }
  void Jacobian(double t, const double* x, double* J) override { in_.Jacobian(t, x, J); }
  void StateScales(double* scale) const override { in_.StateScales(scale); }
  int num_roots() const override { return in_.num_roots(); }
  void Roots(double t, const double* x, double* g) override { in_.Roots(t, x, g); }
  bool OnRoots(double t, double* x, const int* dirs) override {
    const std::size_t events = model_.events().size();
    const std::vector<double> before = model_.Signals(t, x);  // in the mode before the switch
    const bool changed = in_.OnRoots(t, x, dirs);
    if (model_.events().size() > events) {
      add_(t, before, true);
      add_(t, model_.Signals(t, x), false);
    }
    return changed;
  }
  void OnBreakpoint(double t, const double* x) override { in_.OnBreakpoint(t, x); }
  bool InputsContinuousInTime() const override { return in_.InputsContinuousInTime(); }
  // A signal's extremum (a monitor root): its row, twice as at an event (the rows of one
  // instant, before and after a switch that changes nothing), so the metrics read it as a
  // row whose time moves with the parameters (shift_metrics_t.h IsEventRow).
  int first_monitor_root() const override { return in_.first_monitor_root(); }
  void OnMonitorRoot(double t, const double* x) override {
    in_.OnMonitorRoot(t, x);
    const std::vector<double> row = model_.Signals(t, x);
    add_(t, row, true);
    add_(t, row, false);
  }

 private:
  Model& model_;
  OdeSystem& in_;
  RowFn add_;
};

void SolverMetrics(const SolverStats& s, std::vector<Metric>* m) {
  m->push_back({"solver.steps", double(s.steps)});
  m->push_back({"solver.rhs_evals", double(s.rhs_evals)});
  m->push_back({"solver.jac_evals", double(s.jac_evals)});
  m->push_back({"solver.root_evals", double(s.root_evals)});
  m->push_back({"solver.nonlinear_iters", double(s.nonlinear_iters)});
  m->push_back({"solver.error_test_failures", double(s.error_test_failures)});
  m->push_back({"solver.convergence_failures", double(s.convergence_failures)});
  m->push_back({"solver.events", double(s.events)});
  m->push_back({"solver.restarts", double(s.restarts)});
  m->push_back({"solver.continued", double(s.continued)});  // switches with no restart
}

// Up front: rows the run will hold against options.max_stored_bytes.
void CheckMemory(const Scenario& sc, const SimulateOptions& opt, std::size_t columns,
                 const MetricWindow& w) {
  const double rows_all = sc.t_end * sc.sample_rate + 1.0;
  double rows = opt.keep_rows ? rows_all : 0.0;
  const double span = std::min(sc.t_end, w.t_cap) - w.t_begin;
  const double rows_window = span > 0 ? span * sc.sample_rate + 3.0 : 0.0;
  rows += std::min(rows_window, rows_all);
  const double bytes = rows * RowBytes(columns);
  if (bytes <= static_cast<double>(opt.max_stored_bytes)) return;
  const std::string limit = FormatRounded(static_cast<double>(opt.max_stored_bytes) / (1 << 30)) + " GiB";
  if (opt.keep_rows)
    throw InputError("t_end_s = " + FormatRounded(sc.t_end) + " s at sample_rate_Hz = " +
                     FormatRounded(sc.sample_rate) + " is " + FormatRounded(rows_all) + " rows of " +
                     std::to_string(columns) + " columns, about " + FormatRounded(bytes / (1 << 30)) +
                     " GiB, more than the " + limit +
                     " a run may keep in memory; lower sample_rate_Hz or t_end_s, or stream the "
                     "rows (SimulateOptions::keep_rows = false; `simulate` streams)");
  throw InputError(w.what + " at sample_rate_Hz = " + FormatRounded(sc.sample_rate) + " is " +
                   FormatRounded(rows_window) + " rows, about " + FormatRounded(bytes / (1 << 30)) +
                   " GiB, more than the " + limit +
                   " a run may keep in memory; lower sample_rate_Hz or " + w.key_to_lower);
}

// One run of any model (core/sim/model.h): integrate, sample, and the metrics.
SimulateOutcome Run(Model& model, const Scenario& sc, const SimulateOptions& opt) {
  const MetricWindow span = model.metric_window();
  SimulateOutcome out;
  SimResult& r = out.result;
  r.scenario = sc.name;
  r.trajectory.columns = model.SignalNames();
  const std::vector<std::string>& columns = r.trajectory.columns;
  CheckMemory(sc, opt, columns.size(), span);
  std::vector<double> x = model.InitialState();
  // A run from a snapshot: the model and the accumulators as they were at its root.
  const RunSnapshot::Data* from = opt.resume ? &opt.resume->data() : nullptr;
  if (from) {
    CheckFits(*from, sc, opt, columns, x, span);
    model.RestoreRunState(*from->model);
  }
  SignalExtremes extremes = from ? from->extremes : SignalExtremes{};
  ShiftWindow shift_rows = from ? from->shift_rows : ShiftWindow(span.t_begin, span.t_cap);
  if (opt.keep_rows) {
    if (from) r.trajectory.rows = from->rows;
    r.trajectory.rows.reserve(static_cast<std::size_t>(
        std::min(sc.t_end * sc.sample_rate + 2.0, 1e6)));
  }
  double t_last = from ? from->t_last : 0.0;
  const auto start = std::chrono::steady_clock::now();
  IntegrateCheckpoint checkpoint;
  checkpoint.resume = from ? &from->integrator : nullptr;
  if (opt.save_snapshot) {
    *opt.save_snapshot = nullptr;
    const std::vector<double> x0 = x;
    checkpoint.save_here = [&model](double t, const int* dirs) {
      return model.IsSnapshotRoot(t, dirs);
    };
    checkpoint.saved = [&, x0](IntegratorSnapshot&& at) {
      std::shared_ptr<const ModelRunState> state = model.SaveRunState();
      if (!state) return;  // this model cannot be saved: no snapshot
      auto d = std::make_unique<RunSnapshot::Data>(RunSnapshot::Data{
          std::move(at), std::move(state), extremes, shift_rows, opt.keep_rows,
          opt.keep_rows ? r.trajectory.rows : std::vector<std::vector<double>>{}, t_last,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
          columns, x0, sc.t_end, sc.sample_rate, sc.solver, span});
      *opt.save_snapshot = std::make_shared<const RunSnapshot>(std::move(d));
    };
  }
  try {
    if (opt.sink) {
      opt.sink->Begin(columns);
      if (from)
        for (const std::vector<double>& row : from->rows) opt.sink->Row(row);
    }
    EventRowTap ode(model, [&](double t, const std::vector<double>& row, bool before_switch) {
      extremes.Add(row, /*is_final=*/false);
      // The state before the switch that opens the window (the shift command) is the state
      // before the shift: not a row of the window.
      if (!(before_switch && t <= span.t_begin)) shift_rows.Add(row);
    });
    Integrate(ode, 0.0, sc.t_end, x, sc.solver, 1.0 / sc.sample_rate, model.Breakpoints(),
              [&](double t, const double* y) {
                std::vector<double> row = model.Signals(t, y);
                t_last = t;
                extremes.Add(row);
                shift_rows.Add(row);
                if (opt.sink) opt.sink->Row(row);
                // Exactly sized (Signals() reserves room for any model): 4× less memory.
                if (opt.keep_rows) r.trajectory.rows.emplace_back(row.begin(), row.end());
              },
              &r.stats, checkpoint);
  } catch (const std::bad_alloc&) {
    out.error = "out of memory at t = " + FormatRounded(t_last) + " s (" +
                std::to_string(r.trajectory.rows.size()) +
                " rows kept); lower sample_rate_Hz or t_end_s";
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.events = model.events();
  r.metrics = model.FinalMetrics(x.data());
  r.metrics.push_back({"completed", out.ok() ? 1.0 : 0.0});
  r.metrics.push_back({"wall_time_s", r.wall_time_s});
  extremes.Metrics(columns, &r.metrics);
  SolverMetrics(r.stats, &r.metrics);
  std::string cut;
  model.AppendWindowMetrics(shift_rows.Take(columns), sc.t_end, &r.metrics, &cut);
  if (!cut.empty() && out.ok()) out.error = cut;
  return out;
}

}  // namespace

SimulateOutcome Simulate(const Scenario& sc) { return Simulate(sc, SimulateOptions{}); }

SimulateOutcome Simulate(const Scenario& sc, const SimulateOptions& opt) {
  const std::unique_ptr<Model> model = MakeModel(sc);
  model->CheckRun(sc.t_end);
  return Run(*model, sc, opt);
}

}  // namespace wedgeshift
