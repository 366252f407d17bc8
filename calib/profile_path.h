#pragma once
// Dotted paths to the time-profile inputs of a config ("bench.current", "powertrain.throttle",
// "powertrain.wedge_actuators.CB26.current"): where a fit feeds a logged signal into the
// model. The twin of core/common/parameter_path.h, for ProfileField instead of Quantity.
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/common/field.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

struct ProfileRef {
  Profile* value = nullptr;
  std::string value_key;  // e.g. "plate_speed_rpm": the unit its values are written in
  double to_si = 1.0;
  double min = 0.0, max = 0.0;  // value range in value_key units
};

namespace profile_path_internal {

class Finder {
 public:
  Finder(const std::vector<std::string>* segs, std::size_t pos, ProfileRef* out,
         std::vector<std::string>* all, std::string prefix)
      : segs_(segs), pos_(pos), out_(out), all_(all), prefix_(std::move(prefix)) {}
  void Visit(const ProfileField& f) {
    all_->push_back(JoinKey(prefix_, f.key));
    if (pos_ + 1 == segs_->size() && (*segs_)[pos_] == f.key)
      *out_ = ProfileRef{f.value, f.value_key, f.to_si, f.min, f.max};
  }
  template <class S>
  void Visit(const Nested<S>& n) {
    const bool here = pos_ + 1 < segs_->size() && (*segs_)[pos_] == n.key;
    Finder sub(segs_, here ? pos_ + 1 : segs_->size(), out_, all_, JoinKey(prefix_, n.key));
    n.value->Serialize(&sub);
  }
  template <class S>
  void Visit(const NestedList<S>& n) {
    for (std::size_t i = 0; i < n.value->size(); ++i) {
      S* e = &(*n.value)[i];
      const std::string name = parameter_path_internal::ElementName(e);
      const std::string label = name.empty() ? IndexKey(n.key, i) : JoinKey(n.key, name);
      bool here = pos_ + 2 < segs_->size() && (*segs_)[pos_] == n.key;
      if (here) {
        std::size_t idx = 0;
        const std::string& sel = (*segs_)[pos_ + 1];
        here = (ParseIndex(sel, &idx) && idx == i) || (!name.empty() && sel == name);
      }
      Finder sub(segs_, here ? pos_ + 2 : segs_->size(), out_, all_, JoinKey(prefix_, label));
      e->Serialize(&sub);
    }
  }
  template <class F>
  void Visit(const F&) {}

 private:
  const std::vector<std::string>* segs_;
  std::size_t pos_;
  ProfileRef* out_;
  std::vector<std::string>* all_;
  std::string prefix_;
};

}  // namespace profile_path_internal

// Throws InputError "unknown profile '<path>' (did you mean ...?); profiles: ..." when absent.
template <class S>
ProfileRef ResolveProfile(S* config, const std::string& path) {
  const std::vector<std::string> segs = SplitParameterPath(path);
  ProfileRef ref;
  std::vector<std::string> all;
  profile_path_internal::Finder f(&segs, 0, &ref, &all, "");
  config->Serialize(&f);
  if (ref.value) return ref;
  throw InputError("unknown profile '" + path + "'" + DidYouMean(path, all) +
                   "; profiles: " + JoinList(all));
}

}  // namespace wedgeshift
