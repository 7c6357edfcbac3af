#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "fwslam/core/error.h"
#include "fwslam/geometry/kannala_brandt_camera.h"

namespace fwslam {
namespace {

// TUM-VI's fisheye (ORB-SLAM3's TUM-VI.yaml), a real ~190 degree lens.
KannalaBrandt8Camera TumViCamera() {
  return KannalaBrandt8Camera({190.978477, 190.973307, 254.931706, 256.897442},
                              {0.003482389402, 0.000715034845, -0.002053236141, 0.000202936736},
                              512, 512);
}

// A strongly distorting lens, to exercise Newton beyond the near-identity case.
KannalaBrandt8Camera StrongCamera() {
  return KannalaBrandt8Camera({300.0, 310.0, 320.0, 240.0}, {-0.2, 0.05, -0.01, 0.001}, 640, 480);
}

// Points on rays at polar angles up to max_theta and every azimuth.
std::vector<Vec3> RayPoints(double max_theta, double depth) {
  std::vector<Vec3> points;
  constexpr int kAngles = 12, kAzimuths = 16;
  for (int a = 0; a <= kAngles; ++a) {
    const double theta = max_theta * a / kAngles;
    for (int b = 0; b < kAzimuths; ++b) {
      const double phi = 2.0 * M_PI * b / kAzimuths;
      points.push_back(depth * Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                    std::cos(theta)));
    }
  }
  return points;
}

TEST(KannalaBrandt8Camera, UnprojectInvertsProjectInFrontOfTheCamera) {
  for (const auto& camera : {TumViCamera(), StrongCamera()}) {
    for (const Vec3& p : RayPoints(80.0 * M_PI / 180.0, 3.0)) {
      const Vec3 ray = camera.Unproject(camera.Project(p));
      EXPECT_NEAR(ray.z(), 1.0, 0.0);
      EXPECT_NEAR(ray.x(), p.x() / p.z(), 1e-9 * (1.0 + std::abs(p.x() / p.z())));
      EXPECT_NEAR(ray.y(), p.y() / p.z(), 1e-9 * (1.0 + std::abs(p.y() / p.z())));
    }
  }
}

TEST(KannalaBrandt8Camera, BearingInvertsProjectBeyondNinetyDegrees) {
  const auto camera = TumViCamera();
  for (const Vec3& p : RayPoints(97.0 * M_PI / 180.0, 2.0)) {
    const Vec3 bearing = camera.Bearing(camera.Project(p));
    EXPECT_NEAR(bearing.norm(), 1.0, 1e-12);
    EXPECT_LT((bearing - p.normalized()).norm(), 1e-10) << p.transpose();
  }
  // Seen at 95 degrees: no z = 1 ray exists.
  const double theta = 95.0 * M_PI / 180.0;
  const Vec3 ray = camera.Unproject(camera.Project(Vec3(std::sin(theta), 0.0, std::cos(theta))));
  EXPECT_TRUE(std::isnan(ray.x()) && std::isnan(ray.y()) && std::isnan(ray.z()));
}

TEST(KannalaBrandt8Camera, ProjectMatchesOpenCVFisheye) {
  for (const auto& camera : {TumViCamera(), StrongCamera()}) {
    std::vector<cv::Point3d> points;
    for (const Vec3& p : RayPoints(85.0 * M_PI / 180.0, 4.0)) points.emplace_back(p.x(), p.y(), p.z());
    std::vector<cv::Point2d> expected;
    cv::fisheye::projectPoints(points, expected, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                               camera.Intrinsics().CvK(), camera.CvDistortion());
    for (size_t i = 0; i < points.size(); ++i) {
      const Vec2 px = camera.Project(Vec3(points[i].x, points[i].y, points[i].z));
      EXPECT_NEAR(px.x(), expected[i].x, 1e-9);
      EXPECT_NEAR(px.y(), expected[i].y, 1e-9);
    }
  }
}

TEST(KannalaBrandt8Camera, UnprojectMatchesOpenCVFisheyeUndistort) {
  const auto camera = StrongCamera();
  // All seen at less than 90 degrees (this lens reaches theta_d = 1.1 there).
  const std::vector<cv::Point2d> pixels{{150.5, 120.0}, {320.0, 240.0}, {600.0, 400.0}, {100.0, 450.0}};
  std::vector<cv::Point2d> normalized;
  cv::fisheye::undistortPoints(pixels, normalized, camera.Intrinsics().CvK(), camera.CvDistortion());
  for (size_t i = 0; i < pixels.size(); ++i) {
    const Vec3 ray = camera.Unproject(Vec2(pixels[i].x, pixels[i].y));
    // OpenCV stops its fixed-point iteration early; ours converges to 1e-14 rad.
    EXPECT_NEAR(ray.x(), normalized[i].x, 1e-6);
    EXPECT_NEAR(ray.y(), normalized[i].y, 1e-6);
  }
}

TEST(KannalaBrandt8Camera, AxisAndAngleFunctions) {
  const auto camera = StrongCamera();
  const Vec2 centre = camera.Project(Vec3(0, 0, 5));
  EXPECT_EQ(centre, Vec2(320.0, 240.0));
  EXPECT_EQ(camera.Unproject(centre), Vec3(0, 0, 1));
  for (double theta = 0.05; theta < 1.5; theta += 0.05) {
    EXPECT_NEAR(camera.UndistortAngle(camera.DistortAngle(theta)), theta, 1e-13);
  }
  const auto clone = camera.Clone();
  EXPECT_EQ(clone->Name(), "KannalaBrandt8");
  EXPECT_EQ(clone->Project(Vec3(0.3, -0.2, 1.0)), camera.Project(Vec3(0.3, -0.2, 1.0)));
  EXPECT_EQ(clone->width, 640);
  EXPECT_EQ(clone->height, 480);
}

TEST(KannalaBrandt8Camera, VirtualCameraMapsUndistortTheFisheye) {
  const auto camera = TumViCamera();
  const PinholeIntrinsics pinhole{150.0, 150.0, 199.5, 149.5};
  cv::Mat map_x, map_y;
  BuildVirtualCameraMaps(camera, pinhole, Mat3::Identity(), 400, 300, &map_x, &map_y);
  for (const auto& [u, v] : std::vector<std::pair<int, int>>{{0, 0}, {199, 149}, {399, 299}, {50, 250}}) {
    const Vec3 ray = pinhole.Unproject(Vec2(u, v));
    const Vec2 fisheye_px = camera.Project(ray);
    EXPECT_NEAR(map_x.at<float>(v, u), fisheye_px.x(), 1e-3);
    EXPECT_NEAR(map_y.at<float>(v, u), fisheye_px.y(), 1e-3);
    // And the fisheye pixel sees the pinhole pixel's ray.
    EXPECT_LT((camera.Unproject(fisheye_px) - ray).norm(), 1e-9);
  }
}

TEST(KannalaBrandt8Camera, RejectsBadIntrinsics) {
  try {
    KannalaBrandt8Camera({0.0, 300.0, 320.0, 240.0}, {}, 640, 480);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "camera: focal lengths must be positive");
  }
  try {
    KannalaBrandt8Camera({300.0, 300.0, 320.0, 240.0}, {}, 0, 480);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "camera: image size must be positive");
  }
}

}  // namespace
}  // namespace fwslam
