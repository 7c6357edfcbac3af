#include "fwslam/slam/motion_model.h"

#include <cmath>

#include <Eigen/Geometry>

namespace fwslam {

SE3 MotionModel::VelocityOver(double dt_s) const {
  const SE3& velocity = *velocity_;
  if (!(dt_s > 0) || !(velocity_dt_s_ > 0)) return velocity;
  const double ratio = dt_s / velocity_dt_s_;
  if (!std::isfinite(ratio) || std::abs(ratio - 1.0) <= kSameStepTolerance) return velocity;
  // Constant angular and linear velocity: the rotation's angle and the
  // translation grow linearly with the time step (the inter-frame rotation
  // is a few degrees at most, so the translation's turn within it is left out).
  const Eigen::AngleAxisd rotation(velocity.linear());
  SE3 scaled = SE3::Identity();
  scaled.linear() = Eigen::AngleAxisd(ratio * rotation.angle(), rotation.axis()).toRotationMatrix();
  scaled.translation() = ratio * velocity.translation();
  return scaled;
}

SE3 MotionModel::PredictedMotion(double dt_s) const {
  SE3 motion = VelocityOver(dt_s);
  if (!measured_R_cur_last_) return motion;
  // Keep the velocity's predicted centre (in the last frame's coordinates),
  // swap in the measured rotation.
  const Vec3 centre_in_last = -motion.rotation().transpose() * motion.translation();
  motion.linear() = *measured_R_cur_last_;
  motion.translation() = -(*measured_R_cur_last_) * centre_in_last;
  return motion;
}

}  // namespace fwslam
