#pragma once
// Flapping-frequency estimation (paper Sec. III.B, after Eq. 5).
//
// Two estimates over a sliding window of the most recent frames:
//  - period segmentation of the feature jitter acceleration (Eq. 5). Eq. 5
//    takes a magnitude, which rectifies a mostly one-dimensional oscillation
//    and doubles its apparent frequency (8 Hz flapping would then show at
//    16 Hz, aliased to 14 Hz at 30 fps). We therefore segment the SIGNED
//    projection of the mean acceleration vector on its dominant direction
//    (principal axis over the window): one upward zero crossing per flap.
//  - the spectral peak of the inter-frame camera rotation (the signed
//    counterpart of d(t), Eq. 3-4) in the flapping band, Hann window,
//    zero-padded DFT, peak interpolated on a parabola.
// The two cross-check each other; "no flapping" is reported when the band
// peak is too weak (amplitude or peak-to-median ratio).

#include <deque>

#include "fwslam/core/types.h"

namespace fwslam {

struct FlappingEstimatorConfig {
  double band_low_hz = 4.0;             ///< Flapping band, Hz (U-Dove flaps at 6-10 Hz).
  double band_high_hz = 15.0;           ///< Clipped at the Nyquist frequency.
  double window_s = 3.0;                ///< Sliding analysis window, seconds.
  double min_window_s = 0.5;            ///< No estimate before this much signal, seconds.
  double min_amplitude_deg = 0.15;      ///< Weaker rotation oscillation = no flapping, degrees.
  double min_peak_ratio = 6.0;          ///< Band peak power / median band power for a detection.
  double cross_check_tolerance_hz = 1.0;///< Segmentation kept when within this of the spectrum.
  int dft_size = 512;                   ///< Zero-padded DFT length (frequency grid fps/dft_size).
  double hysteresis = 0.3;              ///< Zero-crossing hysteresis, fraction of the signal std.
  void Check() const;
};

struct FlappingEstimate {
  bool ready = false;             ///< Enough signal (min_window_s) for an estimate.
  bool flapping = false;          ///< A flapping oscillation was detected.
  double frequency_hz = 0.0;      ///< The estimate used as cutoff f_c (0 without flapping).
  double spectral_hz = 0.0;       ///< Spectral peak of the rotation in the band (0 if none).
  double segmentation_hz = 0.0;   ///< Period segmentation of the signed a(t) (0 if none).
  double amplitude_deg = 0.0;     ///< Angular amplitude of the band peak.
  bool cross_check_ok = false;    ///< Both estimates agree within the tolerance.
};

class FlappingEstimator {
 public:
  FlappingEstimator(const FlappingEstimatorConfig& config, double fps);

  /// Inter-frame rotation (axis-angle, radians, between frames t-1 and t).
  void PushRotation(const Vec3& rotation_rad);
  /// Mean second-difference vector of the tracked points at frame t, pixels.
  void PushAcceleration(const Vec2& acceleration_px);
  /// Estimate over the current window.
  FlappingEstimate Estimate() const;

 private:
  double SpectralPeak(double* amplitude_deg, double* peak_ratio) const;
  double SegmentationFrequency() const;

  FlappingEstimatorConfig config_;
  double fps_;
  size_t window_frames_;
  std::deque<Vec3> rotations_;
  std::deque<Vec2> accelerations_;
};

}  // namespace fwslam
