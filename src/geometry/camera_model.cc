#include "fwslam/geometry/camera_model.h"

#include <sstream>

#include <opencv2/core/eigen.hpp>

#include "fwslam/core/error.h"

namespace fwslam {

Mat3 PinholeIntrinsics::K() const {
  Mat3 K;
  K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return K;
}

Mat3 PinholeIntrinsics::Kinv() const {
  Mat3 Kinv;
  Kinv << 1.0 / fx, 0, -cx / fx, 0, 1.0 / fy, -cy / fy, 0, 0, 1;
  return Kinv;
}

cv::Mat PinholeIntrinsics::CvK() const {
  cv::Mat K;
  cv::eigen2cv(this->K(), K);
  return K;
}

void CameraModel::InitPinholeAndSize(const PinholeIntrinsics& intrinsics, int width_px,
                                     int height_px) {
  if (!(intrinsics.fx > 0 && intrinsics.fy > 0)) throw Error("camera: focal lengths must be positive");
  if (width_px <= 0 || height_px <= 0) throw Error("camera: image size must be positive");
  width = width_px;
  height = height_px;
}

std::string CameraModel::Describe() const {
  std::ostringstream out;
  const PinholeIntrinsics& k = Intrinsics();
  out << Name() << " " << width << "x" << height << " fx=" << k.fx << " fy=" << k.fy << " cx=" << k.cx
      << " cy=" << k.cy;
  const std::string lens = DescribeLens();
  if (!lens.empty()) out << " " << lens;
  return out.str();
}

CameraBuilder PinholeRadTanCamera::Parse(CameraKeys& keys) {
  Distortion d;
  keys.ReadGroup({"k1", "k2", "p1", "p2"}, {&d.k1, &d.k2, &d.p1, &d.p2});
  keys.ReadOptional("k3", &d.k3);
  return [d](const PinholeIntrinsics& intrinsics, int width, int height) {
    return std::make_unique<PinholeRadTanCamera>(intrinsics, d, width, height);
  };
}

std::string PinholeRadTanCamera::DescribeLens() const {
  std::ostringstream out;
  const Distortion& d = distortion_;
  out << "k1=" << d.k1 << " k2=" << d.k2 << " p1=" << d.p1 << " p2=" << d.p2 << " k3=" << d.k3;
  return out.str();
}

PinholeRadTanCamera::PinholeRadTanCamera(const PinholeIntrinsics& intrinsics,
                                         const Distortion& distortion, int width_px,
                                         int height_px)
    : intrinsics_(intrinsics), distortion_(distortion) {
  InitPinholeAndSize(intrinsics, width_px, height_px);
}

cv::Mat PinholeRadTanCamera::CvDistortion() const {
  return (cv::Mat_<double>(1, 5) << distortion_.k1, distortion_.k2, distortion_.p1,
          distortion_.p2, distortion_.k3);
}

Vec2 PinholeRadTanCamera::DistortNormalized(const Vec2& xn) const {
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y;
  const auto& d = distortion_;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
          y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y};
}

Vec2 PinholeRadTanCamera::UndistortNormalized(const Vec2& xd) const {
  if (distortion_.IsZero()) return xd;
  Vec2 x = xd;
  for (int iteration = 0; iteration < 20; ++iteration) {
    // Numerical Jacobian of the distortion: cheap and exact enough here.
    constexpr double kStep = 1e-7;
    const Vec2 f = DistortNormalized(x) - xd;
    if (f.squaredNorm() < 1e-24) break;
    Eigen::Matrix2d J;
    J.col(0) = (DistortNormalized(x + Vec2(kStep, 0)) - DistortNormalized(x)) / kStep;
    J.col(1) = (DistortNormalized(x + Vec2(0, kStep)) - DistortNormalized(x)) / kStep;
    x -= J.lu().solve(f);
  }
  return x;
}

Vec2 PinholeRadTanCamera::Project(const Vec3& p_c) const {
  const Vec2 xd = DistortNormalized(Vec2(p_c.x() / p_c.z(), p_c.y() / p_c.z()));
  return {intrinsics_.fx * xd.x() + intrinsics_.cx, intrinsics_.fy * xd.y() + intrinsics_.cy};
}

Vec3 PinholeRadTanCamera::Unproject(const Vec2& px) const {
  const Vec2 xd((px.x() - intrinsics_.cx) / intrinsics_.fx, (px.y() - intrinsics_.cy) / intrinsics_.fy);
  const Vec2 xn = UndistortNormalized(xd);
  return {xn.x(), xn.y(), 1.0};
}

std::unique_ptr<CameraModel> PinholeRadTanCamera::Clone() const {
  return std::make_unique<PinholeRadTanCamera>(*this);
}

void BuildVirtualCameraMaps(const CameraModel& real, const PinholeIntrinsics& virtual_intrinsics,
                            const Mat3& R_real_virtual, int width, int height, cv::Mat* map_x,
                            cv::Mat* map_y) {
  map_x->create(height, width, CV_32F);
  map_y->create(height, width, CV_32F);
  const Mat3 H = R_real_virtual * virtual_intrinsics.Kinv();
  for (int v = 0; v < height; ++v) {
    float* mx = map_x->ptr<float>(v);
    float* my = map_y->ptr<float>(v);
    for (int u = 0; u < width; ++u) {
      const Vec3 ray_real = H * Vec3(u, v, 1.0);
      if (ray_real.z() <= 1e-9) {
        mx[u] = my[u] = -1.0f;  // Behind the real camera: no source pixel.
        continue;
      }
      const Vec2 px = real.Project(ray_real);
      mx[u] = static_cast<float>(px.x());
      my[u] = static_cast<float>(px.y());
    }
  }
}

}  // namespace fwslam
