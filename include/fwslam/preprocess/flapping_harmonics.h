#pragma once
// The flapping oscillation of the orientation path, fitted locally as a sum
// of harmonics of the flapping frequency (the paper's periodic jitter of
// Sec. III.B, modelled instead of only filtered).
//
// Why: the path filter (path_filter.h) evaluates its window three frames
// from the newest one. There its mirror extension continues the flapping
// sinusoid with the wrong phase, and a frequency drifting inside the window
// spreads the flapping line below f_c where the period mean only partly
// removes it; both leave 6-12 % of the jitter in the virtual camera. A
// least-squares fit of a local trend plus harmonics of the flapping
// frequency over a few periods around each sample sees no window end in the
// middle of a period and follows the drift; the path filter then runs on the
// path without them.
//
// Per sample k of the window: samples within `periods` flapping periods of k
// (clipped to the window, so near the newest frame the span is one-sided)
// are fitted, all three axes sharing one frequency refined around the
// estimate (the estimator's window is seconds long and lags a drift):
//   x(s) = trend_degree polynomial + sum_h a_h sin(2 pi h f s) + b_h cos(2 pi h f s),
// leaving out a harmonic that aliases, at the frame rate, within the fit's
// frequency resolution of 0 Hz or of a lower harmonic (2 x 10 Hz shows at
// 10 Hz at 30 fps). Measurements: docs/benchmarks.md, 2026-12-22.

#include <vector>

#include "fwslam/core/types.h"

namespace fwslam {

struct FlappingHarmonicsConfig {
  /// Harmonics of the flapping frequency fitted (1 = the fundamental only,
  /// 0 = none: the path filter sees the path as measured). Off by default
  /// for now: 2 halves the residual jitter (docs/benchmarks.md) but on
  /// sharp_flap8 the smoother first frames let the monocular initializer
  /// accept a low-parallax start whose scale then collapses (ATE 0.13 ->
  /// 7.4 m); on once initialization refuses such starts (issue #18).
  int harmonics = 0;
  int trend_degree = 1;          ///< Degree of the local trend polynomial.
  double periods = 2.0;          ///< Half-span of each local fit, flapping periods.
  double frequency_search = 0.25;///< The frequency is refined within +- this fraction of the estimate
                                 ///< (the estimate lags 6 s drifts over 6-10 Hz by up to 1 Hz).
  int frequency_steps = 9;       ///< Grid of the refinement (then a parabola through the best three).
  void Check() const;
};

/// The path (3-vectors sampled at fps) with the fitted flapping harmonics
/// removed at every sample. flap_hz > 0.
std::vector<Vec3> RemoveFlappingHarmonics(const std::vector<Vec3>& path, double fps, double flap_hz,
                                          const FlappingHarmonicsConfig& config);

}  // namespace fwslam
