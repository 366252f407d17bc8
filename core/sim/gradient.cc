#include "core/sim/gradient.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <cstring>
#include <limits>
#include <memory>
#include <sstream>

#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "core/common/parameter_seed.h"
#include "core/shift/shift_metrics_t.h"
#include "core/sim/model_factory.h"
#include "core/sim/simulate.h"

namespace wedgeshift {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A parsed metric name (gradient.h lists the grammar).
struct Spec {
  enum Kind { kFinal, kAt, kMax, kMin, kEventTime, kCount, kState, kShift } kind = kFinal;
  std::string name, signal, what;
  int column = -1;
  int index = 0;         // k-th event
  double time = 0.0;     // kAt
  int state = -1;        // kState
};

int ColumnOf(const std::vector<std::string>& cols, const std::string& s, const std::string& metric) {
  for (std::size_t c = 1; c < cols.size(); ++c)
    if (cols[c] == s) return static_cast<int>(c);
  std::vector<std::string> names(cols.begin() + 1, cols.end());
  throw InputError("--metrics " + metric + ": no signal '" + s + "'" + DidYouMean(s, names) +
                   "; signals: " + JoinList(names));
}

Spec Parse(const std::string& m, const std::vector<std::string>& cols,
           const std::vector<std::pair<std::string, int>>& states) {
  Spec s;
  s.name = m;
  for (const auto& st : states)
    if (st.first == m) {
      s.kind = Spec::kState;
      s.state = st.second;
      return s;
    }
  if (m == "events.count") {
    s.kind = Spec::kCount;
    return s;
  }
  auto starts = [&](const char* p) { return m.rfind(p, 0) == 0; };
  if (starts("shift.")) {  // a shift metric (core/shift/shift_metrics.h), checked after the run
    s.kind = Spec::kShift;
    return s;
  }
  if (starts("final.")) {
    s.kind = Spec::kFinal;
    s.column = ColumnOf(cols, m.substr(6), m);
    return s;
  }
  if (starts("max.") || starts("min.")) {
    s.kind = starts("max.") ? Spec::kMax : Spec::kMin;
    s.column = ColumnOf(cols, m.substr(4), m);
    return s;
  }
  if (starts("event.")) {
    const std::string rest = m.substr(6);
    const std::string suffix = ".time_s";
    if (rest.size() <= suffix.size() || rest.compare(rest.size() - suffix.size(), suffix.size(), suffix) != 0)
      throw InputError("--metrics " + m + ": an event metric is event.<what>.time_s or "
                       "event.<what>[k].time_s (e.g. event.contact.time_s)");
    std::string what = rest.substr(0, rest.size() - suffix.size());
    s.kind = Spec::kEventTime;
    const std::size_t lb = what.rfind('[');
    if (lb != std::string::npos && what.back() == ']') {
      std::size_t k = 0;
      if (!ParseIndex(what.substr(lb + 1, what.size() - lb - 2), &k))
        throw InputError("--metrics " + m + ": [k] must be a non-negative integer");
      s.index = static_cast<int>(k);
      what = what.substr(0, lb);
    }
    s.what = what;
    return s;
  }
  const std::size_t at = m.find('@');
  if (at != std::string::npos) {
    s.kind = Spec::kAt;
    s.column = ColumnOf(cols, m.substr(0, at), m);
    try {
      std::size_t used = 0;
      s.time = std::stod(m.substr(at + 1), &used);
      if (used != m.size() - at - 1) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw InputError("--metrics " + m + ": the time after @ must be a number in s");
    }
    return s;
  }
  std::vector<std::string> allowed = {"final.<signal>", "<signal>@<time_s>", "max.<signal>",
                                      "min.<signal>", "event.<what>.time_s", "events.count",
                                      "shift.<metric> (powertrain shifts)"};
  for (const auto& st : states) allowed.push_back(st.first);
  throw InputError("--metrics " + m + ": not a metric; allowed: " + JoinList(allowed));
}

// The sampled peak is differentiable where its sample stands out from its neighbours (a peak
// flat over samples, e.g. a force plateau, moves between samples under any perturbation).
// Rows at the same time (the two rows of an event) are one instant, not neighbours
// (shift_metrics_t::Neighbours).
bool PeakIsUnique(const std::vector<double>& t, const std::vector<double>& v, std::size_t i,
                  bool max) {
  const double peak = v[i];
  const double tol = 1e-7 * std::max(std::abs(peak), 1e-12);
  for (std::size_t j : shift_metrics_t::Neighbours(t, i)) {
    if (j >= v.size()) continue;  // none on that side
    const double gap = max ? peak - v[j] : v[j] - peak;
    if (gap <= tol) return false;
  }
  return true;
}

struct EventRecord {
  ModelEvent event;
  std::vector<double> dtau;  // SI
};

// The sample rows of a sensitivity run in two flat arrays (values[row · ncol + c], and
// gradients[row · gwidth + slot · np + k] where the row kept them), reserved for the run's
// rows: one vector per row was a malloc per sample and, freed at the end of every call, made
// glibc trim the heap and the next call page-fault it back in.
struct RowStore {
  std::size_t ncol = 0, gwidth = 0;
  std::vector<double> values, grads;
  std::vector<char> has_grad;
  std::size_t rows() const { return has_grad.size(); }
  void Reserve(std::size_t n) {
    values.reserve(n * ncol);
    grads.reserve(n * gwidth);
    has_grad.reserve(n);
  }
  void AddRow() {
    values.resize(values.size() + ncol, 0.0);
    grads.resize(grads.size() + gwidth, 0.0);
    has_grad.push_back(0);
  }
  double* V(std::size_t r) { return values.data() + r * ncol; }
  const double* V(std::size_t r) const { return values.data() + r * ncol; }
  double* G(std::size_t r) { return grads.data() + r * gwidth; }
  const double* G(std::size_t r) const { return grads.data() + r * gwidth; }
};

// The window metrics with their gradients (core/sim/model.h), from the window's rows with
// their signal gradients, all SI.
std::vector<shift_metrics_t::MetricT<SensAD>> WindowMetricGradients(
    const Model& model, double t_end, const std::vector<std::string>& cols, const RowStore& rows,
    const std::vector<int>& slot, const std::vector<std::size_t>& window,
    const std::vector<const double*>& addr) {
  const int np = static_cast<int>(addr.size());
  // Only the columns the window metrics read (a third of the signals), built without
  // temporaries: this runs over every row of the window.
  const std::vector<std::string> keep = model.WindowMetricColumns();
  std::vector<std::string> sub_cols;
  std::vector<std::size_t> sub_index;
  for (std::size_t c = 0; c < cols.size(); ++c)
    if (std::find(keep.begin(), keep.end(), cols[c]) != keep.end()) {
      sub_cols.push_back(cols[c]);
      sub_index.push_back(c);
    }
  // Column-major (one vector per kept column), so the metrics read each column in place. The
  // columns are a few MB of SensAD (a SensAD is 33 doubles of capacity); allocating and freeing
  // them in every call made glibc trim the heap and the next call page-fault it back in, so
  // each thread keeps its buffer (capacity only; cleared here).
  static thread_local std::vector<std::vector<SensAD>> series;
  series.resize(sub_index.size());
  for (std::size_t j = 0; j < sub_index.size(); ++j) {
    const std::size_t c = sub_index[j];
    std::vector<SensAD>& col = series[j];
    col.clear();
    col.reserve(window.size());
    for (std::size_t r : window) {
      col.emplace_back(rows.V(r)[c], SensDerivVector::Zero(np));
      if (rows.has_grad[r] && slot[c] >= 0)
        for (int k = 0; k < np; ++k) col.back().derivatives()(k) = rows.G(r)[slot[c] * np + k];
    }
  }
  return model.WindowMetricsAD(sub_cols, series, addr, t_end);
}

}  // namespace

struct GradientSnapshot::Data {
  SensitivitySnapshot integ;
  std::shared_ptr<const ModelRunState> model;
  // RunSensitivities' accumulators at the root.
  RowStore rows;
  std::vector<double> times;
  std::vector<char> event_row;
  std::vector<double> peak_value;
  std::vector<std::size_t> window, before;
  std::vector<EventRecord> events;
  std::size_t seen_events = 0, events_before_switch = 0;
  // What a run from it must share.
  std::vector<std::string> cols, wrt;
  std::vector<int> slot;
  std::vector<double> x0;
  double t_end = 0.0, sample_rate = 0.0;
  SolverOptions solver;
  bool window_active = false;
  double t_begin = 0.0, t_cap = 0.0;
};

GradientSnapshot::GradientSnapshot(std::unique_ptr<Data> data) : data_(std::move(data)) {}
GradientSnapshot::~GradientSnapshot() = default;
double GradientSnapshot::time_s() const { return data_->integ.at.t; }

namespace {

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void RunSensitivities(Model& model, SensitivitySystem& system, const Scenario& sc,
                      GradientResult* out, const std::vector<Spec>& specs, bool keep_rows,
                      double max_stored_bytes,
                      std::shared_ptr<const GradientSnapshot>* save_snapshot,
                      const GradientSnapshot* resume_from) {
  if ((save_snapshot || resume_from) && keep_rows)
    throw std::invalid_argument("gradient: a snapshot run keeps no signal gradients");
  const std::vector<ParameterRef>& refs = out->parameters;
  const int np = static_cast<int>(refs.size());
  std::vector<const double*> addr;
  std::vector<double> scale;
  for (const ParameterRef& r : refs) {
    addr.push_back(r.value);
    scale.push_back(r.knot_time ? std::max(std::abs(*r.value), 1e-3) : std::abs(*r.value));
  }
  const std::vector<std::string> cols = model.SignalNames();
  out->trajectory.columns = cols;
  const int n = system.size();
  // Signal gradients cost one AD evaluation per row: only at the rows a metric can use (a
  // requested sample time, the end, a new running peak), or every row when kept.
  std::vector<double> at_times;
  bool need_final = false;
  std::vector<int> peak_cols;  // +column for max, −column − 1 for min
  for (const Spec& s : specs) {
    if (s.kind == Spec::kAt) at_times.push_back(s.time);
    if (s.kind == Spec::kFinal) need_final = true;
    if (s.kind == Spec::kMax) peak_cols.push_back(s.column);
    if (s.kind == Spec::kMin) peak_cols.push_back(-s.column - 1);
  }
  std::vector<double> peak_value(peak_cols.size());
  // Which columns keep their gradient (slot[c] >= 0: at grads[row][slot[c] * np + k]): all of
  // them for keep_signal_gradients, else only those a metric reads (a few of the signals).
  std::vector<int> slot(cols.size(), -1);
  int nslots = 0;
  const auto keep_column = [&](std::size_t c) {
    if (slot[c] < 0) slot[c] = nslots++;
  };
  for (const Spec& s : specs)
    if (s.column >= 0) keep_column(static_cast<std::size_t>(s.column));
  // The window metrics' rows (the powertrain's shift), when a shift. metric is asked for.
  MetricWindow span;
  for (const Spec& s : specs)
    if (s.kind == Spec::kShift) span = model.metric_window();
  if (span.active) {
    const std::vector<std::string> keep = model.WindowMetricColumns();
    for (std::size_t c = 0; c < cols.size(); ++c)
      if (std::find(keep.begin(), keep.end(), cols[c]) != keep.end()) keep_column(c);
  }
  if (keep_rows) {
    for (std::size_t c = 0; c < cols.size(); ++c) slot[c] = static_cast<int>(c);
    nslots = static_cast<int>(cols.size());
  }
  // The window's rows (indices into the sample rows); before the command only the last two.
  std::vector<std::size_t> window, before;
  const double half_dt = 0.5 / sc.sample_rate;
  const double eps_end = 1e-12 * std::max(1.0, sc.t_end);
  // Rows whose gradient is needed whatever their values (the window, the end, a requested
  // sample time): their values come from the same AutoDiff row (no second, plain evaluation).
  auto row_needs_ad_at = [&](double t) {
    bool need = keep_rows || (need_final && t >= sc.t_end - eps_end);
    // Shift metrics read every window row and the last two rows before the command (taken
    // from the last few sample intervals before it; rows further back are dropped).
    if (span.active && t <= span.t_cap && t >= span.t_begin - 5.0 / sc.sample_rate) need = true;
    for (double ta : at_times) need = need || std::abs(t - ta) <= half_dt;
    return need;
  };
  // A new running peak of a max./min. metric (its row needs the gradient).
  auto row_is_new_peak = [&](const double* v, bool first) {
    bool need = false;
    for (std::size_t i = 0; i < peak_cols.size(); ++i) {
      const bool mx = peak_cols[i] >= 0;
      const double y = v[mx ? peak_cols[i] : -peak_cols[i] - 1];
      if (first || (mx ? y > peak_value[i] : y < peak_value[i])) {
        peak_value[i] = y;
        need = true;
      }
    }
    return need;
  };
  // Per row: the signal values (all) and, when needed, their gradients (SI).
  RowStore rows;
  rows.ncol = cols.size();
  rows.gwidth = static_cast<std::size_t>(nslots) * np;
  {
    // Up front, not a bad_alloc after minutes: every row holds its values and gradient slots.
    const double n_rows = sc.t_end * sc.sample_rate + 64.0;
    const double bytes = n_rows * 8.0 * static_cast<double>(rows.ncol + rows.gwidth);
    if (bytes > max_stored_bytes)
      throw InputError("t_end_s = " + FormatRounded(sc.t_end) + " s at sample_rate_Hz = " +
                       FormatRounded(sc.sample_rate) + " is " + FormatRounded(n_rows) + " sample rows of " +
                       std::to_string(rows.ncol) + " signals and " + std::to_string(rows.gwidth) +
                       " gradient slots, about " + FormatRounded(bytes / (1 << 30)) +
                       " GiB, above the limit of " + FormatRounded(max_stored_bytes / (1 << 30)) +
                       " GiB (--max-memory-GB); lower sample_rate_Hz or t_end_s");
  }
  rows.Reserve(static_cast<std::size_t>(sc.t_end * sc.sample_rate) + 64);
  std::vector<double> times;
  std::vector<SensAD> xa(n), y, y_xdot;  // y, y_xdot: kept across rows (their capacity)
  std::vector<double> v_plain, v_xdot;    // the same for the rows without gradients
  // A model's signal row and its names come from the same code (core/sim/signal_row.h): a
  // row of another width is a bug in the model, said so rather than read out of range.
  const auto check_width = [&](std::size_t width) {
    if (width != rows.ncol)
      throw SimulationError("gradient: the signal row has " + std::to_string(width) +
                            " columns, the names " + std::to_string(rows.ncol));
  };
  // The signal row on SensAD: its gradients into row r (and its values, when asked).
  // The signal row on SensAD at (t, x) with state derivatives S: gradients into g (gwidth
  // entries), values into v when given.
  auto signal_gradient = [&](double t, const double* x, const double* S, double* g, double* v) {
    for (int i = 0; i < n; ++i) {  // in place: no temporary SensAD per state
      xa[i].value() = x[i];
      SensDerivVector& dv = xa[i].derivatives();
      dv.resize(np);
      for (int k = 0; k < np; ++k) dv(k) = S[k * n + i];
    }
    ParameterSeedScope seeds(addr, 0, np);
    model.Signals(t, xa.data(), &y, &y_xdot);
    check_width(y.size());
    std::fill(g, g + rows.gwidth, 0.0);
    for (std::size_t c = 0; c < y.size(); ++c)
      if (slot[c] >= 0)
        for (int k = 0; k < np && k < y[c].derivatives().size(); ++k)
          g[slot[c] * np + k] = y[c].derivatives()(k);
    if (v)
      for (std::size_t c = 0; c < y.size(); ++c) v[c] = y[c].value();
  };
  auto row_gradient = [&](double t, const double* x, const double* S, std::size_t r,
                          bool values_too) {
    signal_gradient(t, x, S, rows.G(r), values_too ? rows.V(r) : nullptr);
    rows.has_grad[r] = 1;
  };
  std::vector<EventRecord> events;
  std::size_t seen_events = 0;
  std::vector<char> read;
  std::vector<double> x = model.InitialState();
  std::vector<double> S;
  const auto start = std::chrono::steady_clock::now();
  // Rows at the events (the plain run's EventRowTap, core/sim/simulate.cc): the signals just
  // before and just after each switch where the model records an event, in the metric window
  // and the extremes but not in the trajectory or at a requested time. Their time moves with
  // the parameters, so their gradient is the total one: the signals at x(τ±) with
  // D = S± + f± dτᵀ, plus ∂y/∂t · dτ (the explicit time dependence of the inputs, by a
  // one-sided difference in t at fixed x, on the side of the switch the row belongs to: an
  // input may have a corner exactly there, a phase's profile ending with its phase).
  std::vector<char> event_row;
  std::vector<double> y_hi, y_lo;
  auto event_gradient = [&](double t, const double* xs, const double* D,
                            const std::vector<double>& dtau, bool before_switch, double* g,
                            double* v) {
    signal_gradient(t, xs, D, g, v);
    const double h = 1e-7 * std::max(1.0, std::abs(t));
    const double t_hi = before_switch ? t : t + h, t_lo = before_switch ? t - h : t;
    model.Signals(t_hi, xs, &y_hi, &v_xdot);
    model.Signals(t_lo, xs, &y_lo, &v_xdot);
    for (std::size_t c = 0; c < cols.size(); ++c)
      if (slot[c] >= 0) {
        const double y_t = (y_hi[c] - y_lo[c]) / (t_hi - t_lo);
        for (int k = 0; k < np; ++k) g[slot[c] * np + k] += y_t * dtau[k];
      }
  };
  auto add_row = [&](double t, const double* xs, const std::function<const double*()>& Ss) {
    times.push_back(t);
    rows.AddRow();
    event_row.push_back(0);
    const std::size_t r = rows.rows() - 1;
    const bool first = r == 0;
    if (row_needs_ad_at(t)) {
      row_gradient(t, xs, Ss(), r, true);
      row_is_new_peak(rows.V(r), first);
    } else {
      model.Signals(t, xs, &v_plain, &v_xdot);
      check_width(v_plain.size());
      std::copy(v_plain.begin(), v_plain.end(), rows.V(r));
      if (row_is_new_peak(rows.V(r), first)) row_gradient(t, xs, Ss(), r, false);
    }
    return r;
  };
  auto add_event_row = [&](double t, const double* v, const double* g) {
    times.push_back(t);
    rows.AddRow();
    event_row.push_back(1);
    const std::size_t r = rows.rows() - 1;
    std::copy(v, v + rows.ncol, rows.V(r));
    std::copy(g, g + rows.gwidth, rows.G(r));
    rows.has_grad[r] = 1;
    row_is_new_peak(rows.V(r), r == 0);
    return r;
  };
  // The row before a switch waits until the switch shows whether the model records an event.
  std::size_t events_before_switch = 0;
  std::vector<double> pending_v(rows.ncol), pending_g(rows.gwidth), post_v(rows.ncol),
      post_g(rows.gwidth);
  // The shift window's rows (as ShiftWindow in core/sim/simulate.cc): the last two before the
  // command, then every row up to the window's cap.
  auto window_row = [&](double t, std::size_t r) {
    if (!span.active) return;
    if (t < span.t_begin) {
      before.push_back(r);
      if (before.size() > 2) before.erase(before.begin());  // not in the window after all
    } else if (t <= span.t_cap) {
      if (!before.empty()) {
        window.insert(window.end(), before.begin(), before.end());
        before.clear();
      }
      window.push_back(r);
    }
  };
  // A run from a snapshot: the model and every accumulator as they were at its root.
  std::vector<std::string> wrt;
  for (const ParameterRef& r : refs) wrt.push_back(r.path);
  const GradientSnapshot::Data* from = resume_from ? &resume_from->data() : nullptr;
  if (from) {
    const auto differs = [&](const std::string& what) {
      throw std::invalid_argument("gradient: scenario '" + sc.name +
                                  "' does not fit the saved run: its " + what + " differs");
    };
    if (from->cols != cols) differs("signal columns (model structure)");
    if (from->wrt != wrt) differs("parameters");
    if (from->slot != slot) differs("metrics (the kept gradient columns)");
    if (!SameBits(from->x0, x)) differs("initial state x(0)");
    if (from->t_end != sc.t_end || from->sample_rate != sc.sample_rate)
      differs("t_end_s or sample_rate_Hz");
    const SolverOptions& a = from->solver;
    const SolverOptions& b = sc.solver;
    if (!(a.rtol == b.rtol && a.atol == b.atol && a.max_step == b.max_step &&
          a.initial_step == b.initial_step && a.max_steps == b.max_steps &&
          a.max_order == b.max_order && a.restart_at_kinks == b.restart_at_kinks &&
          a.sensitivity_error_control == b.sensitivity_error_control))
      differs("solver section");
    if (from->window_active != span.active || from->t_begin != span.t_begin ||
        from->t_cap != span.t_cap)
      differs("metric window");
    model.RestoreRunState(*from->model);
    rows = from->rows;
    rows.Reserve(static_cast<std::size_t>(sc.t_end * sc.sample_rate) + 64);
    times = from->times;
    event_row = from->event_row;
    peak_value = from->peak_value;
    window = from->window;
    before = from->before;
    events = from->events;
    seen_events = from->seen_events;
    events_before_switch = from->events_before_switch;
  }
  SensitivityCheckpoint checkpoint;
  checkpoint.resume = from ? &from->integ : nullptr;
  if (save_snapshot) {
    *save_snapshot = nullptr;
    const std::vector<double> x0 = x;
    checkpoint.save_here = [&model](double t, const int* dirs) {
      return model.IsSnapshotRoot(t, dirs);
    };
    checkpoint.saved = [&, x0](SensitivitySnapshot&& at) {
      std::shared_ptr<const ModelRunState> state = model.SaveRunState();
      if (!state) return;
      auto d = std::make_unique<GradientSnapshot::Data>(GradientSnapshot::Data{
          std::move(at), std::move(state), rows, times, event_row, peak_value, window, before,
          events, seen_events, events_before_switch, cols, wrt, slot, x0, sc.t_end,
          sc.sample_rate, sc.solver, span.active, span.t_begin, span.t_cap});
      *save_snapshot = std::make_shared<const GradientSnapshot>(std::move(d));
    };
  }
  out->stats = IntegrateSensitivities(
      system, addr, scale, 0.0, sc.t_end, x, S, sc.solver, 1.0 / sc.sample_rate,
      [&](double t, const double* xs, const std::function<const double*()>& Ss) {
        window_row(t, add_row(t, xs, Ss));
      },
      [&](double, const int*, const std::vector<double>& dtau, const double*, const double*) {
        const auto& ev = model.events();
        for (; seen_events < ev.size(); ++seen_events) events.push_back({ev[seen_events], dtau});
      },
      &read,
      [&](double t, const double* xs, const double* D, const std::vector<double>& dtau,
          EventRowSide side) {
        if (side == EventRowSide::kMonitor) {
          // An extremum (a monitor root): the plain run's two equal rows (EventRowTap).
          event_gradient(t, xs, D, dtau, false, post_g.data(), post_v.data());
          window_row(t, add_event_row(t, post_v.data(), post_g.data()));
          window_row(t, add_event_row(t, post_v.data(), post_g.data()));
          return;
        }
        if (side == EventRowSide::kBefore) {
          events_before_switch = model.events().size();
          event_gradient(t, xs, D, dtau, true, pending_g.data(), pending_v.data());
          return;
        }
        if (model.events().size() <= events_before_switch) return;  // an internal stop
        event_gradient(t, xs, D, dtau, false, post_g.data(), post_v.data());
        // As in Simulate: the state before the switch that opens the window is not in it.
        const std::size_t r = add_event_row(t, pending_v.data(), pending_g.data());
        if (!(span.active && t <= span.t_begin)) window_row(t, r);
        window_row(t, add_event_row(t, post_v.data(), post_g.data()));
      },
      checkpoint);
  for (int k = 0; k < np; ++k)
    if (!read[k]) out->unread.push_back(refs[k].path);
  out->wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out->events = model.events();

  std::vector<double> to_si;
  for (const ParameterRef& r : refs) to_si.push_back(r.to_si);
  auto key_units = [&](std::vector<double> g) {
    for (int k = 0; k < np; ++k) g[k] *= to_si[k];
    return g;
  };
  auto column_grad = [&](std::size_t row, int col) {
    if (!rows.has_grad[row] || slot[col] < 0)
      throw SimulationError("gradient: no signal gradient kept at row " + std::to_string(row) +
                            " for column " + cols[col]);
    std::vector<double> g(np);
    for (int k = 0; k < np; ++k) g[k] = rows.G(row)[slot[col] * np + k];
    return key_units(g);
  };
  const std::size_t last = rows.rows() - 1;
  std::vector<shift_metrics_t::MetricT<SensAD>> shift;
  if (span.active) {
    if (!before.empty()) window.insert(window.end(), before.begin(), before.end());
    shift = WindowMetricGradients(model, sc.t_end, cols, rows, slot, window, addr);
  }
  for (const Spec& s : specs) {
    MetricGradient m;
    m.name = s.name;
    switch (s.kind) {
      case Spec::kState: {
        m.value = x[s.state];
        std::vector<double> g(np);
        for (int k = 0; k < np; ++k) g[k] = S[k * n + s.state];
        m.gradient = key_units(g);
        break;
      }
      case Spec::kFinal:
        m.value = rows.V(last)[s.column];
        m.gradient = column_grad(last, s.column);
        break;
      case Spec::kAt: {
        const double half = 0.5 / sc.sample_rate;
        std::size_t row = rows.rows();
        for (std::size_t r = 0; r < times.size(); ++r)
          if (!event_row[r] && std::abs(times[r] - s.time) <= half) {
            row = r;
            break;
          }
        if (row == rows.rows())
          throw InputError("--metrics " + s.name + ": no sample at that time (the run covers 0 to " +
                           FormatNumber(sc.t_end) + " s)");
        m.value = rows.V(row)[s.column];
        m.gradient = column_grad(row, s.column);
        break;
      }
      case Spec::kMax:
      case Spec::kMin: {
        const bool mx = s.kind == Spec::kMax;
        std::vector<double> v(rows.rows());
        for (std::size_t r = 0; r < v.size(); ++r) v[r] = rows.V(r)[s.column];
        std::size_t best = 0;
        for (std::size_t r = 1; r < v.size(); ++r)
          if (mx ? v[r] > v[best] : v[r] < v[best]) best = r;
        m.value = v[best];
        if (PeakIsUnique(times, v, best, mx)) {
          m.gradient = column_grad(best, s.column);
        } else {
          m.differentiable = false;
          m.note = "not differentiable: the sampled peak is flat over neighbouring samples (it "
                   "jumps between samples under a perturbation)";
        }
        break;
      }
      case Spec::kEventTime: {
        int k = 0;
        const EventRecord* hit = nullptr;
        for (const EventRecord& e : events)
          if (e.event.what == s.what && k++ == s.index) {
            hit = &e;
            break;
          }
        if (!hit) {
          m.value = kNaN;
          m.differentiable = false;
          m.note = "event '" + s.what + "' (occurrence " + std::to_string(s.index) +
                   ") did not happen in this run";
        } else {
          m.value = hit->event.time_s;
          m.gradient = key_units(hit->dtau);
        }
        break;
      }
      case Spec::kCount:
        m.value = static_cast<double>(events.size());
        m.differentiable = false;
        m.note = "not differentiable: a count (piecewise constant in the parameters)";
        break;
      case Spec::kShift: {
        const shift_metrics_t::MetricT<SensAD>* hit = nullptr;
        for (const auto& v : shift)
          if (v.key == s.name) hit = &v;
        if (!hit) {
          std::vector<std::string> keys;
          for (const auto& v : shift) keys.push_back(v.key);
          if (keys.empty())
            throw InputError("--metrics " + s.name + ": shift metrics need a powertrain scenario "
                             "with powertrain.shift");
          if (s.name == "shift.shift_time_s" || s.name == "shift.offgoing_release_s" ||
              s.name == "shift.end_phase.rise_time_90_s" || s.name.rfind("shift.phase.", 0) == 0) {
            m.value = kNaN;
            m.differentiable = false;
            m.note = "not in this run (the event did not happen: no lock, no release or the "
                     "phase never started)";
            break;
          }
          throw InputError("--metrics " + s.name + ": not a shift metric" +
                           DidYouMean(s.name, keys) + "; shift metrics: " + JoinList(keys));
        }
        m.value = hit->value.value();
        const bool constant = s.name == "shift.completed" || s.name == "shift.oncoming_slope_W";
        if (constant) {
          m.differentiable = false;
          m.note = "not differentiable: a flag (piecewise constant in the parameters)";
        } else if (!hit->smooth) {
          m.differentiable = false;
          m.note = s.name.find("time_to_peak") != std::string::npos ||
                           s.name.find("rise_time") != std::string::npos
                       ? "not differentiable: a sample time (it jumps between samples)"
                       : "not differentiable: the sampled peak is flat over neighbouring samples "
                         "(it jumps between samples under a perturbation)";
        } else {
          std::vector<double> g(np, 0.0);
          for (int k = 0; k < np; ++k)
            g[k] = hit->value.derivatives().size() > k ? hit->value.derivatives()(k) : 0.0;
          m.gradient = key_units(g);
        }
        break;
      }
    }
    out->metrics.push_back(m);
  }
  if (keep_rows) {
    // Every row kept its gradient of every column (slot[c] = c).
    // The trajectory is the output grid's rows, as Simulate's (no event rows).
    for (std::size_t r = 0; r < rows.rows(); ++r) {
      if (event_row[r]) continue;
      out->trajectory.rows.emplace_back(rows.V(r), rows.V(r) + rows.ncol);
      out->signal_gradients.emplace_back();
      std::vector<double>& g = out->signal_gradients.back();
      g.assign(rows.G(r), rows.G(r) + rows.gwidth);
      for (std::size_t c = 0; c < cols.size(); ++c)
        for (int k = 0; k < np; ++k) g[c * np + k] *= to_si[k];
    }
  }
}

}  // namespace

std::vector<std::string> DefaultGradientMetrics(const Scenario& sc) {
  return MakeModel(sc)->DefaultGradientMetrics();
}

GradientResult ComputeGradient(const Scenario& scenario, const GradientRequest& request) {
  if (request.wrt.empty()) throw InputError("--wrt: give at least one parameter");
  const std::vector<std::string> kinds = ModelKinds(/*with_sensitivities=*/true);
  if (std::find(kinds.begin(), kinds.end(), scenario.kind) == kinds.end())
    throw InputError("gradient: kind '" + scenario.kind +
                     "' has no sensitivities; allowed: " + JoinList(kinds));
  auto sc = std::make_unique<Scenario>(scenario);  // the model and the refs point into it
  GradientResult out;
  for (const std::string& p : request.wrt) {
    ParameterRef r = ResolveParameter(sc.get(), p);
    out.parameter_values.push_back(r.GetInKeyUnits());
    out.parameters.push_back(r);
  }
  for (std::size_t i = 0; i < out.parameters.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (out.parameters[i].value == out.parameters[j].value)
        throw InputError("--wrt: " + request.wrt[i] + " is the same parameter as " + request.wrt[j]);
  const std::unique_ptr<Model> model = MakeModel(*sc);
  const std::vector<std::string> names =
      request.metrics.empty() ? model->DefaultGradientMetrics() : request.metrics;
  std::vector<Spec> specs;
  for (const std::string& m : names)
    specs.push_back(Parse(m, model->SignalNames(), model->FinalStateMetrics()));
  RunSensitivities(*model, *model->sensitivity_system(), *sc, &out, specs,
                   request.keep_signal_gradients, request.max_stored_bytes,
                   request.save_snapshot, request.resume);
  // The refs point into *sc, which dies here: keep path, units and ranges only.
  for (ParameterRef& r : out.parameters) {
    r.value = nullptr;
    r.profile = nullptr;
  }
  return out;
}

double MetricFromRun(const SimResult& run, const std::string& metric) {
  const Trajectory& tr = run.trajectory;
  // Final metrics by key first (energies), then the signal grammar.
  for (const Metric& m : run.metrics)
    if (m.key == metric && metric.rfind("final.", 0) != 0 && metric.rfind("max.", 0) != 0 &&
        metric.rfind("min.", 0) != 0)
      return m.value;
  const Spec s = Parse(metric, tr.columns, {});
  if (tr.rows.empty()) return kNaN;
  switch (s.kind) {
    case Spec::kFinal: return tr.rows.back()[s.column];
    case Spec::kAt: {
      const double half = 0.5 * (tr.rows.size() > 1 ? tr.rows[1][0] - tr.rows[0][0] : 1.0);
      for (const auto& r : tr.rows)
        if (std::abs(r[0] - s.time) <= half) return r[s.column];
      return kNaN;
    }
    case Spec::kMax:
    case Spec::kMin: {
      double best = tr.rows[0][s.column];
      for (const auto& r : tr.rows)
        best = s.kind == Spec::kMax ? std::max(best, r[s.column]) : std::min(best, r[s.column]);
      return best;
    }
    case Spec::kEventTime: {
      int k = 0;
      for (const ModelEvent& e : run.events)
        if (e.what == s.what && k++ == s.index) return e.time_s;
      return kNaN;
    }
    case Spec::kCount: return static_cast<double>(run.events.size());
    case Spec::kState:
    case Spec::kShift: break;  // a shift metric not in run.metrics: it did not happen
  }
  return kNaN;
}

std::vector<std::vector<double>> FiniteDifferenceGradient(const Scenario& scenario,
                                                          const std::vector<std::string>& wrt,
                                                          const std::vector<std::string>& metrics,
                                                          double h) {
  std::vector<std::vector<double>> g(metrics.size(), std::vector<double>(wrt.size(), kNaN));
  for (std::size_t k = 0; k < wrt.size(); ++k) {
    std::vector<std::vector<double>> vals(2, std::vector<double>(metrics.size(), kNaN));
    double step = 0.0;
    for (int side = 0; side < 2; ++side) {
      Scenario sc = scenario;
      const ParameterRef r = ResolveParameter(&sc, wrt[k]);
      const double v = r.GetInKeyUnits();
      step = v != 0.0 ? h * std::abs(v) : h;
      r.SetInKeyUnits(side == 0 ? v + step : v - step);
      const SimulateOutcome o = Simulate(sc);
      if (!o.ok()) throw SimulationError("finite difference run of " + wrt[k] + ": " + o.error);
      for (std::size_t i = 0; i < metrics.size(); ++i)
        vals[side][i] = MetricFromRun(o.result, metrics[i]);
    }
    for (std::size_t i = 0; i < metrics.size(); ++i)
      g[i][k] = (vals[0][i] - vals[1][i]) / (2.0 * step);
  }
  return g;
}

}  // namespace wedgeshift
