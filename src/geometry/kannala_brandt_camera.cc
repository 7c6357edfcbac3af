#include "fwslam/geometry/kannala_brandt_camera.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {

// Newton on theta converges quadratically from theta_d for real lenses; the
// cap only bounds the work for coefficients outside the invertible range.
constexpr int kMaxNewtonIterations = 20;
// Stop when the angle step is below this (radians): far below a pixel.
constexpr double kAngleTolerance = 1e-14;
// Below this normalized radius the azimuth is undefined and the ray is the
// optical axis (x/r and theta_d/r tend to finite limits handled below).
constexpr double kTinyRadius = 1e-15;

}  // namespace

KannalaBrandt8Camera::KannalaBrandt8Camera(const PinholeIntrinsics& intrinsics,
                                           const Distortion& distortion, int width_px,
                                           int height_px)
    : intrinsics_(intrinsics), distortion_(distortion) {
  InitPinholeAndSize(intrinsics, width_px, height_px);
}

CameraBuilder KannalaBrandt8Camera::Parse(CameraKeys& keys) {
  Distortion d;
  keys.ReadGroup({"k1", "k2", "k3", "k4"}, {&d.k1, &d.k2, &d.k3, &d.k4});
  return [d](const PinholeIntrinsics& intrinsics, int width, int height) {
    return std::make_unique<KannalaBrandt8Camera>(intrinsics, d, width, height);
  };
}

std::string KannalaBrandt8Camera::DescribeLens() const {
  std::ostringstream out;
  const Distortion& d = distortion_;
  out << "k1=" << d.k1 << " k2=" << d.k2 << " k3=" << d.k3 << " k4=" << d.k4;
  return out.str();
}

cv::Mat KannalaBrandt8Camera::CvDistortion() const {
  const auto& c = distortion_;
  return (cv::Mat_<double>(1, 4) << c.k1, c.k2, c.k3, c.k4);
}

double KannalaBrandt8Camera::DistortAngle(double theta) const {
  const auto& c = distortion_;
  const double t2 = theta * theta;
  return theta * (1.0 + t2 * (c.k1 + t2 * (c.k2 + t2 * (c.k3 + t2 * c.k4))));
}

double KannalaBrandt8Camera::UndistortAngle(double theta_d) const {
  const auto& c = distortion_;
  double theta = theta_d;
  for (int iteration = 0; iteration < kMaxNewtonIterations; ++iteration) {
    const double t2 = theta * theta;
    const double derivative =
        1.0 + t2 * (3.0 * c.k1 + t2 * (5.0 * c.k2 + t2 * (7.0 * c.k3 + t2 * 9.0 * c.k4)));
    if (!(derivative > 0)) break;  // Past the model's invertible range: keep the last estimate.
    const double step = (DistortAngle(theta) - theta_d) / derivative;
    theta -= step;
    if (std::abs(step) < kAngleTolerance) break;
  }
  return theta;
}

Vec2 KannalaBrandt8Camera::Project(const Vec3& p_c) const {
  const double r = std::hypot(p_c.x(), p_c.y());
  const auto& k = intrinsics_;
  if (r < kTinyRadius * std::abs(p_c.z())) {
    // On the axis theta_d / r -> 1 / z, the pinhole limit.
    return {k.fx * p_c.x() / p_c.z() + k.cx, k.fy * p_c.y() / p_c.z() + k.cy};
  }
  const double theta = std::atan2(r, p_c.z());
  const double scale = DistortAngle(theta) / r;
  return {k.fx * scale * p_c.x() + k.cx, k.fy * scale * p_c.y() + k.cy};
}

Vec3 KannalaBrandt8Camera::Bearing(const Vec2& px) const {
  const auto& k = intrinsics_;
  const double mx = (px.x() - k.cx) / k.fx;
  const double my = (px.y() - k.cy) / k.fy;
  const double theta_d = std::hypot(mx, my);
  if (theta_d < kTinyRadius) return {mx, my, 1.0};  // sin(theta)/theta_d -> 1 near the axis.
  const double theta = UndistortAngle(theta_d);
  const double scale = std::sin(theta) / theta_d;
  return {scale * mx, scale * my, std::cos(theta)};
}

Vec3 KannalaBrandt8Camera::Unproject(const Vec2& px) const {
  const Vec3 bearing = Bearing(px);
  if (!(bearing.z() > 0)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan};
  }
  return bearing / bearing.z();
}

std::unique_ptr<CameraModel> KannalaBrandt8Camera::Clone() const {
  return std::make_unique<KannalaBrandt8Camera>(*this);
}

}  // namespace fwslam
