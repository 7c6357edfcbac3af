#pragma once
// Frequency-domain filter of a window of the camera orientation path
// (paper Eqs. 6-8 plus the sliding-window mean over one flapping period).
//
// Per rotation component over the window: remove a least-squares quadratic
// trend (the base flight path: turns, slow drift), mirror the residual evenly
// so the DFT sees a continuous periodic signal (no wrap-around jump at the
// window ends, which is where the online filter evaluates), cv::dft, apply
//   H(f) = 0                  for |f| > f_c   (Eq. 6: the high band, motor vibration, removed)
//   H(f) = sinc(f * T_flap)   for |f| <= f_c  (Eq. 7 low band, smoothed by a mean over one
//                                              flapping period T_flap = 1/f_flap)
// (the transfer function of a box mean of length T_flap, exact for a
// fractional number of frames, and zero at the flapping frequency), inverse
// DFT (Eq. 8) and add the trend back.

#include <vector>

#include "fwslam/core/types.h"

namespace fwslam {

/// Smoothed value at `index` of a window of 3-vectors sampled at fps.
/// cutoff_hz is f_c (> 0); mean_period_s is the box-mean length (0 = none).
Vec3 FilterPathAt(const std::vector<Vec3>& path, int index, double fps, double cutoff_hz,
                  double mean_period_s);

}  // namespace fwslam
