#include "fwslam/geometry/two_view_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/SVD>

namespace fwslam {

Mat3 ComputeF12(const PinholeIntrinsics& k1, const PinholeIntrinsics& k2, const SE3& T_1_2) {
  const Mat3 E12 = Skew(T_1_2.translation()) * T_1_2.linear();
  return k1.Kinv().transpose() * E12 * k2.Kinv();
}

EpipolarSegment EpipolarSegmentOfRay(const Vec3& ray_1, const SE3& T_2_1, const PinholeIntrinsics& k2, int axis) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // The point at depth s along the ray, in view 2: p(s) = s d + c, s > 0.
  const Vec3 d = T_2_1.linear() * ray_1;
  const Vec3& c = T_2_1.translation();
  // In front of view 2: s d_z + c_z > 0.
  double s_lo = 0.0, s_hi = kInf;
  if (d.z() > 0) {
    s_lo = std::max(s_lo, -c.z() / d.z());
  } else if (d.z() < 0) {
    s_hi = -c.z() / d.z();
  } else if (!(c.z() > 0)) {
    return {};
  }
  if (!(s_lo < s_hi)) return {};
  // The pixel coordinate u(s) = f (s d_a + c_a) / (s d_z + c_z) + centre is a
  // ratio of linear functions of s, monotonic while the denominator stays
  // positive: the interval's ends give the bounds.
  const double f = axis == 0 ? k2.fx : k2.fy;
  const double centre = axis == 0 ? k2.cx : k2.cy;
  const double d_a = axis == 0 ? d.x() : d.y(), c_a = axis == 0 ? c.x() : c.y();
  const double no_direction = std::numeric_limits<double>::quiet_NaN();
  auto sign_infinity = [&](double value) { return value > 0 ? kInf : value < 0 ? -kInf : no_direction; };
  // At a finite end: the pixel, or +-infinity where the ray meets view 2's
  // image plane (the denominator falls to 0 from above).
  auto u_at = [&](double s) {
    const double numerator = s * d_a + c_a;
    const double denominator = s * d.z() + c.z();
    if (denominator <= 1e-12 * (std::abs(s * d.z()) + std::abs(c.z()))) return sign_infinity(numerator);
    return f * numerator / denominator + centre;
  };
  const double u_lo = u_at(s_lo);  // The epipole when s_lo = 0.
  double u_hi;
  if (!std::isinf(s_hi)) {
    u_hi = u_at(s_hi);
  } else if (d.z() > 0) {
    u_hi = f * d_a / d.z() + centre;  // The vanishing point.
  } else {
    u_hi = d_a != 0 ? sign_infinity(d_a) : u_lo;  // Parallel to the image plane.
  }
  if (std::isnan(u_lo) || std::isnan(u_hi)) return {-kInf, kInf, false};
  return {std::min(u_lo, u_hi), std::max(u_lo, u_hi), false};
}

double SquaredEpipolarDistance2(const Mat3& F12, const Vec2& x1, const Vec2& x2) {
  const Vec3 line = F12.transpose() * x1.homogeneous();
  const double norm2 = line.x() * line.x() + line.y() * line.y();
  if (norm2 <= 0.0) return std::numeric_limits<double>::infinity();
  const double residual = line.dot(x2.homogeneous());
  return residual * residual / norm2;
}

Eigen::Matrix<double, 3, 4> ProjectionMatrix(const PinholeIntrinsics& k, const SE3& T_c_w) {
  Eigen::Matrix<double, 3, 4> P;
  P << T_c_w.rotation(), T_c_w.translation();
  return k.K() * P;
}

bool TriangulateDLT(const Eigen::Matrix<double, 3, 4>& P1, const Eigen::Matrix<double, 3, 4>& P2,
                    const Vec2& x1, const Vec2& x2, Vec3* point) {
  // Each view gives two rows of A X = 0: x * P.row(2) - P.row(0), y * P.row(2) - P.row(1).
  Eigen::Matrix4d A;
  A.row(0) = x1.x() * P1.row(2) - P1.row(0);
  A.row(1) = x1.y() * P1.row(2) - P1.row(1);
  A.row(2) = x2.x() * P2.row(2) - P2.row(0);
  A.row(3) = x2.y() * P2.row(2) - P2.row(1);
  // Row scaling does not move the exact solution but balances the noise.
  for (int r = 0; r < 4; ++r) {
    const double n = A.row(r).norm();
    if (n > 0) A.row(r) /= n;
  }
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  const Vec4 X = svd.matrixV().col(3);
  // w relative to the point's magnitude: ~0 means a direction, not a point.
  constexpr double kMinRelativeW = 1e-12;
  if (std::abs(X(3)) <= kMinRelativeW * X.head<3>().norm()) return false;
  *point = X.head<3>() / X(3);
  return true;
}

}  // namespace fwslam
