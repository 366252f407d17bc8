#pragma once
// Re-checks a config struct in memory as the strict reader checks a file (issue 11 §4, issue 6):
// after parameters were changed through ParameterRef (an optimiser, a fit, a study), every
// Quantity, Series element, Grid cell, Count and profile knot must lie in its range, profile
// times must be finite and strictly increasing, and every struct's Validate() must pass, before
// the next run. `converter.lambda[1]=0.99` passes its own range check but breaks the table's
// increasing axis: this is what catches it, instead of a run that burns its step budget.
//
//   CheckConfig(&scenario, "--set");   // throws InputError "--set: powertrain.converter: ..."
//
// The walk is the struct's own Serialize(), so nothing is listed twice. Cost: one pass over the
// fields plus the Validate() calls, a few µs for a powertrain scenario (tests/bench).
#include <cmath>
#include <string>
#include <type_traits>
#include <algorithm>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "core/common/field.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {
namespace config_check_internal {

template <class S, class = void>
struct HasValidate : std::false_type {};
template <class S>
struct HasValidate<S, std::void_t<decltype(std::declval<const S&>().Validate(
                          std::declval<const std::string&>()))>> : std::true_type {};

class Checker {
 public:
  // `where` as for Validate(): "<label>" at the root, "<label>: a.b" below it. `focus`: when
  // not null, only the nested structs on these paths (split, from this struct down) are
  // entered; every field of each struct on the way is still checked, and its Validate() run.
  explicit Checker(std::string where, const std::vector<std::vector<std::string>>* focus = nullptr)
      : where_(std::move(where)), focus_(focus) {}

  void Visit(const Quantity& q) { InRange(q.key, *q.value, q.to_si, q.min, q.max, q.doc); }
  void Visit(const Count& c) {
    if (*c.value < c.min || *c.value > c.max)
      throw InputError(Where(c.key) + ": " + std::to_string(*c.value) +
                       " is out of range " + RangeText(c.min, c.max, "") + Doc(c.doc));
  }
  void Visit(const Series& s) {
    for (std::size_t i = 0; i < s.value->size(); ++i)
      InRange(IndexKey(s.key, i), (*s.value)[i], s.to_si, s.min, s.max, s.doc);
  }
  void Visit(const Grid& g) {
    for (std::size_t r = 0; r < g.value->size(); ++r)
      for (std::size_t c = 0; c < (*g.value)[r].size(); ++c)
        InRange(IndexKey(IndexKey(g.key, r), c), (*g.value)[r][c], g.to_si, g.min, g.max, g.doc);
  }
  void Visit(const ProfileField& f) {
    const Profile& p = *f.value;
    const std::string key = f.key;
    if (p.time.empty() || p.time.size() != p.value.size())
      throw InputError(Where(key) + ": a profile needs equally many times and "
                       "values, at least one");
    for (std::size_t i = 0; i < p.time.size(); ++i) {
      const std::string tk = IndexKey(key + ".time_s", i);
      InRange(tk, p.time[i], 1.0, parameter_path_internal::kKnotTimeMin,
              parameter_path_internal::kKnotTimeMax, nullptr);
      if (i > 0 && !(p.time[i] > p.time[i - 1]))
        throw InputError(Where(tk) + ": " + FormatNumber(p.time[i]) +
                         (p.time[i] == p.time[i - 1] ? " repeats " : " goes back from ") +
                         FormatNumber(p.time[i - 1]) + "; time must be strictly increasing");
      InRange(IndexKey(key + "." + f.value_key, i), p.value[i], f.to_si, f.min, f.max, f.doc);
    }
  }
  template <class S>
  void Visit(const Nested<S>& n) {
    std::vector<std::vector<std::string>> sub;
    if (!Enter(n.key, &sub)) return;
    Check(n.value, Where(n.key), focus_ ? &sub : nullptr);
  }
  void Visit(const Nested<NoKeys>&) {}
  template <class S>
  void Visit(const NestedList<S>& n) {
    std::vector<std::vector<std::string>> sub;
    if (!Enter(n.key, &sub)) return;
    for (std::size_t i = 0; i < n.value->size(); ++i) {
      S* e = &(*n.value)[i];
      // Element selector of the focus paths: its index or its name.
      std::vector<std::vector<std::string>> mine;
      bool whole = false;
      if (focus_) {
        const std::string name = parameter_path_internal::ElementName(e);
        for (const auto& p : sub) {
          std::size_t k = 0;
          if (p.empty()) whole = true;
          else if ((ParseIndex(p[0], &k) && k == i) || (!name.empty() && p[0] == name))
            mine.emplace_back(p.begin() + 1, p.end());
        }
        if (!whole && mine.empty()) continue;
      }
      Check(e, Where(IndexKey(n.key, i)), focus_ && !whole ? &mine : nullptr);
    }
  }
  template <class F>
  void Visit(const F&) {}  // Text, Choice, Flag, TextList: not reachable by ParameterRef

  template <class S>
  static void Check(S* s, const std::string& where,
                    const std::vector<std::vector<std::string>>* focus = nullptr) {
    Checker sub(where, focus);
    s->Serialize(&sub);
    if constexpr (HasValidate<S>::value) s->Validate(where);
  }

 private:
  // "<label>: key" at the root (the label is a file, "--set" or a caller's name such as
  // "point", never a key path), "<label>: a.b.key" below it.
  std::string Where(const std::string& key) const {
    return where_.find(": ") == std::string::npos ? where_ + ": " + key : FieldWhere(where_, key);
  }

  // Whether to enter child `key`: yes without focus, else when a focus path continues through
  // it; *sub gets those paths past `key` (for a list, starting with the element selector).
  bool Enter(const char* key, std::vector<std::vector<std::string>>* sub) const {
    if (!focus_) return true;
    bool any = false;
    for (const auto& p : *focus_) {
      if (p.empty() || p[0] != key) continue;
      any = true;
      sub->emplace_back(p.begin() + 1, p.end());
    }
    return any;
  }
  static std::string Doc(const char* doc) {
    return doc && *doc ? " (" + std::string(doc) + ")" : std::string();
  }
  void InRange(const std::string& key, double si, double to_si, double min, double max,
               const char* doc) const {
    // Fast path: inside the range converted to SI (a product, no formatting). Only a value
    // at or past a bound takes the exact key-unit test the reader makes.
    if (si > min * to_si && si < max * to_si) return;  // false for NaN
    const double v = ToKeyUnits(si, to_si);
    if (v >= min && v <= max) return;
    throw InputError(Where(key) + ": " + FormatNumber(v) + " is out of range " +
                     RangeText(min, max, UnitOfKey(key.substr(0, key.find('[')))) + Doc(doc));
  }
  std::string where_;
  const std::vector<std::vector<std::string>>* focus_;
};

}  // namespace config_check_internal

// Throws InputError "<label>: <key.path>: <what>" for the first value a file could not hold.
template <class S>
void CheckConfig(S* config, const std::string& label) {
  config_check_internal::Checker::Check(config, label);
}

// The same, limited to what `changed` parameter paths (as ResolveParameter takes them) can
// break: every struct on each path is checked (its own fields and its Validate()), structs off
// the paths are skipped. For the optimisers' x -> set -> run loop, where only a few known
// parameters change between runs (a fraction of the full check's cost, tests/bench).
template <class S>
void CheckConfigAlong(S* config, const std::string& label,
                      const std::vector<std::vector<std::string>>& changed_split) {
  config_check_internal::Checker::Check(config, label, &changed_split);
}

}  // namespace wedgeshift
