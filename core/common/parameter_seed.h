#pragma once
// Parameters as inputs of the templated RHS (issue 7): every physics function reads a model
// parameter through Par<T>(p.field). With T = double, or the Jacobian's AD, that is the field
// itself, a double (the plain simulation's arithmetic is unchanged, bit for bit and in cost).
// With T = SensAD it is an AutoDiff scalar whose derivative is the unit vector of that
// parameter when the field's address was seeded by a ParameterSeedScope on this thread, and a
// zero vector otherwise. So ∂f/∂p comes out of the same AutoDiff evaluation as ∂f/∂x, and the
// reset maps, root functions and signals written with Par<T> give their parameter derivatives
// the same way (no finite differences anywhere). Write `const auto v = Par<T>(p.v)`: the
// type follows the scalar.
//
// Parameters are addressed by the address of the SI double inside the config struct, which is
// what ResolveParameter (core/common/parameter_path.h) returns for a dotted name, so any
// Quantity or profile knot reachable by name can be seeded without naming it in the model.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "core/common/autodiff.h"

namespace wedgeshift {

namespace parameter_seed_internal {
// Which parameter an address is: an open-addressing table of the seeded addresses, so Par
// finds one in a probe or two instead of comparing with every seeded address (Par runs ≈ 120
// times per SensAD evaluation of the powertrain; the linear search was 10 % of a gradient).
inline constexpr int kSlots = 64;  // a power of two, at least twice kMaxSensDirections
static_assert(kSlots >= 2 * kMaxSensDirections, "the table must stay at most half full");
inline int SlotOf(const double* p) {
  const auto h = static_cast<unsigned long long>(reinterpret_cast<std::uintptr_t>(p) >> 3);
  return static_cast<int>((h * 0x9E3779B97F4A7C15ull) >> 58);  // the top 6 bits
}
struct Seeds {
  const std::vector<const double*>* addresses = nullptr;
  int offset = 0;      // derivative index of parameter 0
  int directions = 0;  // length of every derivative vector
  std::vector<char>* read = nullptr;  // optional: read[k] = 1 once parameter k was read
  const double* slot_address[kSlots] = {};
  int slot_index[kSlots] = {};
  void Build() {
    const std::vector<const double*>& a = *addresses;
    // More addresses than derivative directions cannot be seeded anyway (kMaxSensDirections).
    if (a.size() > static_cast<std::size_t>(kSlots / 2))
      throw std::invalid_argument("ParameterSeedScope: " + std::to_string(a.size()) +
                                  " addresses, at most " + std::to_string(kSlots / 2));
    for (std::size_t k = 0; k < a.size(); ++k) {
      int h = SlotOf(a[k]);
      while (slot_address[h] != nullptr && slot_address[h] != a[k]) h = (h + 1) & (kSlots - 1);
      if (slot_address[h] == a[k]) continue;  // the same address twice: the first wins
      slot_address[h] = a[k];
      slot_index[h] = static_cast<int>(k);
    }
  }
  // Parameter index of address p, or −1.
  int Find(const double* p) const {
    for (int h = SlotOf(p);; h = (h + 1) & (kSlots - 1)) {
      if (slot_address[h] == p) return slot_index[h];
      if (slot_address[h] == nullptr) return -1;
    }
  }
};
inline thread_local const Seeds* active = nullptr;
}  // namespace parameter_seed_internal

// While alive, Par<SensAD>(field) gives parameter k (field at addresses[k]) the unit
// derivative offset + k in vectors of length `directions`, and every other field a zero vector
// of that length (not an empty one: Eigen's AutoDiff resizes an empty operand only when it is
// a plain AutoDiffScalar, not inside an expression, where sizes must already agree). Scopes
// nest (the inner one wins). Every SensAD evaluation of a model runs inside one.
class ParameterSeedScope {
 public:
  // `read` (optional, addresses.size() entries): marks each parameter the evaluations read, so
  // a caller can tell a parameter the model never reads through Par (its derivative would be a
  // silent zero) from one whose derivative is zero.
  ParameterSeedScope(const std::vector<const double*>& addresses, int offset, int directions,
                     std::vector<char>* read = nullptr)
      : previous_(parameter_seed_internal::active) {
    seeds_.addresses = &addresses;
    seeds_.offset = offset;
    seeds_.directions = directions;
    seeds_.read = read;
    seeds_.Build();
    parameter_seed_internal::active = &seeds_;
  }
  ~ParameterSeedScope() { parameter_seed_internal::active = previous_; }
  ParameterSeedScope(const ParameterSeedScope&) = delete;
  ParameterSeedScope& operator=(const ParameterSeedScope&) = delete;

 private:
  parameter_seed_internal::Seeds seeds_;
  const parameter_seed_internal::Seeds* previous_;
};

// The scalar a parameter is read as: SensAD in a sensitivity evaluation, else double.
template <typename T>
using ParScalar = std::conditional_t<std::is_same_v<T, SensAD>, SensAD, double>;

// The parameter `v` (a field of a config struct, by reference: its address is its identity).
template <typename T>
inline ParScalar<T> Par(const double& v) {
  if constexpr (std::is_same_v<T, SensAD>) {
    const parameter_seed_internal::Seeds* s = parameter_seed_internal::active;
    // Built in place and returned through the one named object (so the copy is elided: Par
    // runs for every parameter read of every SensAD evaluation, and a SensAD is 272 bytes).
    SensAD r(v);
    if (s) {
      r.derivatives().setZero(s->directions);
      const int k = s->Find(&v);
      if (k >= 0) {
        if (s->read) (*s->read)[k] = 1;
        r.derivatives()(s->offset + k) = 1.0;
      }
    }
    return r;
  } else {
    return v;
  }
}

// True while a sensitivity scope on this thread seeds one of the `count` doubles from `first`
// (a table's values): a function can then read them through Par, and keep its double
// arithmetic (bit for bit, and cheaper) when none is seeded.
inline bool AnySeeded(const double* first, std::size_t count) {
  const parameter_seed_internal::Seeds* s = parameter_seed_internal::active;
  if (!s || count == 0) return false;
  const std::less<const double*> lt;
  for (const double* a : *s->addresses)
    if (!lt(a, first) && lt(a, first + count)) return true;
  return false;
}
inline bool AnySeeded(const std::vector<double>& v) { return AnySeeded(v.data(), v.size()); }
inline bool IsSeeded(const double& v) { return AnySeeded(&v, 1); }

// A value whose derivatives with respect to the seeded parameters are known (`d[k]` for
// parameter k, e.g. an event time's dτ/dp), as the scalar T: with SensAD in the active scope's
// layout (the other directions zero), else the plain value.
template <typename T>
inline ParScalar<T> KnownGradient(double v, const std::vector<double>& d) {
  if constexpr (std::is_same_v<T, SensAD>) {
    const parameter_seed_internal::Seeds* s = parameter_seed_internal::active;
    if (!s) return SensAD(v);
    SensDerivVector dv = SensDerivVector::Zero(s->directions);
    for (std::size_t k = 0; k < d.size() && s->offset + static_cast<int>(k) < s->directions; ++k)
      dv(s->offset + static_cast<int>(k)) = d[k];
    return SensAD(v, dv);
  } else {
    (void)d;
    return v;
  }
}

}  // namespace wedgeshift
