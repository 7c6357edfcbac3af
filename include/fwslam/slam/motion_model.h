#pragma once
// Tracking's motion model: the constant-velocity prediction T_cur_last of the
// last two tracked frames, with the stabilizer's measured inter-frame rotation
// in place of the velocity's rotation when there is one (flapping reverses the
// pitch rate every half wing beat, which a constant velocity cannot follow).
//
// The velocity is constant in time, not per frame: measured over the time
// step between the two frames it comes from, it is scaled to the step of the
// frame it predicts, so a camera that drops frames (a gap of three periods)
// predicts three periods of motion. Used by the tracking thread only.

#include <optional>

#include "fwslam/core/types.h"

namespace fwslam {

class MotionModel {
 public:
  bool HasVelocity() const { return velocity_.has_value(); }
  /// T_cur_last for a frame dt_s seconds after the last one: the velocity
  /// scaled to dt_s (VelocityOver), its rotation replaced by the measured one
  /// (same predicted centre). Requires HasVelocity().
  SE3 PredictedMotion(double dt_s) const;
  /// The velocity over a step of dt_s seconds: the measured motion with its
  /// rotation angle and translation scaled by dt_s over the step it was
  /// measured over. Unscaled when either step is not positive (no time
  /// between the frames to scale by) or when the steps agree to
  /// kSameStepTolerance. Requires HasVelocity().
  SE3 VelocityOver(double dt_s) const;
  /// The velocity from the current frame's pose and the last frame's, taken
  /// dt_s seconds apart.
  void Update(const SE3& T_cur_w, const SE3& T_w_last, double dt_s) {
    velocity_ = T_cur_w * T_w_last;
    velocity_dt_s_ = dt_s;
  }
  /// After a loop correction changed the map's scale around the last frame:
  /// the velocity is relative, only its translation scales.
  void ScaleTranslation(double factor) {
    if (velocity_) velocity_->translation() *= factor;
  }
  void Reset() { velocity_.reset(); }

  /// The stabilizer's R_cur_last of the virtual camera for the current frame
  /// (none: not measured, or the last frame is not the previous one).
  void SetMeasuredRotation(std::optional<Mat3> R_cur_last) { measured_R_cur_last_ = std::move(R_cur_last); }
  const std::optional<Mat3>& MeasuredRotation() const { return measured_R_cur_last_; }

  /// Time steps within this relative difference are the same step: the
  /// timestamps of an even stream differ in their last bits (i / 30 s), and
  /// scaling by 1 +- 1e-15 would only add rounding.
  static constexpr double kSameStepTolerance = 1e-6;

 private:
  std::optional<SE3> velocity_;  ///< T_cur_last of the last two tracked frames.
  double velocity_dt_s_ = 0.0;   ///< The time between those two frames, s.
  std::optional<Mat3> measured_R_cur_last_;
};

}  // namespace fwslam
