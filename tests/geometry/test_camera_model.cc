#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "fwslam/geometry/camera_model.h"

namespace fwslam {
namespace {

PinholeRadTanCamera TestCamera() {
  PinholeIntrinsics intrinsics{500.0, 505.0, 320.0, 180.0};
  PinholeRadTanCamera::Distortion distortion{-0.12, 0.05, 0.001, -0.0015, -0.01};
  return PinholeRadTanCamera(intrinsics, distortion, 640, 360);
}

TEST(CameraModel, UnprojectInvertsProject) {
  const auto camera = TestCamera();
  for (double x = -0.6; x <= 0.6; x += 0.15) {
    for (double y = -0.35; y <= 0.35; y += 0.1) {
      const Vec3 p(x * 4.0, y * 4.0, 4.0);
      const Vec3 ray = camera.Unproject(camera.Project(p));
      EXPECT_NEAR(ray.x(), x, 1e-9);
      EXPECT_NEAR(ray.y(), y, 1e-9);
    }
  }
}

TEST(CameraModel, ProjectMatchesOpenCV) {
  const auto camera = TestCamera();
  std::vector<cv::Point3d> points{{0.3, -0.2, 2.0}, {-1.0, 0.4, 3.0}, {0.01, 0.02, 1.0}};
  std::vector<cv::Point2d> expected;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera.Intrinsics().CvK(),
                    camera.CvDistortion(), expected);
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec2 px = camera.Project(Vec3(points[i].x, points[i].y, points[i].z));
    EXPECT_NEAR(px.x(), expected[i].x, 1e-9);
    EXPECT_NEAR(px.y(), expected[i].y, 1e-9);
  }
}

TEST(CameraModel, VirtualCameraMapsUndistortAndRotate) {
  const auto camera = TestCamera();
  const Mat3 R_real_virtual = ExpSO3(Vec3(0.02, -0.03, 0.01));
  cv::Mat map_x, map_y;
  BuildVirtualCameraMaps(camera, camera.Intrinsics(), R_real_virtual, 640, 360, &map_x, &map_y);
  // A virtual pixel must sample the real pixel that sees the same ray.
  const Vec2 virtual_px(400.0, 100.0);
  const Vec3 ray_virtual = camera.Intrinsics().Unproject(virtual_px);
  const Vec2 real_px = camera.Project(R_real_virtual * ray_virtual);
  EXPECT_NEAR(map_x.at<float>(100, 400), real_px.x(), 1e-3);
  EXPECT_NEAR(map_y.at<float>(100, 400), real_px.y(), 1e-3);
}

}  // namespace
}  // namespace fwslam
