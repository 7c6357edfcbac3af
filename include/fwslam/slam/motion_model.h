#pragma once
// Tracking's motion model: the constant-velocity prediction T_cur_last of the
// last two tracked frames, with the stabilizer's measured inter-frame rotation
// in place of the velocity's rotation when there is one (flapping reverses the
// pitch rate every half wing beat, which a constant velocity cannot follow).
// Used by the tracking thread only.

#include <optional>

#include "fwslam/core/types.h"

namespace fwslam {

class MotionModel {
 public:
  bool HasVelocity() const { return velocity_.has_value(); }
  /// T_cur_last: the velocity, its rotation replaced by the measured one
  /// (same predicted centre). Requires HasVelocity().
  SE3 PredictedMotion() const;
  /// The velocity from the current frame's pose and the last frame's.
  void Update(const SE3& T_cur_w, const SE3& T_w_last) { velocity_ = T_cur_w * T_w_last; }
  /// After a loop correction changed the map's scale around the last frame:
  /// the velocity is relative, only its translation scales.
  void ScaleTranslation(double factor) {
    if (velocity_) velocity_->translation() *= factor;
  }
  void Reset() { velocity_.reset(); }
  const std::optional<SE3>& Velocity() const { return velocity_; }

  /// The stabilizer's R_cur_last of the virtual camera for the current frame
  /// (none: not measured, or the last frame is not the previous one).
  void SetMeasuredRotation(std::optional<Mat3> R_cur_last) { measured_R_cur_last_ = std::move(R_cur_last); }
  const std::optional<Mat3>& MeasuredRotation() const { return measured_R_cur_last_; }

 private:
  std::optional<SE3> velocity_;
  std::optional<Mat3> measured_R_cur_last_;
};

}  // namespace fwslam
