#include "fwslam/geometry/two_view_models.h"

#include <cmath>

#include <Eigen/SVD>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {

constexpr double kChi2OneDof = 3.841;  // 95 % quantile, 1 degree of freedom.
constexpr double kChi2TwoDof = 5.991;  // 95 % quantile, 2 degrees of freedom.

Mat3 FromRowVector(const Eigen::Matrix<double, 9, 1>& h) {
  Mat3 M;
  M << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  return M;
}

}  // namespace

void NormalizePoints(const std::vector<Vec2>& points, std::vector<Vec2>* normalized, Mat3* T) {
  if (points.empty()) throw Error("NormalizePoints: no points");
  Vec2 centroid = Vec2::Zero();
  for (const Vec2& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  double mean_distance = 0.0;
  for (const Vec2& p : points) mean_distance += (p - centroid).norm();
  mean_distance /= static_cast<double>(points.size());
  const double scale = mean_distance > 0.0 ? std::sqrt(2.0) / mean_distance : 1.0;
  *T << scale, 0, -scale * centroid.x(), 0, scale, -scale * centroid.y(), 0, 0, 1;
  normalized->resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) (*normalized)[i] = scale * (points[i] - centroid);
}

Mat3 HomographyDLT(const std::vector<Vec2>& x1, const std::vector<Vec2>& x2, const std::vector<int>& indices) {
  // x2 x (H x1) = 0 gives two independent rows per correspondence in h = vec(H).
  Eigen::Matrix<double, Eigen::Dynamic, 9> A(2 * indices.size(), 9);
  for (size_t k = 0; k < indices.size(); ++k) {
    const Vec2& p = x1[static_cast<size_t>(indices[k])];
    const Vec2& q = x2[static_cast<size_t>(indices[k])];
    A.row(2 * k) << 0, 0, 0, -p.x(), -p.y(), -1, q.y() * p.x(), q.y() * p.y(), q.y();
    A.row(2 * k + 1) << p.x(), p.y(), 1, 0, 0, 0, -q.x() * p.x(), -q.x() * p.y(), -q.x();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  return FromRowVector(svd.matrixV().col(8));
}

Mat3 FundamentalEightPoint(const std::vector<Vec2>& x1, const std::vector<Vec2>& x2,
                           const std::vector<int>& indices) {
  // x2^T F x1 = 0 is one row per correspondence in f = vec(F).
  Eigen::Matrix<double, Eigen::Dynamic, 9> A(indices.size(), 9);
  for (size_t k = 0; k < indices.size(); ++k) {
    const Vec2& p = x1[static_cast<size_t>(indices[k])];
    const Vec2& q = x2[static_cast<size_t>(indices[k])];
    A.row(static_cast<Eigen::Index>(k)) << q.x() * p.x(), q.x() * p.y(), q.x(), q.y() * p.x(), q.y() * p.y(),
        q.y(), p.x(), p.y(), 1;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Mat3 F = FromRowVector(svd.matrixV().col(8));
  // Closest rank-2 matrix in Frobenius norm: zero the smallest singular value.
  const Eigen::JacobiSVD<Mat3> svd_f(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Vec3 sigma = svd_f.singularValues();
  sigma(2) = 0.0;
  return svd_f.matrixU() * sigma.asDiagonal() * svd_f.matrixV().transpose();
}

double ScoreHomography(const Mat3& H21, const std::vector<Vec2>& x1, const std::vector<Vec2>& x2,
                       double sigma_px, std::vector<bool>* inliers) {
  const Mat3 H12 = H21.inverse();
  const double inv_sigma2 = 1.0 / (sigma_px * sigma_px);
  if (inliers != nullptr) inliers->assign(x1.size(), false);
  double score = 0.0;
  for (size_t i = 0; i < x1.size(); ++i) {
    const Vec3 to2 = H21 * x1[i].homogeneous();
    const Vec3 to1 = H12 * x2[i].homogeneous();
    const double chi2_in2 = (to2.hnormalized() - x2[i]).squaredNorm() * inv_sigma2;
    const double chi2_in1 = (to1.hnormalized() - x1[i]).squaredNorm() * inv_sigma2;
    bool inlier = true;
    if (std::isfinite(chi2_in2) && chi2_in2 < kChi2TwoDof) score += kChi2TwoDof - chi2_in2; else inlier = false;
    if (std::isfinite(chi2_in1) && chi2_in1 < kChi2TwoDof) score += kChi2TwoDof - chi2_in1; else inlier = false;
    if (inliers != nullptr) (*inliers)[i] = inlier;
  }
  return score;
}

double ScoreFundamental(const Mat3& F21, const std::vector<Vec2>& x1, const std::vector<Vec2>& x2,
                        double sigma_px, std::vector<bool>* inliers) {
  const double inv_sigma2 = 1.0 / (sigma_px * sigma_px);
  if (inliers != nullptr) inliers->assign(x1.size(), false);
  double score = 0.0;
  for (size_t i = 0; i < x1.size(); ++i) {
    const Vec3 line2 = F21 * x1[i].homogeneous();            // In image 2.
    const Vec3 line1 = F21.transpose() * x2[i].homogeneous();  // In image 1.
    const double r2 = line2.dot(x2[i].homogeneous()), r1 = line1.dot(x1[i].homogeneous());
    const double chi2_in2 = r2 * r2 / line2.head<2>().squaredNorm() * inv_sigma2;
    const double chi2_in1 = r1 * r1 / line1.head<2>().squaredNorm() * inv_sigma2;
    bool inlier = true;
    if (std::isfinite(chi2_in2) && chi2_in2 < kChi2OneDof) score += kChi2TwoDof - chi2_in2; else inlier = false;
    if (std::isfinite(chi2_in1) && chi2_in1 < kChi2OneDof) score += kChi2TwoDof - chi2_in1; else inlier = false;
    if (inliers != nullptr) (*inliers)[i] = inlier;
  }
  return score;
}

void DecomposeEssential(const Mat3& E21, Mat3* Ra, Mat3* Rb, Vec3* t) {
  // E = U diag(1, 1, 0) V^T; with W the 90-degree turn about z, R = U W V^T or
  // U W^T V^T and t = +-u3 (Hartley-Zisserman 9.6.2).
  const Eigen::JacobiSVD<Mat3> svd(E21, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 U = svd.matrixU(), V = svd.matrixV();
  if (U.determinant() < 0) U.col(2) *= -1.0;
  if (V.determinant() < 0) V.col(2) *= -1.0;
  Mat3 W;
  W << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  *Ra = U * W * V.transpose();
  *Rb = U * W.transpose() * V.transpose();
  *t = U.col(2).normalized();
}

}  // namespace fwslam
