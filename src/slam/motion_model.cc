#include "fwslam/slam/motion_model.h"

namespace fwslam {

SE3 MotionModel::PredictedMotion() const {
  SE3 motion = *velocity_;
  if (!measured_R_cur_last_) return motion;
  // Keep the velocity's predicted centre (in the last frame's coordinates),
  // swap in the measured rotation.
  const Vec3 centre_in_last = -motion.rotation().transpose() * motion.translation();
  motion.linear() = *measured_R_cur_last_;
  motion.translation() = -(*measured_R_cur_last_) * centre_in_last;
  return motion;
}

}  // namespace fwslam
