#pragma once
// Two-view epipolar geometry helpers: fundamental matrix of a relative pose,
// epipolar distances and linear (DLT) triangulation.

#include "fwslam/core/types.h"
#include "fwslam/geometry/camera_model.h"

namespace fwslam {

/// Fundamental matrix F12 with x1^T F12 x2 = 0 for pixels x1 (view 1) and x2
/// (view 2) of one point, given the pose of view 2 in view 1, T_1_2
/// (p_1 = T_1_2 * p_2): F12 = K1^-T [t_12]x R_12 K2^-1. The epipolar line of
/// x1 in view 2 is F12^T x1 (ORB-SLAM's convention).
Mat3 ComputeF12(const PinholeIntrinsics& k1, const PinholeIntrinsics& k2, const SE3& T_1_2);

/// Squared distance, pixels^2, from x2 to the epipolar line F12^T x1 in view 2;
/// +inf when the line is undefined (x1 at the epipole).
double SquaredEpipolarDistance2(const Mat3& F12, const Vec2& x1, const Vec2& x2);

/// Where in view 2 a point on the ray of view 1 through `ray_1` (view-1
/// camera frame, any positive scale) can appear while in front of both
/// cameras: the interval [lo, hi] of its pixel coordinate along `axis` (0: x,
/// 1: y) in view 2, with intrinsics k2 and T_2_1 the pose of view 1 in view 2
/// (p_2 = T_2_1 * p_1). Along the ray the image runs from the epipole (depth
/// 0) to the ray's vanishing point (infinite depth), or off to infinity where
/// the ray crosses view 2's image plane; the bounds are then +-infinity.
/// `empty` when no point of the ray is in front of view 2.
struct EpipolarSegment {
  double lo = 0, hi = 0;
  bool empty = true;
};
EpipolarSegment EpipolarSegmentOfRay(const Vec3& ray_1, const SE3& T_2_1, const PinholeIntrinsics& k2, int axis);

/// The 3x4 projection matrix K [R | t] of a camera with intrinsics `k` at pose T_c_w.
Eigen::Matrix<double, 3, 4> ProjectionMatrix(const PinholeIntrinsics& k, const SE3& T_c_w);

/// Linear triangulation (DLT, Hartley-Zisserman 12.2) of one point seen at
/// pixels x1, x2 by cameras with 3x4 projection matrices P1, P2. Returns false
/// when the solution is at infinity (homogeneous w ~ 0).
bool TriangulateDLT(const Eigen::Matrix<double, 3, 4>& P1, const Eigen::Matrix<double, 3, 4>& P2,
                    const Vec2& x1, const Vec2& x2, Vec3* point);

}  // namespace fwslam
