#include "fwslam/preprocess/path_filter.h"

#include <cmath>

#include <opencv2/core.hpp>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {

// Shorter windows are returned unfiltered (no spectrum to speak of).
constexpr int kMinFilterFrames = 4;
// Fewest samples for a quadratic / linear trend fit.
constexpr int kMinQuadraticFrames = 6;
constexpr int kMinLinearFrames = 2;

// Least-squares quadratic trend c0 + c1*s + c2*s^2 of one component, s in [-1, 1].
Eigen::Vector3d FitQuadratic(const std::vector<Vec3>& path, int axis) {
  const int n = static_cast<int>(path.size());
  const int degree = n >= kMinQuadraticFrames ? 2 : (n >= kMinLinearFrames ? 1 : 0);
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const double s = n > 1 ? 2.0 * i / (n - 1) - 1.0 : 0.0;
    A(i, 0) = 1.0;
    A(i, 1) = degree >= 1 ? s : 0.0;
    A(i, 2) = degree >= 2 ? s * s : 0.0;
    b(i) = path[i][axis];
  }
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  c.head(degree + 1) = A.leftCols(degree + 1).colPivHouseholderQr().solve(b);
  return c;
}

}  // namespace

Vec3 FilterPathAt(const std::vector<Vec3>& path, int index, double fps, double cutoff_hz,
                  double mean_period_s) {
  const int n = static_cast<int>(path.size());
  if (n == 0 || index < 0 || index >= n) throw Error("FilterPathAt: index outside the window");
  if (!(fps > 0 && cutoff_hz > 0 && mean_period_s >= 0))
    throw Error("FilterPathAt: fps and cutoff must be positive, mean period non-negative");
  const double s_index = n > 1 ? 2.0 * index / (n - 1) - 1.0 : 0.0;
  if (n < kMinFilterFrames) return path[index];
  const int size = 2 * n;  // Even mirror extension.
  // Transfer function on the DFT grid of the extended signal.
  std::vector<double> H(size);
  for (int k = 0; k < size; ++k) {
    const double f = std::min(k, size - k) * fps / size;
    if (f > cutoff_hz) {
      H[k] = 0.0;
    } else if (mean_period_s > 0 && f > 0) {
      const double x = CV_PI * f * mean_period_s;
      H[k] = std::sin(x) / x;
    } else {
      H[k] = 1.0;
    }
  }
  Vec3 out;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d c = FitQuadratic(path, axis);
    cv::Mat signal(1, size, CV_64F);
    for (int i = 0; i < n; ++i) {
      const double s = 2.0 * i / (n - 1) - 1.0;
      const double residual = path[i][axis] - (c[0] + c[1] * s + c[2] * s * s);
      signal.at<double>(0, i) = residual;
      signal.at<double>(0, size - 1 - i) = residual;
    }
    cv::Mat spectrum;
    cv::dft(signal, spectrum, cv::DFT_COMPLEX_OUTPUT);
    for (int k = 0; k < size; ++k) spectrum.at<cv::Vec2d>(0, k) *= H[k];
    cv::Mat filtered;
    cv::dft(spectrum, filtered, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
    out[axis] = filtered.at<double>(0, index) + c[0] + c[1] * s_index + c[2] * s_index * s_index;
  }
  return out;
}

}  // namespace fwslam
