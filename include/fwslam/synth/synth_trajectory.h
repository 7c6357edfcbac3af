#pragma once
// The camera motion of a synthetic flapping-wing flight: a smooth base path
// (preset shape, constant speed, coordinated-turn bank, slow altitude wave)
// plus flapping and motor-vibration jitter. Every quantity can be queried at
// any time t (s), so renders at sub-exposure times and the written ground
// truth come from the same functions.
//
// Jitter composition (also written in jitter.csv's header):
//   R_w_c_true = R_w_c_smooth * Exp(flap_rotation) * Exp(vibration_rotation)
//   p_w_true   = p_w_smooth + R_w_c_smooth * translation
// with the rotations as axis-angle vectors (rad) and the translation (m) in
// the smooth camera frame (x right, y down, z forward).

#include <vector>

#include "fwslam/core/types.h"
#include "fwslam/synth/synth_options.h"

namespace fwslam {

struct JitterSample {
  Vec3 flap_rotation = Vec3::Zero();       ///< Axis-angle, rad, camera frame.
  Vec3 vibration_rotation = Vec3::Zero();  ///< Axis-angle, rad, camera frame.
  Vec3 translation = Vec3::Zero();         ///< m, smooth camera frame.
};

class SynthTrajectory {
 public:
  explicit SynthTrajectory(const SynthOptions& options);

  /// Jitter-free camera pose T_w_c at time t.
  SE3 SmoothPose(double t) const;
  /// The jitter at time t (zero when jitter is disabled).
  JitterSample Jitter(double t) const;
  /// The true camera pose T_w_c at time t: SmoothPose composed with Jitter.
  SE3 TruePose(double t) const;
  /// Instantaneous flapping frequency at t, Hz (the derivative of the phase).
  double FlapFrequency(double t) const;
  /// Flapping phase at t, rad (the integral of 2*pi*FlapFrequency).
  double FlapPhase(double t) const;

  double Duration() const { return duration_; }
  double Speed() const { return speed_; }
  /// 3D length of the smooth path over [0, Duration()], m.
  double PathLength() const { return path_length_; }
  /// The motor vibration frequencies drawn for this seed, Hz.
  const std::vector<double>& VibrationFrequencies() const { return vibration_hz_; }
  /// Horizontal bounding box of the smooth path over [0, Duration()], m.
  void HorizontalBounds(Vec2* min_xy, Vec2* max_xy) const;

 private:
  struct Vibration {
    double hz = 0;
    Vec3 rotation_amplitude = Vec3::Zero();
    Vec3 rotation_phase = Vec3::Zero();
    Vec3 translation_amplitude = Vec3::Zero();
    Vec3 translation_phase = Vec3::Zero();
  };

  double Heading(double s) const;    // rad, ENU (0 = east)
  double Curvature(double s) const;  // 1/m
  Vec2 HorizontalPosition(double s) const;
  double Altitude(double t) const;
  double ClimbRate(double t) const;

  SynthOptions options_;
  double duration_ = 0, speed_ = 0, length_ = 0, path_length_ = 0;
  // Heading profile psi(u) = turn_ * smootherstep((u - turn_start_) / turn_width_), u = s / length_,
  // or circle_curvature_ * s; a figure eight flies two such circles, the
  // second turning the other way (figure8_transition_ m of roll reversal at
  // the crossing), and passes over its start at half time.
  bool circle_ = false;
  bool figure8_ = false;
  double figure8_transition_ = 0;  // m
  double circle_curvature_ = 0, max_curvature_ = 0;  // 1/m
  double turn_ = 0, turn_start_ = 0, turn_width_ = 1;
  // Horizontal positions on a fine arc-length grid (Hermite-interpolated).
  double grid_s0_ = 0, grid_ds_ = 0;
  std::vector<Vec2> grid_xy_;
  Mat3 R_b_c_ = Mat3::Identity();
  double altitude_phase_ = 0;
  // Flapping: frequency drift terms and phases.
  double flap_mean_hz_ = 0, flap_half_range_hz_ = 0;
  double drift_omega_[2] = {0, 0}, drift_weight_[2] = {0, 0}, drift_phase_[2] = {0, 0};
  double flap_phase0_ = 0, harmonic_phase_ = 0, yaw_phase_ = 0, roll_phase_ = 0, heave_phase_ = 0;
  double amplitude_omega_ = 0, amplitude_phase_ = 0;
  std::vector<Vibration> vibrations_;
  std::vector<double> vibration_hz_;
};

}  // namespace fwslam
