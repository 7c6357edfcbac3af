#include "fwslam/preprocess/rotation_fit.h"

#include <cmath>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {
constexpr double kConvergedRad = 1e-10;  // Update below which Gauss-Newton stops, radians.
}  // namespace

void RotationFitConfig::Check() const {
  if (!(huber_px > 0)) throw Error("RotationFitConfig: huber_px must be positive");
  if (iterations < 1) throw Error("RotationFitConfig: iterations must be >= 1");
  if (!(inlier_px > 0)) throw Error("RotationFitConfig: inlier_px must be positive");
}

RotationFitResult FitRotation(const std::vector<Vec3>& rays_prev, const std::vector<Vec3>& rays_curr,
                              double focal_px, const RotationFitConfig& config) {
  if (rays_prev.size() != rays_curr.size()) throw Error("FitRotation: ray lists differ in size");
  RotationFitResult result;
  const size_t n = rays_prev.size();
  if (n < 3) return result;
  // Residuals are measured on the normalized image plane; thresholds in pixels
  // are converted once.
  const double huber = config.huber_px / focal_px;
  const double inlier = config.inlier_px / focal_px;
  Mat3 R = Mat3::Identity();
  for (int iteration = 0; iteration < config.iterations; ++iteration) {
    Mat3 H = Mat3::Zero();
    Vec3 g = Vec3::Zero();
    for (size_t i = 0; i < n; ++i) {
      const Vec3 X = R * rays_prev[i];
      if (X.z() <= 0) continue;
      const double iz = 1.0 / X.z();
      const Vec2 r(X.x() * iz - rays_curr[i].x() / rays_curr[i].z(),
                   X.y() * iz - rays_curr[i].y() / rays_curr[i].z());
      // Left perturbation R <- Exp(delta) R moves X by delta x X = -[X]x delta.
      Eigen::Matrix<double, 2, 3> dpi;
      dpi << iz, 0, -X.x() * iz * iz, 0, iz, -X.y() * iz * iz;
      const Eigen::Matrix<double, 2, 3> J = -dpi * Skew(X);
      // IRLS weight of the Huber loss.
      const double norm = r.norm();
      const double w = norm <= huber ? 1.0 : huber / norm;
      H += w * J.transpose() * J;
      g += w * J.transpose() * r;
    }
    const Vec3 delta = H.ldlt().solve(-g);
    if (!delta.allFinite()) return result;
    R = ExpSO3(delta) * R;
    if (delta.norm() < kConvergedRad) break;
  }
  double sum_sq = 0.0;
  int inliers = 0;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 X = R * rays_prev[i];
    if (X.z() <= 0) continue;
    const Vec2 r(X.x() / X.z() - rays_curr[i].x() / rays_curr[i].z(),
                 X.y() / X.z() - rays_curr[i].y() / rays_curr[i].z());
    if (r.norm() < inlier) {
      sum_sq += r.squaredNorm();
      ++inliers;
    }
  }
  result.R_curr_prev = R;
  result.inlier_fraction = static_cast<double>(inliers) / static_cast<double>(n);
  result.rms_px = inliers > 0 ? std::sqrt(sum_sq / inliers) * focal_px : 0.0;
  result.valid = true;
  return result;
}

}  // namespace fwslam
