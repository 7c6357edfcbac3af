#pragma once
// Camera models. A model maps a point in the camera frame (x right, y down,
// z forward) to a distorted pixel and back. SLAM works in the undistorted
// pinhole ("virtual") camera given by Intrinsics; a CameraModel adds the lens.

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "fwslam/core/types.h"
#include "fwslam/geometry/camera_keys.h"

namespace fwslam {

/// Ideal pinhole intrinsics (no distortion), pixels.
struct PinholeIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;

  Mat3 K() const;
  Mat3 Kinv() const;
  cv::Mat CvK() const;  ///< 3x3 CV_64F.
  /// Pixel of a point in the camera frame; z must be positive.
  Vec2 Project(const Vec3& p_c) const { return {fx * p_c.x() / p_c.z() + cx, fy * p_c.y() / p_c.z() + cy}; }
  /// Ray (z = 1) through a pixel.
  Vec3 Unproject(const Vec2& px) const { return {(px.x() - cx) / fx, (px.y() - cy) / fy, 1.0}; }
};

/// Interface of a lens model. Settings files name a model by its Name() (ORB-SLAM3's
/// Camera.type); geometry/camera_factory.h builds it from its keys.
class CameraModel {
 public:
  virtual ~CameraModel() = default;
  virtual std::string Name() const = 0;
  /// The lens beyond the pinhole part, e.g. "k1=-0.1 k2=0.01 ..." (empty when none).
  virtual std::string DescribeLens() const = 0;
  /// "<Name> <width>x<height> fx=.. fy=.. cx=.. cy=.. <DescribeLens>", for logs.
  std::string Describe() const;
  /// The pinhole part (focal lengths and principal point).
  virtual const PinholeIntrinsics& Intrinsics() const = 0;
  /// Distorted pixel of a point in the camera frame (z > 0).
  virtual Vec2 Project(const Vec3& p_c) const = 0;
  /// Ray with z = 1 whose projection is the given distorted pixel.
  virtual Vec3 Unproject(const Vec2& px) const = 0;
  virtual std::unique_ptr<CameraModel> Clone() const = 0;
  int width = 0;
  int height = 0;

 protected:
  /// Validates the pinhole part and the image size shared by every lens model
  /// and sets width/height; throws Error otherwise.
  void InitPinholeAndSize(const PinholeIntrinsics& intrinsics, int width_px, int height_px);
};

/// Pinhole with OpenCV's radial-tangential (Brown-Conrady) distortion
/// k1, k2, p1, p2, k3 — the model of ORB-SLAM3's "PinHole" camera type.
class PinholeRadTanCamera final : public CameraModel {
 public:
  struct Distortion {
    double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
    bool IsZero() const { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0; }
  };

  PinholeRadTanCamera(const PinholeIntrinsics& intrinsics, const Distortion& distortion,
                      int width, int height);

  /// Reads Camera.k1, k2, p1, p2 (all or none) and the optional k3 (or Camera1.*).
  static CameraBuilder Parse(CameraKeys& keys);

  std::string Name() const override { return "PinHole"; }
  std::string DescribeLens() const override;
  const PinholeIntrinsics& Intrinsics() const override { return intrinsics_; }
  const Distortion& Coefficients() const { return distortion_; }
  /// 1x5 CV_64F (k1, k2, p1, p2, k3), OpenCV's order.
  cv::Mat CvDistortion() const;
  Vec2 Project(const Vec3& p_c) const override;
  Vec3 Unproject(const Vec2& px) const override;
  std::unique_ptr<CameraModel> Clone() const override;

  /// Distorts a normalized image point (x/z, y/z).
  Vec2 DistortNormalized(const Vec2& xn) const;
  /// Inverts DistortNormalized by Gauss-Newton (converges in a few steps for
  /// the moderate distortion of real lenses).
  Vec2 UndistortNormalized(const Vec2& xd) const;

 private:
  PinholeIntrinsics intrinsics_;
  Distortion distortion_;
};

/// Maps for cv::remap that render the undistorted image of a virtual pinhole
/// camera `virtual_intrinsics` (width x height) rotated by R_real_virtual
/// relative to the real camera: one remap both undistorts and applies the
/// rotation K R K^-1. Identity rotation gives plain undistortion.
void BuildVirtualCameraMaps(const CameraModel& real, const PinholeIntrinsics& virtual_intrinsics,
                            const Mat3& R_real_virtual, int width, int height, cv::Mat* map_x,
                            cv::Mat* map_y);

}  // namespace fwslam
