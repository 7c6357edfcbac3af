#include "fwslam/optimization/pose_parameterization.h"

#include <ceres/product_manifold.h>

namespace fwslam {

PoseBlock ToPoseBlock(const SE3& T_c_w) {
  const Quat q = Quat(T_c_w.rotation()).normalized();
  const Vec3& t = T_c_w.translation();
  return {q.x(), q.y(), q.z(), q.w(), t.x(), t.y(), t.z()};
}

SE3 FromPoseBlock(const double* block) {
  const Quat q(block[3], block[0], block[1], block[2]);
  return MakeSE3(q, Vec3(block[4], block[5], block[6]));
}

SE3 FromPoseBlock(const PoseBlock& block) { return FromPoseBlock(block.data()); }

std::unique_ptr<ceres::Manifold> MakePoseManifold() {
  using PoseManifold = ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>;
  return std::make_unique<PoseManifold>();
}

Mat3 QuaternionPolynomialMatrix(const double* q) {
  const Vec3 v(q[0], q[1], q[2]);
  const Mat3 S = Skew(v);
  return Mat3::Identity() + 2.0 * q[3] * S + 2.0 * S * S;
}

}  // namespace fwslam
