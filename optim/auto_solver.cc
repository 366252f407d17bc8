// solver: auto (the default): global, then local, then gradients where they are worth it.
//
// The shift metrics are piecewise smooth in the calibration: the event sequence (contact,
// break-away, phase ends, the lock) changes across the box, so one local method from the hand
// calibration stops in the basin it starts in (issue 22: BOBYQA 3 % short of a global search
// on a 12-variable 1->2 problem) and Ipopt's gradient steps cross into other event paths.
// Hence these stages, every one recorded (OptimResult::stages, summary.json "stages"):
//
//  1. sample: `samples` Latin-hypercube points over the box (SpaceFillingBatch("lhs"), core/common/sampler_registry.h,
//     repaired onto the knot order), evaluated as one batch by the problem's parallel
//     EvaluateMany (every slot/thread of the shift problem busy).
//  2. local, per basin (round 1): the best `starts` (default kAutoBasins) distinct points of
//     the initial point and the samples (feasible first by objective, then by violation;
//     distinct: RMS distance in the unit box >= kDistinct from the ones already chosen), each
//     polished once by a derivative-free local method with the constraints (kAutoLocal, BOBYQA
//     inside AUGLAG, by default; OptimOptions::auto_local), with NLopt's own first step (its
//     larger steps hop between event-path basins: measured better than 0.1 of the range on the
//     1->2 problems). Which sample polishes best is not which sample is best (session 8: on
//     upshift_1_2_15pct the third basin's 2.3959 against the first's 2.4642; session 9: on the
//     held-out all_shifts/upshift_3_4_30pct and downshift_4_3_power_off the 7th, 2.6 % and
//     3.5 % below the first four), hence the race over kAutoBasins (8) starts. A local run
//     costs 20-80 evaluations where the start is feasible, so 8 cost about 4 x 12 n samples.
//  3. restart, the finalists only (round 2: basin 0 and the best others by their local round,
//     kAutoFinalists (3) in all: the round-1 order is not the final one either, session 9's
//     upshift_1_2_15pct is won by the second best of round 1 and upshift_1_2_30pct by the
//     third): the local method restarted from its own answer while a restart gains more
//     than kRestartGain of the objective, within the basin's local share (kLocalShare) of
//     max_evaluations.
//  4. ipopt: basin 0 (always: it is the `starts` 1 run) and, of the other finalists, the one
//     whose restarts ended best, where that beats basin 0's restarts (session 10: against Ipopt
//     on every finalist, no benchmark or held-out answer moved by more than 1e-6; its gain is the last 0.01-0.1 %
//     of the best basin, and it costs sensitivity runs). Only where the metrics are
//     differentiable at that basin's incumbent (an exact gradient on the same event path as
//     the plain run: Tracker's "another path" check), Ipopt with exact gradients only, in a
//     trust box of ±kTrust of each range around the incumbent; at the first point it cannot
//     differentiate it stops (hands over) instead of walking on with differences. It gets at
//     most kIpoptShare of the basin's budget and kIpoptIterations iterations.
//
// Rounds 1 and 2 share one pool (core/common/parallel_for.h), as many basins at once as the
// problem takes callers (NlpProblem::concurrency: the shift problem's `jobs`): basin 0's
// restarts start as soon as a lane is free after the last local run was handed out (no
// barrier); the other finalists' restarts wait for every local run, the other finalist's
// Ipopt stage for every restart. Each basin runs on its own forked Tracker, absorbed in basin
// order: the answer, the counts and history.csv do not depend on the thread count or on which
// item finished first. A basin's stages depend only on its start and the seed, and basin 0 is
// always a finalist with its restarts and Ipopt stage, so `starts` k evaluates every point
// `starts` 1 does: never a worse answer. The answer is the best feasible point evaluated in
// any stage (the Tracker's).
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <numeric>
#include <sstream>

#include "core/common/parallel_for.h"
#include "core/common/sampler_registry.h"
#include "core/common/parameter_path.h"
#include "optim/solver_internal.h"

namespace wedgeshift {
namespace optim_internal {
namespace {

// Two candidate starts closer than this (RMS over the variables, in fractions of each range)
// are one basin.
constexpr double kDistinct = 0.15;
// Ipopt's trust box around the incumbent, fraction of each variable's range (either side):
// small enough that a step stays on the incumbent's event path more often than not.
constexpr double kTrust = 0.05;
// Share of a basin's budget the local stage may spend when Ipopt follows, and Ipopt's share
// at most (measured: on the 1->2 problem an uncapped Ipopt stage spent 179 evaluations and 52
// sensitivity runs, 2.3 s CPU, for 0.03 % of objective; its useful steps come first).
constexpr double kLocalShare = 0.8;
constexpr double kIpoptShare = 0.2;
constexpr std::size_t kIpoptIterations = 15;
// The local polish is restarted from its own answer while the last run gained more than this
// fraction of the objective (each restart costs the method's 2n + 1 initial points).
constexpr double kRestartGain = 1e-3;
// The local round's share of a basin's local budget; the finalists' restarts have the rest.
// The basins after the first kRaceFull (the worse samples) stop their local round at
// kRaceShareLate instead: a losing basin stopped early. Measured (session 9): only runs that
// crawl from an infeasible start reach 80 evaluations (the all-shifts kick-downs: 320 fewer
// evaluations each, the same answers); of the feasible benchmark and held-out problems one
// run was cut (upshift_1_2_50pct's basin 5 at 97: 2.50311 -> 2.50318).
constexpr double kRaceShare = 0.5;
constexpr double kRaceShareLate = 0.25;
constexpr std::size_t kRaceFull = 4;
// A finalist after basin 0 and the best other goes on only when its local round ended within
// this fraction of the round's best objective (session 10, the benchmark and the held-out set:
// the third finalists it drops never won; the winners that were third, upshift_1_2_15pct's
// and upshift_1_2_30pct's, ended their local round 0.2 % and 0.6 % behind the best).
constexpr double kFinalistGap = 0.01;

struct Candidate {
  std::vector<double> y;
  PointValue v;
};

// Feasible before infeasible; feasible by objective, infeasible by violation.
bool Better(const Tracker& t, const PointValue& a, const PointValue& b) {
  const bool fa = t.feasible(a), fb = t.feasible(b);
  if (fa != fb) return fa;
  if (fa) return a.f < b.f;
  return a.MaxViolation() < b.MaxViolation();
}

double UnitDistance(const Tracker& t, const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < t.n(); ++i) {
    const double r = t.yhi()[i] - t.ylo()[i];
    const double d = r > 0 ? (a[i] - b[i]) / r : 0.0;
    s += d * d;
  }
  return std::sqrt(s / static_cast<double>(t.n()));
}

struct BasinOutcome {
  std::vector<StageResult> stages;  // local, then (finalists) restart and ipopt
  std::size_t iterations = 0;
  std::size_t local_end = 0, basin_end = 0;  // the basin tracker's budget marks
};

std::string LocalMethod(const OptimOptions& o) { return o.auto_local.empty() ? kAutoLocal : o.auto_local; }
bool IpoptPossible(const Tracker& t, const OptimOptions& o) { return o.gradients == "exact" && t.exact(); }

// One run of the local method from ys on tracker t, its iterations added to out: its NLopt
// status, or "failed: <why>" (the caller tells a failed run by that prefix).
std::string RunLocalMethod(Tracker* t, const std::vector<double>& ys, const OptimOptions& o,
                           BasinOutcome* out) {
  std::size_t it = 0;
  std::string s;
  try {
    s = RunNlopt(t, ys, o, LocalMethod(o), &it);
  } catch (const std::exception& e) {
    s = std::string("failed: ") + e.what();
  }
  out->iterations += it;
  return s;
}

// One run of the local method from ys (stage "local"), on the basin's own tracker `t` (its
// budget counted from 0): the first round, for every basin.
void LocalRound(Tracker* t, const std::vector<double>& ys, std::size_t b, const OptimOptions& o,
                BasinOutcome* out) {
  t->set_start(b);
  out->basin_end = t->spent() + o.max_evaluations;
  out->local_end = IpoptPossible(*t, o)
                       ? t->spent() + static_cast<std::size_t>(kLocalShare * o.max_evaluations)
                       : out->basin_end;
  // The race's run gets at most kRaceShare of the local share (it stops on its tolerance well
  // before on every feasible benchmark problem: <= 116 of 160 evaluations; an infeasible
  // problem's basins spent all of it, 4 x 320 on the all-shifts batch's kick-downs), the
  // basins after the first kRaceFull kRaceShareLate.
  const double share = b < kRaceFull ? kRaceShare : kRaceShareLate;
  t->set_budget(t->spent() +
                static_cast<std::size_t>(share * static_cast<double>(out->local_end - t->spent())));
  t->BeginStage();
  const std::string s = RunLocalMethod(t, ys, o, out);
  out->stages.push_back(t->EndStage("local", b, "nlopt:" + LocalMethod(o), s));
}

// A finalist's second round: the local method restarted from its own answer (stage
// "restart").
void Restart(Tracker* t, std::size_t b, const OptimOptions& o, BasinOutcome* out) {
  if (out->stages.empty()) return;  // its local item threw (the run rethrows it)
  const StageResult first = out->stages.front();
  // Restart from the polish's own answer while the last run gained more than kRestartGain: a
  // trust-region method on a piecewise-smooth objective shrinks its region at an event-path
  // edge and stops short; a fresh first step often goes on (measured: upshift_1_2_slope_a
  // 2.3696 -> 2.3561 in 32 evaluations from the former default's answer).
  t->set_budget(out->local_end);
  t->BeginStage();
  std::string rs;
  std::size_t restarts = 0;
  if (!first.feasible || first.x.empty()) {
    rs = "skipped: no feasible point to restart from";
  } else if (first.status.rfind("failed", 0) == 0) {
    rs = "skipped: the local run failed";
  } else {
    double previous = first.value.f;
    std::vector<double> y = t->ToY(first.x);
    for (;;) {
      if (!t->budget_left()) {
        rs = restarts == 0 ? "skipped: no budget left" : rs + "; no budget left";
        break;
      }
      const std::string si = RunLocalMethod(t, y, o, out);
      ++restarts;
      rs = std::to_string(restarts) + (restarts == 1 ? " restart" : " restarts") + " (last: " + si + ")";
      std::vector<double> x;
      PointValue v;
      if (si.rfind("failed", 0) == 0 || !t->stage_best(&x, &v) || !t->feasible(v) ||
          !(previous - v.f > kRestartGain * std::max(1.0, std::abs(v.f))))
        break;
      previous = v.f;
      y = t->ToY(x);
    }
  }
  out->stages.push_back(t->EndStage("restart", b, "nlopt:" + LocalMethod(o), rs));
}

// The basin's best feasible stage so far (its local round or restarts), or null.
const StageResult* BasinBest(const BasinOutcome& out) {
  const StageResult* best = nullptr;
  for (const StageResult& s : out.stages)
    if ((s.name == "local" || s.name == "restart") && s.feasible && !s.x.empty() &&
        (!best || s.value.f < best->value.f))
      best = &s;
  return best;
}

// Stage "ipopt": Ipopt with exact gradients where the metrics are differentiable at the
// basin's incumbent; `skip`: the reason it does not run (another finalist is better).
void IpoptStage(Tracker* t, std::size_t b, const OptimOptions& o, BasinOutcome* out,
                const std::string& skip) {
  const std::size_t n = t->n();
  const StageResult* incumbent = BasinBest(*out);
  const std::vector<double> xi = incumbent ? incumbent->x : std::vector<double>{};
  t->set_budget(std::min(out->basin_end,
                         t->spent() + static_cast<std::size_t>(kIpoptShare * o.max_evaluations)));
  t->BeginStage();
  std::string is;
  if (!IpoptPossible(*t, o)) {
    is = o.gradients == "exact" ? "skipped: the problem has no exact gradients"
                                : "skipped: gradients: finite_difference";
  } else if (!skip.empty()) {
    is = "skipped: " + skip;
  } else if (xi.empty()) {
    is = "skipped: no feasible incumbent";
  } else if (!t->budget_left()) {
    is = "skipped: no budget left";
  } else {
    const std::vector<double> yi = t->ToY(xi);
    std::vector<double> df, dg;
    t->set_exact_only(true);
    if (!t->Gradients(yi.data(), &df, &dg)) {
      is = "skipped: not differentiable at the incumbent (" + t->last_gradient_reason() + ")";
    } else {
      std::vector<double> lo_y(n), hi_y(n);
      for (std::size_t i = 0; i < n; ++i) {
        const double r = kTrust * (t->yhi()[i] - t->ylo()[i]);
        lo_y[i] = std::max(t->ylo()[i], yi[i] - r);
        hi_y[i] = std::min(t->yhi()[i], yi[i] + r);
      }
      std::size_t iit = 0;
      OptimOptions io = o;
      io.max_iterations = std::min(o.max_iterations, kIpoptIterations);
      try {
        is = RunIpopt(t, yi, io, &iit, nullptr, &lo_y, &hi_y);
        if (!t->last_gradient_reason().empty())
          is += " (handed over: " + t->last_gradient_reason() + ")";
      } catch (const std::exception& e) {
        is = std::string("failed: ") + e.what();
      }
      out->iterations += iit;
    }
    t->set_exact_only(false);
  }
  out->stages.push_back(t->EndStage("ipopt", b, "ipopt (exact gradients)", is));
}

}  // namespace

std::string RunAuto(Tracker* t, const std::vector<double>& y0, const OptimOptions& o,
                    std::size_t* iterations, std::vector<StageResult>* stages) {
  const std::size_t n = t->n();
  const std::size_t basins = o.starts > 0 ? o.starts : kAutoBasins;
  const std::size_t samples = o.samples > 0 ? o.samples : kAutoSamplesPerVariable * n;
  std::ostringstream status;
  *iterations = 0;

  // 1. The space-filling stage: one parallel batch.
  t->set_start(0);
  t->BeginStage();
  std::vector<Candidate> cand;
  cand.push_back({y0, t->Value(y0.data())});
  {
    std::vector<std::vector<double>> ys;
    for (const auto& x : ScaleToBox(SpaceFillingBatch("lhs", static_cast<int>(t->xlo().size()),
                                                      static_cast<long>(samples), o.seed),
                                    t->xlo(), t->xhi()))
      ys.push_back(t->ToY(t->Repair(x)));
    t->set_budget(t->spent() + ys.size());
    const std::vector<PointValue> vs = t->ValueMany(ys);
    for (std::size_t k = 0; k < ys.size(); ++k) cand.push_back({ys[k], vs[k]});
  }
  std::size_t feasible_samples = 0;
  for (std::size_t k = 1; k < cand.size(); ++k) feasible_samples += t->feasible(cand[k].v);
  const std::string sample_status = std::to_string(samples) + " points, " +
                                    std::to_string(feasible_samples) + " feasible";
  stages->push_back(t->EndStage("sample", 0, "latin_hypercube", sample_status));
  status << "sample: " << sample_status;

  // The basins: the best distinct candidates (the initial point is candidate 0, so a tie
  // keeps the user's start).
  std::vector<std::size_t> order(cand.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return Better(*t, cand[a].v, cand[b].v);
  });
  std::vector<std::size_t> chosen;
  for (std::size_t k : order) {
    if (chosen.size() >= basins) break;
    if (!cand[k].v.ok && !chosen.empty()) break;  // failed points are no basin
    bool distinct = true;
    for (std::size_t c : chosen) distinct = distinct && UnitDistance(*t, cand[k].y, cand[c].y) >= kDistinct;
    if (distinct) chosen.push_back(k);
  }

  // Rounds 1 and 2, the basins in parallel: each on its own forked Tracker (its budget,
  // stages and history; the problem's slots leased per call), as many at once as the problem
  // takes callers (ShiftProblem: its `jobs` slots), absorbed in basin order. A basin's path
  // depends only on its start and the values, so the result, the counts and history.csv are
  // the sequential run's for any thread count.
  const std::size_t nb = chosen.size();
  std::vector<Tracker> bt;
  bt.reserve(nb);
  struct Live {
    std::mutex m;
    std::vector<HistoryRow> last;
  } live;
  live.last.resize(nb);
  for (HistoryRow& l : live.last) l.best_feasible = std::nan("");  // none reported yet
  const std::size_t base_e = t->evaluations(), base_g = t->exact_gradient_count(),
                    base_fb = t->fd_fallback_count();
  for (std::size_t b = 0; b < nb; ++b) {
    ProgressFn forward;
    if (t->progress())
      forward = [t, &live, b, base_e, base_g, base_fb](const HistoryRow& h) {
        // The progress line counts every basin's evaluations so far.
        std::lock_guard<std::mutex> lock(live.m);
        live.last[b] = h;
        HistoryRow r = h;
        r.evaluations = base_e;
        r.exact_gradients = base_g;
        r.fd_fallbacks = base_fb;
        for (const HistoryRow& l : live.last) {
          r.evaluations += l.evaluations;
          r.exact_gradients += l.exact_gradients;
          r.fd_fallbacks += l.fd_fallbacks;
          if (!(r.best_feasible <= l.best_feasible) && !std::isnan(l.best_feasible))
            r.best_feasible = l.best_feasible;
        }
        t->progress()(r);
      };
    bt.push_back(t->Fork(forward));
  }
  std::vector<BasinOutcome> out(nb);
  const std::size_t lanes = std::max<std::size_t>(1, std::min(nb, t->concurrency()));
  // The finalists: basin 0 (so `starts` k refines every point `starts` 1 does) and the best
  // nf - 1 others by their local round.
  const std::size_t nf = std::min(nb, kAutoFinalists);
  // Each basin's local-round value, taken by its own item when its local run ends: basin 0's
  // restarts may already be appending to out[0].stages while the finalists are chosen, so the
  // chooser reads these, never out[b] (ThreadSanitizer found that race).
  std::vector<PointValue> round_of(nb);  // default (no basin) where a local item threw
  const auto round_value = [&](std::size_t b) { return round_of[b]; };
  // One pool for both rounds. Items, handed out in this order: 0 .. nb-1 the basins' local
  // runs (round 1); nb basin 0's restarts and Ipopt stage (what `starts` 1 runs after its
  // local run); nb+1 .. nb+nf-1 the other finalists' restarts, which wait for every local run
  // (they choose the finalists); the last, Ipopt on the other finalist whose restarts ended
  // best where that beats basin 0's restarts, which waits for every restart. Ipopt's gain is
  // the last 0.01-0.1 %: it pays on the best basin only (see 4. above). So a lane that finishes its last local
  // run goes on with basin 0's restarts instead of idling at a barrier. An item waits only for
  // items handed out before it, which are under way: no deadlock on any number of lanes.
  struct Sync {
    std::mutex m;
    std::condition_variable cv;
    std::size_t locals_done = 0, restarts_done = 0;
    bool local0_done = false;  // basin 0's local item ended
    bool chosen = false;
    std::vector<std::size_t> others;
    bool have0 = false;
    double best0 = 0.0;  // basin 0's best after its restarts (its outcome is written on)
  } sy;
  // Counts an item as ended, also when it throws (later items wait for the count).
  const auto counted = [&sy](std::size_t* count, const auto& body, bool* flag = nullptr) {
    const auto end = [&] {
      std::lock_guard<std::mutex> lock(sy.m);
      ++*count;
      if (flag) *flag = true;
      sy.cv.notify_all();
    };
    try {
      body();
    } catch (...) {
      end();
      throw;
    }
    end();
  };
  const std::size_t items = nb + nf + (nf > 1 ? 1 : 0);
  ParallelFor(items, std::min(lanes, items), [&](std::size_t k, std::size_t) {
    if (k < nb) {
      counted(&sy.locals_done,
              [&] {
                LocalRound(&bt[k], cand[chosen[k]].y, k, o, &out[k]);
                if (!out[k].stages.empty()) {
                  const StageResult& l = out[k].stages.front();
                  round_of[k] = l.value;
                  if (l.x.empty()) round_of[k].ok = false;
                }
              },
              k == 0 ? &sy.local0_done : nullptr);
      return;
    }
    std::unique_lock<std::mutex> lock(sy.m);
    if (k == nb) {
      sy.cv.wait(lock, [&] { return sy.local0_done; });
      lock.unlock();
      counted(&sy.restarts_done, [&] {
        Restart(&bt[0], 0, o, &out[0]);
        if (const StageResult* s = BasinBest(out[0])) {
          std::lock_guard<std::mutex> l(sy.m);
          sy.have0 = true;
          sy.best0 = s->value.f;
        }
      });
      IpoptStage(&bt[0], 0, o, &out[0], "");
      return;
    }
    sy.cv.wait(lock, [&] { return sy.locals_done == nb; });
    if (!sy.chosen) {
      std::vector<std::size_t> rest;
      for (std::size_t b = 1; b < nb; ++b) rest.push_back(b);
      std::stable_sort(rest.begin(), rest.end(), [&](std::size_t a, std::size_t b) {
        return Better(*t, round_value(a), round_value(b));
      });
      // The first other always; a later one only within kFinalistGap of the round's best.
      double round_best = std::numeric_limits<double>::infinity();
      for (std::size_t b = 0; b < nb; ++b)
        if (t->feasible(round_value(b))) round_best = std::min(round_best, round_value(b).f);
      for (std::size_t j = 0; j + 1 < nf; ++j) {
        const PointValue v = round_value(rest[j]);
        if (j > 0 && std::isfinite(round_best) &&
            (!t->feasible(v) || v.f > round_best + kFinalistGap * std::max(1.0, std::abs(round_best))))
          break;  // (nothing feasible in the round: the least violations go on, as before)
        sy.others.push_back(rest[j]);
      }
      std::sort(sy.others.begin(), sy.others.end());
      sy.chosen = true;
    }
    const std::vector<std::size_t> others = sy.others;
    if (k < nb + nf) {
      lock.unlock();
      counted(&sy.restarts_done, [&] {
        if (k - nb - 1 < others.size()) Restart(&bt[others[k - nb - 1]], others[k - nb - 1], o, &out[others[k - nb - 1]]);
      });
      return;
    }
    sy.cv.wait(lock, [&] { return sy.restarts_done == nf; });
    std::size_t polish = 0;
    double polish_f = sy.have0 ? sy.best0 : std::numeric_limits<double>::infinity();
    lock.unlock();
    for (std::size_t b : others) {
      const StageResult* s = BasinBest(out[b]);
      if (s && s->value.f < polish_f) {
        polish = b;
        polish_f = s->value.f;
      }
    }
    for (std::size_t b : others)
      IpoptStage(&bt[b], b, o, &out[b],
                 b == polish ? std::string()
                             : "basin " + std::to_string(polish) + "'s restarts ended better");
  });
  for (std::size_t b = 0; b < nb; ++b) {
    t->Absorb(bt[b]);
    *iterations += out[b].iterations;
    for (const StageResult& st : out[b].stages) {
      stages->push_back(st);
      status << "; " << st.name << " " << b << ": " << st.status;
    }
  }
  return status.str();
}

}  // namespace optim_internal
}  // namespace wedgeshift
