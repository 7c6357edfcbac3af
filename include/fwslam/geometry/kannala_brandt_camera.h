#pragma once
// Kannala-Brandt equidistant fisheye model with four coefficients, the model
// of ORB-SLAM3's "KannalaBrandt8" camera type and of cv::fisheye. A point at
// angle theta from the optical axis lands at distance
//   theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)
// from the principal point in normalized units, along the point's azimuth:
//   u = fx theta_d x / r + cx,  v = fy theta_d y / r + cy,  r = sqrt(x^2 + y^2).

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "fwslam/geometry/camera_model.h"

namespace fwslam {

class KannalaBrandt8Camera final : public CameraModel {
 public:
  struct Distortion {
    double k1 = 0, k2 = 0, k3 = 0, k4 = 0;
  };

  /// Throws Error if the focal lengths or the image size are not positive.
  KannalaBrandt8Camera(const PinholeIntrinsics& intrinsics, const Distortion& distortion,
                       int width, int height);

  /// Reads Camera.k1..k4 (all or none; or Camera1.*).
  static CameraBuilder Parse(CameraKeys& keys);

  std::string Name() const override { return "KannalaBrandt8"; }
  std::string DescribeLens() const override;
  const PinholeIntrinsics& Intrinsics() const override { return intrinsics_; }
  const Distortion& Coefficients() const { return distortion_; }
  /// 1x4 CV_64F (k1, k2, k3, k4), cv::fisheye's order.
  cv::Mat CvDistortion() const;

  /// Works for any point but the camera centre, also beyond 90 degrees
  /// (z <= 0), which wide fisheye lenses see.
  Vec2 Project(const Vec3& p_c) const override;
  /// Ray with z = 1. A pixel seen at theta >= 90 degrees has no such ray: the
  /// result is then NaN (use Bearing, which is valid everywhere).
  Vec3 Unproject(const Vec2& px) const override;
  /// Unit vector of the pixel's viewing direction.
  Vec3 Bearing(const Vec2& px) const;
  std::unique_ptr<CameraModel> Clone() const override;

  /// theta_d(theta) of the header comment.
  double DistortAngle(double theta) const;
  /// Inverts DistortAngle by Newton's method; starts from theta = theta_d.
  double UndistortAngle(double theta_d) const;

 private:
  PinholeIntrinsics intrinsics_;
  Distortion distortion_;
};

}  // namespace fwslam
