#pragma once
// Integer counts by dotted path (e.g. "powertrain.wedge_actuators[0].hardware.clutch.
// N_interfaces"): core/common/parameter_path.h addresses real Quantities only; a study's plate
// count is a Count field. Same walk over Serialize(), same list addressing (index or name).
#include <string>
#include <vector>

#include "core/common/parameter_path.h"

namespace wedgeshift {

struct CountRef {
  int* value = nullptr;
  int min = 0, max = 0;
};

namespace count_path_internal {

class CountResolver {
 public:
  CountResolver(const std::vector<std::string>* segs, std::size_t pos, CountRef* out)
      : segs_(segs), pos_(pos), out_(out) {}
  void Visit(const Count& c) {
    if (pos_ + 1 == segs_->size() && (*segs_)[pos_] == c.key) {
      out_->value = c.value;
      out_->min = c.min;
      out_->max = c.max;
    }
  }
  template <class S>
  void Visit(const Nested<S>& n) {
    if (pos_ + 1 >= segs_->size() || (*segs_)[pos_] != n.key) return;
    CountResolver sub(segs_, pos_ + 1, out_);
    n.value->Serialize(&sub);
  }
  template <class S>
  void Visit(const NestedList<S>& n) {
    if (pos_ + 2 >= segs_->size() || (*segs_)[pos_] != n.key) return;
    const std::string& sel = (*segs_)[pos_ + 1];
    std::size_t i = 0;
    S* e = nullptr;
    if (ParseIndex(sel, &i)) {
      if (i < n.value->size()) e = &(*n.value)[i];
    } else {
      for (S& x : *n.value)
        if (parameter_path_internal::ElementName(&x) == sel) e = &x;
    }
    if (e == nullptr) return;
    CountResolver sub(segs_, pos_ + 2, out_);
    e->Serialize(&sub);
  }
  template <class F>
  void Visit(const F&) {}

 private:
  const std::vector<std::string>* segs_;
  std::size_t pos_;
  CountRef* out_;
};

}  // namespace count_path_internal

// Throws InputError "parameter '<path>' is not an integer count" when absent.
template <class S>
CountRef ResolveCount(S* config, const std::string& path) {
  const std::vector<std::string> segs = SplitParameterPath(path);
  CountRef ref;
  count_path_internal::CountResolver r(&segs, 0, &ref);
  config->Serialize(&r);
  if (ref.value == nullptr) throw InputError("parameter '" + path + "' is not an integer count");
  return ref;
}

}  // namespace wedgeshift
