#pragma once
// The root functions of an actuator unit (WedgeUnit, HydraulicUnit) on the scalar of the call:
// on double the unit's plain functions (what the plain run has always evaluated, bit for bit),
// on SensAD its templated ones (their gradients give dτ/dp, issue 7). One rule for every kind.
#include <type_traits>

namespace wedgeshift {

template <typename T, typename Unit>
void UnitRoots(const Unit& unit, const T* x, T* g) {
  if constexpr (std::is_same_v<T, double>) unit.Roots(x, g);
  else unit.template RootsT<T>(x, g);
}

}  // namespace wedgeshift
