#pragma once
// The shift-quality jerk (MODEL.md §4, issue 20 §4): the vehicle acceleration a_v through a
// second-order Butterworth low-pass, as an accelerometer with an anti-alias filter measures it,
//     ä_f + 2 ζ ω_c ȧ_f + ω_c² a_f = ω_c² a_v,   jerk j = ȧ_f,
// with its two states (a_f, j) inside the ODE. A hybrid model's acceleration steps at a lock or
// a break-away, so the raw jerk is a Dirac pulse whose sampled value depends on the output rate
// (issue 20 §2: 299 → 1704 m/s³ from 1 kHz to 200 kHz); the filtered jerk is a continuous state,
// its RMS a quadrature (∫ j² dt, also a state) and its peak a smooth maximum, so the metrics do
// not depend on sample_rate_Hz and are continuous in the calibration while the event sequence
// is unchanged.
// f_c = 15 Hz: inside the 10–20 Hz MODEL.md §4 asks for; it passes the driveline's shaft mode
// (≈ 6 Hz with Table 2) and the shift's own transients (tens of ms), and removes what a
// passenger does not feel. ζ = 1/√2 (Butterworth: flat pass band, no overshoot of its own
// beyond 4 %).
#include <cmath>

namespace wedgeshift {

inline constexpr double kJerkFilterHz = 15.0;
inline constexpr double kJerkFilterZeta = 0.70710678118654752;

// (ȧ_f, j̇) of the filter for input a_v at states (a_f, j).
template <typename T>
void JerkFilterRhs(const T& a_v, const T& a_f, const T& j, T* a_f_dot, T* j_dot) {
  constexpr double w = 2.0 * 3.14159265358979323846 * kJerkFilterHz;
  *a_f_dot = j;
  *j_dot = (w * w) * (a_v - a_f) - (2.0 * kJerkFilterZeta * w) * j;
}

}  // namespace wedgeshift
