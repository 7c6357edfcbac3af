#include "fwslam/optimization/reprojection_error.h"

#include <cmath>
#include <limits>

#include <ceres/autodiff_cost_function.h>
#include <ceres/rotation.h>

namespace fwslam {
namespace {

using Mat23 = Eigen::Matrix<double, 2, 3>;
using Mat27 = Eigen::Matrix<double, 2, kPoseBlockSize, Eigen::RowMajor>;

// p_c = R(q) p_w + t with R(q) p = p + 2w (v x p) + 2 v x (v x p), q = (v, w).
// Returns v x p_w through *v_cross_p (the Jacobian reuses it).
inline Vec3 TransformPoint(const double* pose, const Vec3& p_w, Vec3* v_cross_p) {
  const Eigen::Map<const Vec3> v(pose);
  const double w = pose[3];
  const Eigen::Map<const Vec3> t(pose + 4);
  *v_cross_p = v.cross(p_w);
  return p_w + 2.0 * w * *v_cross_p + 2.0 * v.cross(*v_cross_p) + t;
}

// Whitened residual and its Jacobian with respect to p_c.
inline bool ProjectWhitened(const PinholeIntrinsics& K, const Vec2& pixel, double sqrt_info,
                            double min_depth, const Vec3& p_c, double* residuals, Mat23* d_r_d_pc) {
  if (!(p_c.z() > min_depth)) return false;
  const double inv_z = 1.0 / p_c.z();
  const double x = p_c.x() * inv_z;
  const double y = p_c.y() * inv_z;
  residuals[0] = sqrt_info * (K.fx * x + K.cx - pixel.x());
  residuals[1] = sqrt_info * (K.fy * y + K.cy - pixel.y());
  if (d_r_d_pc != nullptr) {
    const double a = sqrt_info * K.fx * inv_z;
    const double b = sqrt_info * K.fy * inv_z;
    *d_r_d_pc << a, 0.0, -a * x, 0.0, b, -b * y;
  }
  return true;
}

// d p_c / d [qx qy qz qw tx ty tz] pre-multiplied by d r / d p_c.
inline void PoseJacobian(const double* pose, const Vec3& p_w, const Vec3& v_cross_p,
                         const Mat23& d_r_d_pc, double* jacobian) {
  const Eigen::Map<const Vec3> v(pose);
  const double w = pose[3];
  // d(v x p)/dv = -[p]x;  d(v x (v x p))/dv = (v.p) I + v p^T - 2 p v^T.
  const Mat3 d_pc_d_v = -2.0 * w * Skew(p_w) +
                        2.0 * (v.dot(p_w) * Mat3::Identity() + v * p_w.transpose() -
                               2.0 * p_w * v.transpose());
  Eigen::Map<Mat27> J(jacobian);
  J.block<2, 3>(0, 0) = d_r_d_pc * d_pc_d_v;
  J.col(3) = d_r_d_pc * (2.0 * v_cross_p);
  J.block<2, 3>(0, 4) = d_r_d_pc;
}

struct RotationPriorFunctor {
  // r = sqrt_info * Log(q_c_w * q_prior^-1): the rotation error expressed in
  // the camera frame, zero when the estimate equals the prior.
  template <typename T>
  bool operator()(const T* pose, T* residuals) const {
    const Eigen::Quaternion<T> q(pose[3], pose[0], pose[1], pose[2]);
    const Eigen::Quaternion<T> error = q * prior_inverse.cast<T>();
    const T error_wxyz[4] = {error.w(), error.x(), error.y(), error.z()};
    ceres::QuaternionToAngleAxis(error_wxyz, residuals);
    for (int i = 0; i < 3; ++i) residuals[i] *= T(sqrt_information);
    return true;
  }
  Quat prior_inverse;
  double sqrt_information;
};

}  // namespace

ReprojectionError::ReprojectionError(const PinholeIntrinsics& intrinsics, const Vec2& pixel,
                                     double information, double min_depth)
    : intrinsics_(intrinsics),
      pixel_(pixel),
      sqrt_information_(std::sqrt(information)),
      min_depth_(min_depth) {}

bool ReprojectionError::Evaluate(double const* const* parameters, double* residuals,
                                 double** jacobians) const {
  const double* pose = parameters[0];
  const Eigen::Map<const Vec3> p_w(parameters[1]);
  Vec3 v_cross_p;
  const Vec3 p_c = TransformPoint(pose, p_w, &v_cross_p);
  const bool want_jacobian = jacobians != nullptr && (jacobians[0] != nullptr || jacobians[1] != nullptr);
  Mat23 d_r_d_pc;
  if (!ProjectWhitened(intrinsics_, pixel_, sqrt_information_, min_depth_, p_c, residuals,
                       want_jacobian ? &d_r_d_pc : nullptr)) {
    return false;
  }
  if (!want_jacobian) return true;
  if (jacobians[0] != nullptr) PoseJacobian(pose, p_w, v_cross_p, d_r_d_pc, jacobians[0]);
  if (jacobians[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> J(jacobians[1]);
    J = d_r_d_pc * QuaternionPolynomialMatrix(pose);
  }
  return true;
}

PoseOnlyReprojectionError::PoseOnlyReprojectionError(const PinholeIntrinsics& intrinsics,
                                                     const Vec2& pixel, double information,
                                                     const Vec3& p_w, double min_depth)
    : intrinsics_(intrinsics),
      pixel_(pixel),
      sqrt_information_(std::sqrt(information)),
      p_w_(p_w),
      min_depth_(min_depth) {}

bool PoseOnlyReprojectionError::Evaluate(double const* const* parameters, double* residuals,
                                         double** jacobians) const {
  const double* pose = parameters[0];
  Vec3 v_cross_p;
  const Vec3 p_c = TransformPoint(pose, p_w_, &v_cross_p);
  const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
  Mat23 d_r_d_pc;
  if (!ProjectWhitened(intrinsics_, pixel_, sqrt_information_, min_depth_, p_c, residuals,
                       want_jacobian ? &d_r_d_pc : nullptr)) {
    return false;
  }
  if (want_jacobian) PoseJacobian(pose, p_w_, v_cross_p, d_r_d_pc, jacobians[0]);
  return true;
}

std::unique_ptr<ceres::CostFunction> MakeRotationPriorCost(const Mat3& R_c_w_prior,
                                                           double information) {
  // Ceres 2.1's AutoDiffCostFunction takes ownership of the functor it is given.
  return std::make_unique<ceres::AutoDiffCostFunction<RotationPriorFunctor, 3, kPoseBlockSize>>(
      new RotationPriorFunctor{Quat(R_c_w_prior).normalized().conjugate(), std::sqrt(information)});
}

ReprojectionCheck CheckReprojection(const PinholeIntrinsics& intrinsics, const SE3& T_c_w,
                                    const Vec3& p_w, const Vec2& pixel, double information) {
  ReprojectionCheck check;
  const Vec3 p_c = T_c_w * p_w;
  check.depth = p_c.z();
  if (check.depth <= 0.0) {
    check.chi2 = std::numeric_limits<double>::infinity();
    check.pixel_error = std::numeric_limits<double>::infinity();
    return check;
  }
  const Vec2 error = intrinsics.Project(p_c) - pixel;
  check.pixel_error = error.norm();
  check.chi2 = information * error.squaredNorm();
  return check;
}

}  // namespace fwslam
