#pragma once
// Logs onto model time: linear resampling with gap masks, and logged inputs turned into the
// piecewise-linear profiles that drive the model (few knots: every knot is an integrator
// restart, core/common/profile.h).
#include <cstddef>
#include <vector>

namespace wedgeshift {

// Linear interpolation of (t, v) at each tq. NaN where tq lies outside [t.front(), t.back()]
// or where one of the two samples around tq is NaN (a gap). t strictly increasing.
std::vector<double> ResampleLinear(const std::vector<double>& t, const std::vector<double>& v,
                                   const std::vector<double>& tq);

// Running median over an odd window (window 1: copy). NaNs are skipped inside the window; a
// window of only NaNs gives NaN.
std::vector<double> MedianFilter(const std::vector<double>& v, int window);

// Douglas–Peucker: indices of the samples to keep so that the polyline through them misses no
// sample by more than `tolerance` (first and last always kept). NaN samples are skipped (the
// line bridges gaps). Returns the kept indices, increasing.
std::vector<std::size_t> SimplifyPolyline(const std::vector<double>& t,
                                          const std::vector<double>& v, double tolerance);

// A signal's own sample-to-sample scatter σ̂: 1.4826 MAD of its second differences / √6
// (white noise of σ has second differences of variance 6σ²; the slow part of a signal logged
// at kHz adds little, and its steps hit a few samples, which the median ignores). NaNs are
// skipped. 0 for a noise-free (e.g. quantised command) signal.
double NoiseScatter(const std::vector<double>& v);

// Douglas–Peucker knots for a driving signal (calib/fit_model.h): `tolerance` < 0 means "from
// the signal's own scatter": 5 σ̂ (NoiseScatter), or, for a noise-free quantised signal, 0.6 of
// its smallest step (its resolution). Why 5: DP anchors its lines on samples, each up to ~3 σ
// off in a log of 10³ samples, so a sample's distance to such a line reaches ~3 σ + 3 σ by
// noise alone; at 3 σ̂ a noisy constant plate speed (σ 0.3 rpm, 1500 samples) kept 133 knots,
// at 4 σ̂ 41, at 5 σ̂ 2 (the constant). Features above 5 σ̂ stay. Then, while more than `max_knots` (> 0) are kept, the
// tolerance grows by 1.5×. *used gets the tolerance applied. Every knot is an integrator restart
// and every noisy knot a fitted-away noise sample: a measured current must not become 800 knots.
std::vector<std::size_t> DriveKnots(const std::vector<double>& t, const std::vector<double>& v,
                                    double tolerance, int max_knots, double* used);

// Least-squares values at the knot times of the piecewise-linear function through them that
// best fits the samples (NaNs skipped): DP's knots sit on noisy samples, this puts them through
// the data (a noisy constant becomes its mean). knot_t strictly increasing, each interval with
// data.
std::vector<double> FitPolylineValues(const std::vector<double>& t, const std::vector<double>& v,
                                      const std::vector<double>& knot_t);

// Covariance (K × K, row-major, signal units²) of FitPolylineValues' knot values from the
// samples' own scatter: the least-squares estimate on the hat basis A has Cov = s² (AᵀA)⁻¹,
// s = 1.4826 MAD of the samples about the polyline `knot_v` (robust: spikes a median filter
// removed do not count), over N − K degrees of freedom. A driving signal's noise reaches the
// fitted parameters through these values (errors in variables; calib/fit.h).
std::vector<double> PolylineValueCovariance(const std::vector<double>& t,
                                            const std::vector<double>& v,
                                            const std::vector<double>& knot_t,
                                            const std::vector<double>& knot_v);

}  // namespace wedgeshift
