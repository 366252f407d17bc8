#pragma once
// Dotted parameter paths ("actuator.alpha_deg", "clutches[1].mu", "clutches.CB26.mu",
// "planetary.K[1]"): the fast, YAML-free way for optimisers and fits to address one real
// parameter of a config struct. Resolve once, then set many times:
//
//   ParameterRef p = ResolveParameter(&config, "actuator.alpha_deg");
//   p.SetInKeyUnits(9.5);          // range-checked against the Quantity's [min, max]
//   double a = p.GetInKeyUnits();  // 9.5 (deg); config.actuator.alpha is in rad
//
// The walk uses each struct's Serialize(Archive*) (core/common/field.h), so every Quantity is
// reachable without extra code. A NestedList element is addressed by index (`list[2]` or
// `list.2`) or, if the element has a Text field `name`, by that name (`list.CB26`).
//
// The string helpers below (path splitting, nearest-name suggestions, number and unit
// formatting) are shared with the YAML archives in io/ so that every message reads alike.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "core/common/field.h"

namespace wedgeshift {

// ---- Shared helpers -------------------------------------------------------------------------

// "a.b[2].c" -> {"a", "b", "2", "c"}; "a.b.2.c" gives the same. Throws InputError on an empty
// element or unbalanced brackets.
std::vector<std::string> SplitParameterPath(const std::string& path);
// "a" + "b" -> "a.b"; "" + "b" -> "b".
std::string JoinKey(const std::string& prefix, const std::string& key);
// "a" + 2 -> "a[2]".
std::string IndexKey(const std::string& prefix, std::size_t index);
// True if `s` is a non-negative decimal integer; stores it in *index.
bool ParseIndex(const std::string& s, std::size_t* index);
// Levenshtein distance.
std::size_t EditDistance(const std::string& a, const std::string& b);
// The candidate closest to `word` if it is close enough to be a plausible typo, else "".
std::string NearestName(const std::string& word, const std::vector<std::string>& candidates);
// " (did you mean X?)" or "" when nothing is close.
std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates);
// "a, b, c".
std::string JoinList(const std::vector<std::string>& words);
// Shortest text that reads back as exactly `v` ("60", "0.1", "1e-05").
std::string FormatNumber(double v);
// Six significant digits ("274.889", "0.1"), for values a check computed (products, sums)
// rather than read: FormatNumber would print their rounding noise.
std::string FormatRounded(double v);
// Unit of a config key from its suffix, for messages: "alpha_deg" -> "deg",
// "k_wp_N_per_m" -> "N/m", "slip_rad_s" -> "rad/s", "throttle_pct" -> "%", "mu" -> "".
std::string UnitOfKey(const std::string& key);
// "[1, 45] deg" (unit omitted when empty).
std::string RangeText(double min, double max, const std::string& unit);
// SI value -> key units, chosen so that FromKeyUnits(ToKeyUnits(si)) == si exactly whenever
// some key-unit double maps onto `si` (always true for values that were read from a file).
double ToKeyUnits(double si, double to_si);
// Extends a Validate() `where` ("<file>: <key path>" or just "<file>" for a file's root) by a
// key: ("f.yaml: actuator", "alpha_deg") -> "f.yaml: actuator.alpha_deg";
// ("f.yaml", "alpha_deg") -> "f.yaml: alpha_deg"; a bare key path (no file: no ".yaml", no
// space or '/') continues with '.': ("bench.actuator", "clutch") -> "bench.actuator.clutch".
// Use it in Validate() messages.
std::string FieldWhere(const std::string& where, const std::string& key);

// ---- ParameterRef ---------------------------------------------------------------------------

// One real parameter inside a config struct. `value` points into the struct it was resolved
// from: it stays valid while that struct lives and its lists are not resized.
struct ParameterRef {
  std::string path;       // as given to ResolveParameter
  double* value = nullptr;  // SI
  double to_si = 1.0;     // key unit -> SI
  double min = 0.0;       // key units, inclusive
  double max = 0.0;
  std::string unit;       // e.g. "deg", for messages
  std::string doc;
  // A profile knot (issue 6): the profile, the knot and whether `value` is its time.
  Profile* profile = nullptr;
  std::size_t knot_index = 0;
  bool knot_time = false;

  // Throws InputError "<path>: <v> is out of range [min, max] <unit> (<doc>)" outside range.
  void SetInKeyUnits(double v) const;
  double GetInKeyUnits() const { return ToKeyUnits(*value, to_si); }
};

// One integer count (orientation, N_interfaces), resolved by ResolveCount.
struct CountRef {
  int* value = nullptr;
  int min = 0, max = 0;
};

// One whole time-profile input (bench.current, powertrain.throttle): where a fit feeds a
// logged signal into the model. Resolved by ResolveProfile.
struct ProfileRef {
  Profile* value = nullptr;
  std::string value_key;  // e.g. "plate_speed_rpm": the unit its values are written in
  double to_si = 1.0;
  double min = 0.0, max = 0.0;  // value range in value_key units
};

namespace parameter_path_internal {

// Finds the value of a Text field named "name" (the list element's name).
class NameFinder {
 public:
  bool found = false;
  std::string name;
  void Visit(const Text& t) { Take(t.key, *t.value); }
  // A shift phase's name is a Choice (fill | torque | inertia | end).
  void Visit(const Choice& c) { Take(c.key, *c.value); }
  template <class F>
  void Visit(const F&) {}

 private:
  void Take(const char* key, const std::string& value) {
    if (found || std::string(key) != "name") return;
    found = true;
    name = value;
  }
};

// Range of a profile knot time (s from the profile's start): finite, as in a file.
inline constexpr double kKnotTimeMin = -1e4;
inline constexpr double kKnotTimeMax = 1e4;

template <class S>
std::string ElementName(S* s) {
  NameFinder f;
  s->Serialize(&f);
  return f.found ? f.name : std::string();
}

// Lists the paths of every Quantity (and, optionally, every Series element).
class Lister {
 public:
  // names: also list named elements by name; by_name_only: list them by name only.
  Lister(std::string prefix, bool series, bool names, std::vector<std::string>* out,
         bool by_name_only = false)
      : prefix_(std::move(prefix)), series_(series), names_(names), by_name_only_(by_name_only),
        out_(out) {}
  void Visit(const Quantity& q) { out_->push_back(JoinKey(prefix_, q.key)); }
  // Integer counts (orientation, N_interfaces): listed only when asked (`params`), since
  // they are not real-valued parameters.
  void Visit(const Count& c) {
    if (counts_) counts_->push_back({JoinKey(prefix_, c.key), *c.value});
  }
  void set_counts(std::vector<std::pair<std::string, int>>* counts) { counts_ = counts; }
  void set_profiles(std::vector<std::string>* profiles) { profiles_ = profiles; }
  void Visit(const Series& s) {
    if (!series_) return;
    for (std::size_t i = 0; i < s.value->size(); ++i)
      out_->push_back(IndexKey(JoinKey(prefix_, s.key), i));
  }
  void Visit(const Grid& g) {
    if (!series_) return;
    for (std::size_t r = 0; r < g.value->size(); ++r)
      for (std::size_t c = 0; c < (*g.value)[r].size(); ++c)
        out_->push_back(IndexKey(IndexKey(JoinKey(prefix_, g.key), r), c));
  }
  // Every knot of a profile: its value and its time (issue 6); the profile itself when asked.
  void Visit(const ProfileField& f) {
    if (profiles_) profiles_->push_back(JoinKey(prefix_, f.key));
    if (!series_) return;
    const std::string key = JoinKey(prefix_, f.key);
    for (std::size_t i = 0; i < f.value->time.size(); ++i) {
      out_->push_back(IndexKey(JoinKey(key, f.value_key), i));
      out_->push_back(IndexKey(JoinKey(key, "time_s"), i));
    }
  }
  template <class S>
  void Visit(const Nested<S>& n) {
    Lister sub(JoinKey(prefix_, n.key), series_, names_, out_, by_name_only_);
    sub.set_counts(counts_);
    sub.set_profiles(profiles_);
    n.value->Serialize(&sub);
  }
  template <class S>
  void Visit(const NestedList<S>& n) {
    const std::string key = JoinKey(prefix_, n.key);
    for (std::size_t i = 0; i < n.value->size(); ++i) {
      S* e = &(*n.value)[i];
      const std::string name = names_ ? ElementName(e) : std::string();
      if (name.empty() || !by_name_only_) {
        Lister sub(IndexKey(key, i), series_, names_, out_, by_name_only_);
        sub.set_counts(counts_);
        sub.set_profiles(profiles_);
        e->Serialize(&sub);
      }
      if (!name.empty()) {
        Lister by_name(JoinKey(key, name), series_, by_name_only_, out_, by_name_only_);
        if (by_name_only_) {
          by_name.set_counts(counts_);
          by_name.set_profiles(profiles_);
        }
        e->Serialize(&by_name);
      }
    }
  }
  template <class F>
  void Visit(const F&) {}

 private:
  std::string prefix_;
  bool series_;
  bool names_;
  bool by_name_only_;
  std::vector<std::string>* out_;
  std::vector<std::pair<std::string, int>>* counts_ = nullptr;
  std::vector<std::string>* profiles_ = nullptr;
};

// What a path is resolved to: one walk over Serialize() for the three kinds of target.
struct Targets {
  ParameterRef* real = nullptr;     // ResolveParameter
  CountRef* count = nullptr;        // ResolveCount
  ProfileRef* profile = nullptr;    // ResolveProfile
};

// Walks Serialize() along the path segments segs[pos...].
class Resolver {
 public:
  Resolver(const std::vector<std::string>* segs, std::size_t pos, Targets out,
           std::string* problem)
      : segs_(segs), pos_(pos), targets_(out), out_(out.real), problem_(problem) {}

  void Visit(const Quantity& q) {
    if (!out_ || !Here(q.key) || !Last()) return;
    Found(q.value, q.to_si, q.min, q.max, q.key, q.doc);
  }
  void Visit(const Series& s) {
    if (!out_ || !Here(s.key)) return;
    if (Last()) {
      *problem_ = "is a list; address one element, e.g. " + std::string(s.key) + "[0]";
      return;
    }
    std::size_t i = 0;
    if (pos_ + 2 != segs_->size() || !ParseIndex((*segs_)[pos_ + 1], &i)) return;
    if (i >= s.value->size()) {
      *problem_ = "index " + std::to_string(i) + " is out of range (" + s.key + " has " +
                  std::to_string(s.value->size()) + " elements)";
      return;
    }
    Found(&(*s.value)[i], s.to_si, s.min, s.max, s.key, s.doc);
  }
  void Visit(const Grid& g) {
    if (!out_ || !Here(g.key)) return;
    std::size_t r = 0, c = 0;
    if (pos_ + 3 != segs_->size() || !ParseIndex((*segs_)[pos_ + 1], &r) ||
        !ParseIndex((*segs_)[pos_ + 2], &c)) {
      *problem_ = "is a grid; address one cell, e.g. " + std::string(g.key) + "[0][0]";
      return;
    }
    if (r >= g.value->size() || c >= (*g.value)[r].size()) {
      *problem_ = "cell [" + std::to_string(r) + "][" + std::to_string(c) + "] is out of range";
      return;
    }
    Found(&(*g.value)[r][c], g.to_si, g.min, g.max, g.key, g.doc);
  }
  void Visit(const Count& f) {
    if (targets_.count && Here(f.key) && Last()) *targets_.count = CountRef{f.value, f.min, f.max};
    NotReal(f.key, "an integer count");
  }
  void Visit(const Flag& f) { NotReal(f.key, "a flag"); }
  void Visit(const Text& f) { NotReal(f.key, "text"); }
  void Visit(const Choice& f) { NotReal(f.key, "a choice"); }
  void Visit(const TextList& f) { NotReal(f.key, "a list of words"); }
  void Visit(const OverrideMap& f) { NotReal(f.key, "a map of overrides"); }
  // A knot of a profile: `key.<value_key>[i]` (its value) or `key.time_s[i]` (its time).
  void Visit(const ProfileField& f) {
    if (targets_.profile && Here(f.key) && Last())
      *targets_.profile = ProfileRef{f.value, f.value_key, f.to_si, f.min, f.max};
    if (!out_ || !Here(f.key)) return;
    const std::string vk = f.value_key;
    const std::string hint = "is a time profile; address one knot, e.g. " + std::string(f.key) +
                             "." + vk + "[0] (value) or " + f.key + ".time_s[0] (time)";
    if (Last()) {
      *problem_ = hint;
      return;
    }
    const std::string& which = (*segs_)[pos_ + 1];
    std::size_t i = 0;
    if (pos_ + 3 != segs_->size() || (which != vk && which != "time_s") ||
        !ParseIndex((*segs_)[pos_ + 2], &i)) {
      *problem_ = hint;
      return;
    }
    Profile& p = *f.value;
    if (i >= p.time.size()) {
      *problem_ = "knot " + std::to_string(i) + " is out of range (" + f.key + " has " +
                  std::to_string(p.time.size()) + " knots)";
      return;
    }
    if (which == "time_s") {
      Found(&p.time[i], kUnit, kKnotTimeMin, kKnotTimeMax, "time_s",
            "knot time from the profile's start; knot times must stay strictly increasing");
    } else {
      Found(&p.value[i], f.to_si, f.min, f.max, f.value_key, f.doc);
    }
    out_->knot_time = which == "time_s";
    out_->knot_index = i;
    out_->profile = &p;
  }

  template <class S>
  void Visit(const Nested<S>& n) {
    if (!Here(n.key)) return;
    if (Last()) {
      *problem_ = "is a group of parameters, not one parameter";
      return;
    }
    Resolver sub(segs_, pos_ + 1, targets_, problem_);
    n.value->Serialize(&sub);
  }
  template <class S>
  void Visit(const NestedList<S>& n) {
    if (!Here(n.key)) return;
    if (pos_ + 2 >= segs_->size()) {
      *problem_ = "is a list of groups; address an element and a key, e.g. " +
                  std::string(n.key) + "[0].<key>";
      return;
    }
    const std::string& sel = (*segs_)[pos_ + 1];
    std::size_t i = 0;
    S* element = nullptr;
    if (ParseIndex(sel, &i)) {
      if (i >= n.value->size()) {
        *problem_ = "index " + std::to_string(i) + " is out of range (" + n.key + " has " +
                    std::to_string(n.value->size()) + " elements)";
        return;
      }
      element = &(*n.value)[i];
    } else {
      for (S& e : *n.value)
        if (ElementName(&e) == sel) {
          element = &e;
          break;
        }
      if (element == nullptr) return;
    }
    Resolver sub(segs_, pos_ + 2, targets_, problem_);
    element->Serialize(&sub);
  }

 private:
  bool Here(const char* key) const { return pos_ < segs_->size() && (*segs_)[pos_] == key; }
  bool Last() const { return pos_ + 1 == segs_->size(); }
  void NotReal(const char* key, const char* what) {
    if (out_ && Here(key) && Last())
      *problem_ = std::string("is ") + what + ", not a real-valued parameter";
  }
  void Found(double* v, double to_si, double min, double max, const char* key, const char* doc) {
    out_->value = v;
    out_->to_si = to_si;
    out_->min = min;
    out_->max = max;
    out_->unit = UnitOfKey(key);
    out_->doc = doc ? doc : "";
  }

  const std::vector<std::string>* segs_;
  std::size_t pos_;
  Targets targets_;
  ParameterRef* out_;  // targets_.real
  std::string* problem_;
};

// "unknown parameter '<path>' (did you mean ...?)" or "parameter '<path>' <problem>".
[[noreturn]] void ThrowUnresolved(const std::string& path, const std::string& problem,
                                  const std::vector<std::string>& candidates);

// Walks *config along `path` for the requested targets; `problem` says why a real parameter
// was not found (ResolveParameter's message).
template <class S>
void Walk(S* config, const std::string& path, Targets targets, std::string* problem) {
  const std::vector<std::string> segs = SplitParameterPath(path);
  Resolver resolver(&segs, 0, targets, problem);
  config->Serialize(&resolver);
}

}  // namespace parameter_path_internal

// All Quantity paths of `config` ("actuator.alpha_deg", "clutches[0].mu"), in Serialize
// order; with include_series also each Series element ("planetary.K[1]") and Grid cell
// ("map_Nm[1][0]").
template <class S>
std::vector<std::string> ListParameters(S* config, bool include_series = false) {
  std::vector<std::string> out;
  parameter_path_internal::Lister lister("", include_series, false, &out);
  config->Serialize(&lister);
  return out;
}

// Every real parameter `--set` and ResolveParameter accept: Quantities, Series elements, Grid
// cells and each profile knot (value and time), with named list elements (shift phases,
// clutches) by name ("powertrain.shift.phases.inertia.oncoming_force.F_n_N[1]").
// With `counts`, also the integer counts (orientation, N_interfaces) and their values.
template <class S>
std::vector<std::string> ListAllParameters(
    S* config, std::vector<std::pair<std::string, int>>* counts = nullptr) {
  std::vector<std::string> out;
  parameter_path_internal::Lister lister("", true, true, &out, true);
  lister.set_counts(counts);
  config->Serialize(&lister);
  return out;
}

// Resolves `dotted_path` to a Quantity (or a Series/Grid element) of *config. Throws
// InputError for an unknown path, naming the nearest valid paths.
template <class S>
ParameterRef ResolveParameter(S* config, const std::string& dotted_path) {
  ParameterRef ref;
  ref.path = dotted_path;
  std::string problem;
  parameter_path_internal::Targets targets;
  targets.real = &ref;
  parameter_path_internal::Walk(config, dotted_path, targets, &problem);
  if (ref.value != nullptr) return ref;
  std::vector<std::string> candidates;
  parameter_path_internal::Lister lister("", true, true, &candidates);
  config->Serialize(&lister);
  parameter_path_internal::ThrowUnresolved(dotted_path, problem, candidates);
}

// Resolves `path` to an integer count (e.g. "powertrain.wedge_actuators[0].hardware.clutch.
// N_interfaces"; list elements by index or name). Throws InputError "parameter '<path>' is not
// an integer count" when absent.
template <class S>
CountRef ResolveCount(S* config, const std::string& path) {
  CountRef ref;
  std::string problem;
  parameter_path_internal::Targets targets;
  targets.count = &ref;
  parameter_path_internal::Walk(config, path, targets, &problem);
  if (ref.value == nullptr) throw InputError("parameter '" + path + "' is not an integer count");
  return ref;
}

// Resolves `path` to a whole time profile ("bench.current",
// "powertrain.wedge_actuators.CB26.current"). Throws InputError "unknown profile '<path>' (did
// you mean ...?); profiles: ..." when absent.
template <class S>
ProfileRef ResolveProfile(S* config, const std::string& path) {
  ProfileRef ref;
  std::string problem;
  parameter_path_internal::Targets targets;
  targets.profile = &ref;
  parameter_path_internal::Walk(config, path, targets, &problem);
  if (ref.value) return ref;
  std::vector<std::string> all, unused;
  parameter_path_internal::Lister lister("", false, true, &unused, true);
  lister.set_profiles(&all);
  config->Serialize(&lister);
  throw InputError("unknown profile '" + path + "'" + DidYouMean(path, all) +
                   "; profiles: " + JoinList(all));
}

}  // namespace wedgeshift
