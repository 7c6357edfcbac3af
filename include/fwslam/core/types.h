#pragma once
// Basic types and the conventions every module follows.
//
// Rigid transforms are named by the frames they connect: T_a_b maps a point
// expressed in frame b into frame a, p_a = T_a_b * p_b. So T_c_w ("T_cw") is
// camera-from-world, the pose SLAM estimates, and T_w_c is camera-to-world, the
// pose written to TUM trajectory files. Compositions read right to left and a
// wrong one reads wrong: T_a_c = T_a_b * T_b_c.
//
// Camera frame: x right, y down, z forward (optical axis). World frame of the
// synthetic sequences: x east, y north, z up (local ENU), metres. Rotations are
// unit quaternions or 3x3 matrices; image coordinates are pixels with (0,0) at
// the centre of the top-left pixel (OpenCV's convention).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fwslam {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Quat = Eigen::Quaterniond;

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

/// A rigid-body transform; see the naming convention above.
using SE3 = Eigen::Isometry3d;

/// Builds a transform from a rotation and a translation.
inline SE3 MakeSE3(const Quat& rotation, const Vec3& translation) {
  SE3 T = SE3::Identity();
  T.linear() = rotation.normalized().toRotationMatrix();
  T.translation() = translation;
  return T;
}

/// Skew-symmetric matrix [v]x such that [v]x * w = v.cross(w).
inline Mat3 Skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

/// Rotation matrix of an axis-angle vector (exponential map of SO(3)).
inline Mat3 ExpSO3(const Vec3& omega) {
  const double angle = omega.norm();
  if (angle < 1e-12) return Mat3::Identity() + Skew(omega);
  return Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
}

/// Axis-angle vector of a rotation matrix (logarithm map of SO(3)).
inline Vec3 LogSO3(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace fwslam
