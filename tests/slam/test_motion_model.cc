// MotionModel (issue #20, frames as cameras deliver them): the velocity is
// constant in time, not per frame. Measured over one time step it predicts a
// gap of three periods as three periods of motion, a shorter step as less;
// an even stream's steps, equal but for their last bits, leave the velocity
// untouched; a step that is not positive leaves it unscaled.

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "fwslam/slam/motion_model.h"

namespace fwslam {
namespace {

constexpr double kPeriod = 1.0 / 30.0;

SE3 Motion(double angle_rad, const Vec3& axis, const Vec3& translation) {
  SE3 T = SE3::Identity();
  T.linear() = Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
  T.translation() = translation;
  return T;
}

/// A model whose velocity is `velocity`, measured over `dt_s`.
MotionModel Measured(const SE3& velocity, double dt_s) {
  MotionModel model;
  const SE3 T_w_last = Motion(0.3, Vec3(1, 2, 3), Vec3(4, -5, 6));  // Any pose: only the ratio counts.
  model.Update(velocity * T_w_last.inverse(), T_w_last, dt_s);
  return model;
}

TEST(MotionModel, AGapOfThreePeriodsPredictsThreePeriodsOfMotion) {
  // A helix (translation along the rotation axis): there constant velocity
  // per unit of time composes exactly, so three frames of it are the truth.
  const Vec3 axis(0.2, 1.0, 0.1);
  const SE3 per_frame = Motion(0.02, axis, 0.4 * axis.normalized());
  const MotionModel model = Measured(per_frame, kPeriod);
  const SE3 truth = per_frame * per_frame * per_frame;
  const SE3 predicted = model.PredictedMotion(3 * kPeriod);
  EXPECT_LT((predicted.matrix() - truth.matrix()).norm(), 1e-12);
  // Half a period: half the angle and half the translation.
  const SE3 half = model.VelocityOver(0.5 * kPeriod);
  EXPECT_NEAR(Eigen::AngleAxisd(half.linear()).angle(), 0.01, 1e-12);
  EXPECT_LT((half.translation() - 0.2 * axis.normalized()).norm(), 1e-12);
}

TEST(MotionModel, EvenStreamsAndStepsWithoutTimeLeaveTheVelocityAsMeasured) {
  const SE3 velocity = Motion(0.05, Vec3(0, 1, 0), Vec3(0.3, 0.01, 1.2));
  // i / 30 s timestamps: their differences are equal only to their last bits.
  const double measured_step = 3.0 / 30.0 - 2.0 / 30.0;
  const double next_step = 4.0 / 30.0 - 3.0 / 30.0;
  ASSERT_NE(measured_step, next_step);
  const MotionModel model = Measured(velocity, measured_step);
  EXPECT_EQ(model.VelocityOver(next_step).matrix(), model.VelocityOver(measured_step).matrix());
  const SE3 measured = model.VelocityOver(measured_step);
  EXPECT_LT((measured.matrix() - velocity.matrix()).norm(), 1e-12);
  EXPECT_EQ(model.VelocityOver(0.0).matrix(), measured.matrix());
  EXPECT_EQ(model.VelocityOver(-kPeriod).matrix(), measured.matrix());
  EXPECT_EQ(Measured(velocity, 0.0).VelocityOver(2 * kPeriod).matrix(), Measured(velocity, 0.0).VelocityOver(kPeriod).matrix());
}

TEST(MotionModel, TheMeasuredRotationKeepsTheScaledCentre) {
  const SE3 velocity = Motion(0.03, Vec3(1, 0, 0), Vec3(0.0, 0.1, 0.9));
  MotionModel model = Measured(velocity, kPeriod);
  const Mat3 measured = Eigen::AngleAxisd(-0.04, Vec3(1, 0, 0)).toRotationMatrix();
  model.SetMeasuredRotation(measured);
  const SE3 scaled = model.VelocityOver(2 * kPeriod);
  const SE3 predicted = model.PredictedMotion(2 * kPeriod);
  EXPECT_LT((predicted.linear() - measured).norm(), 1e-12);
  // The camera centre the scaled velocity predicts, in the last frame: the same.
  const Vec3 centre = -scaled.linear().transpose() * scaled.translation();
  EXPECT_LT((-predicted.linear().transpose() * predicted.translation() - centre).norm(), 1e-12);
}

}  // namespace
}  // namespace fwslam
