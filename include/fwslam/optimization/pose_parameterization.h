#pragma once
// The pose parameter block shared by every Ceres problem of this module.
//
// A pose T_c_w (camera-from-world, core/types.h) is stored as 7 doubles
//   [qx qy qz qw | tx ty tz]
// the unit quaternion of R_c_w in Eigen's coefficient order, then t_c_w. Its
// manifold is EigenQuaternionManifold x R^3 (tangent size 6): Ceres keeps the
// quaternion on the unit sphere, so there is no gimbal singularity and no
// normalisation inside the cost functions. The cost functions give exact
// Jacobians with respect to these 7 ambient coordinates (checked against
// numeric differentiation with ceres::GradientChecker in the tests) and Ceres
// chains them with the manifold's PlusJacobian.
//
// Sim(3) (loop closing) and pose-graph problems will get blocks of their own
// next to this one (sim3_parameterization.h) and reuse the same layout idea.

#include <array>
#include <memory>

#include <ceres/manifold.h>

#include "fwslam/core/types.h"

namespace fwslam {

constexpr int kPoseBlockSize = 7;
constexpr int kPoseTangentSize = 6;
using PoseBlock = std::array<double, kPoseBlockSize>;

/// Packs T_c_w into a parameter block (the rotation is re-normalised).
PoseBlock ToPoseBlock(const SE3& T_c_w);
/// Unpacks a parameter block into T_c_w (the quaternion is normalised).
SE3 FromPoseBlock(const PoseBlock& block);
SE3 FromPoseBlock(const double* block);

/// The manifold of a pose block: EigenQuaternionManifold x Euclidean(3).
std::unique_ptr<ceres::Manifold> MakePoseManifold();

/// Rotation matrix of a quaternion (x, y, z, w) computed the way the cost
/// functions rotate points, R = I + 2w[v]x + 2[v]x^2 with v = (x, y, z), which
/// is a rotation exactly when |q| = 1.
Mat3 QuaternionPolynomialMatrix(const double* q);

}  // namespace fwslam
