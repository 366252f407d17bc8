#pragma once
// One row of a model's signals, each written once with its name and its value (issue 7: no
// second list of names kept in step by position). A row collects values only (no string work
// per row); the same code run once with a names list collects the column names instead, so
// names and values cannot drift apart.
#include <string>
#include <vector>

namespace wedgeshift {

template <typename T>
class SignalRow {
 public:
  // `names` non-null: also record each signal's name (what SignalNames() returns).
  explicit SignalRow(std::vector<T>* values, std::vector<std::string>* names = nullptr)
      : values_(values), names_(names) {}
  // A signal named `name` (unit-suffixed, e.g. "engine_speed_rpm").
  void Add(const char* name, const T& value) {
    if (names_) names_->push_back(name);
    values_->push_back(value);
  }
  // A signal of one component: `owner` + `suffix`, e.g. "CB26" + "_F_n_N".
  void Add(const std::string& owner, const char* suffix, const T& value) {
    if (names_) names_->push_back(owner + suffix);
    values_->push_back(value);
  }

 private:
  std::vector<T>* values_;
  std::vector<std::string>* names_;
};

}  // namespace wedgeshift
