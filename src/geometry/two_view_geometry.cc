#include "fwslam/geometry/two_view_geometry.h"

#include <cmath>
#include <limits>

#include <Eigen/SVD>

namespace fwslam {

Mat3 ComputeF12(const PinholeIntrinsics& k1, const PinholeIntrinsics& k2, const SE3& T_1_2) {
  const Mat3 E12 = Skew(T_1_2.translation()) * T_1_2.linear();
  return k1.Kinv().transpose() * E12 * k2.Kinv();
}

double SquaredEpipolarDistance2(const Mat3& F12, const Vec2& x1, const Vec2& x2) {
  const Vec3 line = F12.transpose() * x1.homogeneous();
  const double norm2 = line.x() * line.x() + line.y() * line.y();
  if (norm2 <= 0.0) return std::numeric_limits<double>::infinity();
  const double residual = line.dot(x2.homogeneous());
  return residual * residual / norm2;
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
