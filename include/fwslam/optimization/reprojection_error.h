#pragma once
// Cost functions of the optimization module, with analytic Jacobians.
//
// Residual of one observation (pixel u of a point p_w seen from pose T_c_w):
//   p_c = R_c_w p_w + t_c_w,    r = sqrt(information) * (pi(p_c) - u)
// with pi the virtual pinhole camera (observations are undistorted pixels), so
// |r|^2 is the chi-square statistic with 2 dof that the outlier tests use.
// Jacobians: dr/dp_c = sqrt(info) [fx/z 0 -fx x/z^2; 0 fy/z -fy y/z^2];
// dp_c/dp_w = R; dp_c/dt = I; dp_c/dq from R(q) p = p + 2w (v x p) + 2 v x (v x p)
// (q = (v, w)), differentiated in the 4 ambient quaternion coordinates.
// A point at depth <= min_depth makes Evaluate return false, which Ceres
// treats as an infeasible step (so the solver never projects through z = 0).

#include <memory>

#include <ceres/sized_cost_function.h>

#include "fwslam/geometry/camera_model.h"
#include "fwslam/optimization/pose_parameterization.h"

namespace fwslam {

/// Pose block (7) and point block (3): bundle adjustment.
class ReprojectionError final : public ceres::SizedCostFunction<2, kPoseBlockSize, 3> {
 public:
  ReprojectionError(const PinholeIntrinsics& intrinsics, const Vec2& pixel, double information,
                    double min_depth);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  PinholeIntrinsics intrinsics_;
  Vec2 pixel_;
  double sqrt_information_;
  double min_depth_;
};

/// Pose block only, the world point held fixed: motion-only optimization.
class PoseOnlyReprojectionError final : public ceres::SizedCostFunction<2, kPoseBlockSize> {
 public:
  PoseOnlyReprojectionError(const PinholeIntrinsics& intrinsics, const Vec2& pixel,
                            double information, const Vec3& p_w, double min_depth);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  PinholeIntrinsics intrinsics_;
  Vec2 pixel_;
  double sqrt_information_;
  Vec3 p_w_;
  double min_depth_;
};

/// Prior on the rotation of a pose block: r = sqrt(information) * Log(R_c_w R_prior^T)
/// (3-vector, radians), automatic differentiation (one block per problem).
/// `information` is 1/sigma^2 in 1/rad^2, the same for the three axes.
std::unique_ptr<ceres::CostFunction> MakeRotationPriorCost(const Mat3& R_c_w_prior,
                                                           double information);

/// Squared whitened reprojection error information * |pi(T_c_w p_w) - pixel|^2
/// and the depth of the point in the camera (chi-square with 2 dof when the
/// point is in front; callers treat depth <= min_depth as an outlier).
struct ReprojectionCheck {
  double chi2 = 0.0;
  double depth = 0.0;
  double pixel_error = 0.0;  ///< |pi(p_c) - pixel|, pixels.
};
ReprojectionCheck CheckReprojection(const PinholeIntrinsics& intrinsics, const SE3& T_c_w,
                                    const Vec3& p_w, const Vec2& pixel, double information);

}  // namespace fwslam
