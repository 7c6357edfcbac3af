#pragma once
// Sim3: a similarity transform p_a = s R p_b + t, named like SE3 (S_a_b maps
// frame b into frame a, core/types.h). Monocular SLAM only knows its map up to
// scale and the scale drifts, so a loop that re-observes an old place relates
// the two ends by a similarity, not a rigid motion.
//
// A keyframe pose enters a loop correction as S_c_w = (R_c_w, t_c_w, 1); the
// corrected pose that comes out has some scale s, and the rigid pose written
// back to the keyframe is (R, t / s): the same camera centre and orientation,
// expressed in the (corrected) world's scale (ToSE3).

#include <cmath>

#include "fwslam/core/types.h"

namespace fwslam {

class Sim3 {
 public:
  Sim3() = default;
  /// `rotation` must be a rotation matrix, `scale` > 0.
  Sim3(const Mat3& rotation, const Vec3& translation, double scale)
      : rotation_(rotation), translation_(translation), scale_(scale) {}
  /// The rigid transform as a similarity of scale 1.
  explicit Sim3(const SE3& T) : rotation_(T.rotation()), translation_(T.translation()), scale_(1.0) {}

  const Mat3& rotation() const { return rotation_; }
  const Vec3& translation() const { return translation_; }
  double scale() const { return scale_; }

  /// s R p + t.
  Vec3 operator*(const Vec3& p) const { return scale_ * (rotation_ * p) + translation_; }
  /// (S_a_b * S_b_c) p = S_a_b (S_b_c p).
  Sim3 operator*(const Sim3& other) const {
    return Sim3(rotation_ * other.rotation_, scale_ * (rotation_ * other.translation_) + translation_,
                scale_ * other.scale_);
  }
  /// p = R^T (q - t) / s.
  Sim3 inverse() const {
    const Mat3 R_inv = rotation_.transpose();
    return Sim3(R_inv, -(R_inv * translation_) / scale_, 1.0 / scale_);
  }
  /// The rigid pose of the same camera in the scale of the target frame:
  /// (R, t / s). For S_c_w this is T_c_w with the camera centre -R^T t / s.
  SE3 ToSE3() const {
    SE3 T = SE3::Identity();
    T.linear() = rotation_;
    T.translation() = translation_ / scale_;
    return T;
  }
  Mat4 matrix() const {
    Mat4 M = Mat4::Identity();
    M.topLeftCorner<3, 3>() = scale_ * rotation_;
    M.topRightCorner<3, 1>() = translation_;
    return M;
  }
  /// From the 4x4 matrix [sR t; 0 1] (e.g. Eigen::umeyama's); s = cbrt(det(sR)).
  static Sim3 FromMatrix(const Mat4& M) {
    const Mat3 sR = M.topLeftCorner<3, 3>();
    const double s = std::cbrt(sR.determinant());
    return Sim3(sR / s, M.topRightCorner<3, 1>(), s);
  }

 private:
  Mat3 rotation_ = Mat3::Identity();
  Vec3 translation_ = Vec3::Zero();
  double scale_ = 1.0;
};

}  // namespace fwslam
