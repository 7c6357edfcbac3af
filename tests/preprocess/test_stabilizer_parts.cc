// The stabilizer's parts alone: rotation fit, flapping estimator, path filter,
// virtual-camera maps.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"
#include "fwslam/preprocess/flapping_estimator.h"
#include "fwslam/preprocess/flapping_harmonics.h"
#include "fwslam/preprocess/path_filter.h"
#include "fwslam/preprocess/rotation_fit.h"
#include "fwslam/preprocess/video_stabilizer.h"
#include "fwslam/preprocess/virtual_camera_warper.h"
#include "synthetic_rotation.h"

namespace fwslam {
namespace {

constexpr double kDeg = CV_PI / 180.0;

TEST(RotationFit, RecoversRotationDespiteOutliers) {
  cv::RNG rng(1);
  const Mat3 R = ExpSO3(Vec3(0.04, -0.02, 0.01));
  constexpr double kFocal = 500.0;
  std::vector<Vec3> prev, curr;
  for (int i = 0; i < 300; ++i) {
    const Vec3 ray(rng.uniform(-0.6, 0.6), rng.uniform(-0.35, 0.35), 1.0);
    Vec3 moved = R * ray;
    moved /= moved.z();
    moved.x() += rng.gaussian(0.3 / kFocal);
    moved.y() += rng.gaussian(0.3 / kFocal);
    if (i % 5 == 0) moved.head<2>() += Vec2(rng.uniform(-30.0, 30.0), rng.uniform(-30.0, 30.0)) / kFocal;
    prev.push_back(ray);
    curr.push_back(moved);
  }
  const RotationFitResult fit = FitRotation(prev, curr, kFocal, {});
  ASSERT_TRUE(fit.valid);
  EXPECT_LT(LogSO3(fit.R_curr_prev.transpose() * R).norm(), 0.003 * kDeg);
  EXPECT_NEAR(fit.inlier_fraction, 0.8, 0.03);
  EXPECT_LT(fit.rms_px, 0.5);
}

// Inter-frame rotations of a sinusoidal pitch jitter plus aliased vibration.
void FeedSinusoid(FlappingEstimator* estimator, double hz, double amplitude_deg, int frames, double fps) {
  cv::RNG rng(2);
  double previous = 0.0, a1 = 0.0, a2 = 0.0;
  for (int i = 0; i < frames; ++i) {
    const double t = i / fps;
    const double angle = amplitude_deg * kDeg * std::sin(2 * CV_PI * hz * t) +
                         0.1 * kDeg * std::sin(2 * CV_PI * 47.0 * t) + rng.gaussian(0.02 * kDeg);
    estimator->PushRotation(Vec3(angle - previous, 0.1 * (angle - previous), 0.001));
    // Image acceleration ~ f * second difference of the angle, along y.
    estimator->PushAcceleration(Vec2(0.0, 500.0 * (angle - 2 * a1 + a2)));
    a2 = a1;
    a1 = angle;
    previous = angle;
  }
}

TEST(FlappingEstimator, FindsFrequencyInBand) {
  for (double hz : {6.0, 8.0, 10.0, 12.5}) {
    FlappingEstimator estimator({}, 30.0);
    FeedSinusoid(&estimator, hz, 2.0, 120, 30.0);
    const FlappingEstimate e = estimator.Estimate();
    ASSERT_TRUE(e.flapping) << hz;
    EXPECT_NEAR(e.frequency_hz, hz, 0.15) << hz;
    EXPECT_NEAR(e.spectral_hz, hz, 0.15) << hz;
    EXPECT_TRUE(e.cross_check_ok) << hz << ": segmentation " << e.segmentation_hz;
    EXPECT_NEAR(e.amplitude_deg, 2.0, 0.3) << hz;
  }
}

TEST(FlappingEstimator, NoFlappingOnSmoothMotionOrNoise) {
  FlappingEstimator estimator({}, 30.0);
  cv::RNG rng(4);
  for (int i = 0; i < 120; ++i) {
    estimator.PushRotation(Vec3(0.002 + rng.gaussian(0.01 * kDeg), rng.gaussian(0.01 * kDeg), 0.0));
    estimator.PushAcceleration(Vec2(rng.gaussian(0.05), rng.gaussian(0.05)));
  }
  const FlappingEstimate e = estimator.Estimate();
  EXPECT_TRUE(e.ready);
  EXPECT_FALSE(e.flapping);
  EXPECT_EQ(e.frequency_hz, 0.0);
}

TEST(PathFilter, KeepsTheTrendAndRemovesFlappingAndVibration) {
  constexpr double kFps = 30.0;
  for (double hz : {6.0, 8.0, 10.0}) {
    std::vector<Vec3> path, trend;
    for (int i = 0; i < 60; ++i) {
      const double t = i / kFps;
      const Vec3 base(0.02 * t + 0.01 * t * t, -0.03 * t, 0.005);
      trend.push_back(base);
      path.push_back(base + Vec3(3.0 * kDeg * std::sin(2 * CV_PI * hz * t + 0.3),
                                 0.5 * kDeg * std::sin(2 * CV_PI * hz * t),
                                 0.1 * kDeg * std::sin(2 * CV_PI * 53.0 * t)));
    }
    // Evaluated where the online stabilizer does: 3 frames before the end.
    for (int index : {30, 56}) {
      const Vec3 smooth = FilterPathAt(path, index, kFps, hz, 1.0 / hz);
      EXPECT_LT((smooth - trend[index]).norm(), 0.25 * kDeg) << hz << " Hz at " << index;
    }
  }
  EXPECT_THROW(FilterPathAt({}, 0, kFps, 8.0, 0.125), Error);
}

TEST(FlappingHarmonics, RemovesADriftingFlapWhereTheFilterAloneLeavesIt) {
  // A 2 s window whose flapping drifts from 7 to 9 Hz (with a second
  // harmonic) over a curving trend; the estimate says 8 Hz, as a lagging
  // estimator would. Evaluated 3 frames before the end, as online.
  constexpr double kFps = 30.0;
  std::vector<Vec3> path, trend;
  for (int i = 0; i < 60; ++i) {
    const double t = i / kFps;
    const double phase = 2 * CV_PI * (7.0 * t + 0.5 * t * t);  // 7 Hz + 1 Hz/s.
    const Vec3 base(0.02 * t + 0.01 * t * t, -0.03 * t, 0.005);
    trend.push_back(base);
    path.push_back(base + kDeg * Vec3(3.0 * std::sin(phase + 0.3) + 0.45 * std::sin(2 * phase + 1.0),
                                      0.6 * std::sin(phase + 1.2), 1.0 * std::sin(phase - 0.4)));
  }
  constexpr int kIndex = 56;
  constexpr double kEstimateHz = 8.0;
  const double filter_only = (FilterPathAt(path, kIndex, kFps, kEstimateHz, 1.0 / kEstimateHz) - trend[kIndex]).norm();
  FlappingHarmonicsConfig two;
  two.harmonics = 2;
  const std::vector<Vec3> cleaned = RemoveFlappingHarmonics(path, kFps, kEstimateHz, two);
  const double with_harmonics =
      (FilterPathAt(cleaned, kIndex, kFps, kEstimateHz, 1.0 / kEstimateHz) - trend[kIndex]).norm();
  EXPECT_LT(with_harmonics, 0.03 * kDeg);
  EXPECT_LT(with_harmonics, 0.25 * filter_only);
  std::cout << "drifting flap, 3 frames from the end: filter alone " << filter_only / kDeg << " deg, harmonics first "
            << with_harmonics / kDeg << " deg\n";
  FlappingHarmonicsConfig none;
  none.harmonics = 0;
  EXPECT_EQ(RemoveFlappingHarmonics(path, kFps, kEstimateHz, none), path);
  EXPECT_THROW(RemoveFlappingHarmonics(path, kFps, 0.0, {}), Error);
  none.harmonics = -1;
  EXPECT_THROW(none.Check(), Error);
}

TEST(VirtualCameraWarper, CoarseMapsMatchExactMaps) {
  // The virtual camera must stay an exact pinhole image: the coarse grid's
  // bilinear interpolation close to the exact map everywhere, also at the
  // largest correction the stabilizer applies. The error scales with the
  // map's curvature per pixel, so with the default 16 px step it is larger
  // on small images: 0.02 px at 1920x1080 (measured <= 0.011), 0.05 px at
  // 640x360 (measured 0.027-0.031; Stabilizer.map_grid_step 8 would quarter it).
  const double max_correction_deg = StabilizerConfig().max_correction_deg;
  for (const auto& [width, bound_px] : {std::pair<int, double>{640, 0.05}, {1920, 0.02}}) {
    const auto camera = testing::TestCamera(width, width * 9 / 16);
    const VirtualCameraWarper warper(camera, {});
    for (const Vec3& tilt : {Vec3(0.0, max_correction_deg, 0.0), Vec3(max_correction_deg, 0.0, 0.0)}) {
      cv::Mat grid_x, grid_y, grid_mask, exact_x, exact_y;
      warper.BuildMaps(ExpSO3(tilt * kDeg), &grid_x, &grid_y, &grid_mask);
      BuildVirtualCameraMaps(camera, camera.Intrinsics(), ExpSO3(tilt * kDeg), camera.width, camera.height,
                             &exact_x, &exact_y);
      cv::Mat dx = grid_x - exact_x, dy = grid_y - exact_y, error;
      cv::magnitude(dx, dy, error);
      double max_tilt_error = 0.0;
      cv::minMaxLoc(error, nullptr, &max_tilt_error);
      EXPECT_LT(max_tilt_error, bound_px) << width << " px, tilt " << tilt.transpose() << " deg";
    }
    const Mat3 R_real_virtual = ExpSO3(Vec3(3.0, -1.5, 2.0) * kDeg);
    cv::Mat map_x, map_y, mask, exact_x, exact_y;
    warper.BuildMaps(R_real_virtual, &map_x, &map_y, &mask);
    BuildVirtualCameraMaps(camera, camera.Intrinsics(), R_real_virtual, camera.width, camera.height, &exact_x,
                           &exact_y);
    double max_error = 0.0;
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        max_error = std::max<double>(max_error, std::hypot(map_x.at<float>(v, u) - exact_x.at<float>(v, u),
                                                   map_y.at<float>(v, u) - exact_y.at<float>(v, u)));
        // The mask marks exactly the pixels whose source lies 3 px inside the real image.
        const float x = exact_x.at<float>(v, u), y = exact_y.at<float>(v, u);
        const bool inside = x >= 3.05f && y >= 3.05f && x <= camera.width - 4.05f && y <= camera.height - 4.05f;
        const bool outside = x < 2.95f || y < 2.95f || x > camera.width - 3.95f || y > camera.height - 3.95f;
        if (inside) {
          ASSERT_EQ(mask.at<uchar>(v, u), 255) << u << "," << v;
        }
        if (outside) {
          ASSERT_EQ(mask.at<uchar>(v, u), 0) << u << "," << v;
        }
      }
    }
    EXPECT_LT(max_error, bound_px) << width;
    // The fixed-point maps Warp uses decode to the same positions within 1/64 px per axis.
    cv::Mat map_xy, map_frac, mask_fixed;
    warper.BuildFixedPointMaps(R_real_virtual, &map_xy, &map_frac, &mask_fixed);
    double max_quantisation = 0.0;
    for (int v = 0; v < camera.height; v += 7) {
      for (int u = 0; u < camera.width; u += 5) {
        if (!mask.at<uchar>(v, u)) continue;
        const cv::Vec2s xy = map_xy.at<cv::Vec2s>(v, u);
        const int frac = map_frac.at<ushort>(v, u);
        const double x = xy[0] + (frac % cv::INTER_TAB_SIZE) / double(cv::INTER_TAB_SIZE);
        const double y = xy[1] + (frac / cv::INTER_TAB_SIZE) / double(cv::INTER_TAB_SIZE);
        max_quantisation = std::max({max_quantisation, std::abs(x - map_x.at<float>(v, u)),
                                     std::abs(y - map_y.at<float>(v, u))});
      }
    }
    // Half a 1/32 step per axis, plus float rounding of the offset arithmetic.
    EXPECT_LT(max_quantisation, 1.0 / 64 + 1.0 / 256);
    EXPECT_EQ(cv::countNonZero(mask_fixed != mask), 0);
    const double valid = static_cast<double>(cv::countNonZero(mask)) / mask.total();
    EXPECT_GT(valid, 0.7);
    EXPECT_LT(valid, 0.97);
  }
}

TEST(VirtualCameraWarper, GreyWarpEqualsOpenCVRemap) {
  // Warp remaps band by band with reused map buffers: the result is one
  // cv::remap (INTER_LINEAR, constant-0 border) of the whole frame on the
  // fixed-point maps, exactly, borders and band seams included, grey and colour.
  const auto camera = testing::TestCamera(640, 360);
  VirtualCameraWarper warper(camera, {});
  const Mat3 R_real_virtual = ExpSO3(Vec3(3.0, -1.5, 2.0) * kDeg);
  cv::Mat grey(camera.height, camera.width, CV_8U);
  cv::RNG(7).fill(grey, cv::RNG::UNIFORM, 0, 256);
  cv::Mat warped, mask, map_xy, map_frac, mask_fixed, reference;
  warper.Warp(grey, R_real_virtual, &warped, &mask);
  warper.BuildFixedPointMaps(R_real_virtual, &map_xy, &map_frac, &mask_fixed);
  cv::remap(grey, reference, map_xy, map_frac, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  EXPECT_EQ(cv::countNonZero(warped != reference), 0);
  EXPECT_EQ(cv::countNonZero(mask != mask_fixed), 0);
  // Some output pixels read across the border (partly outside the image).
  EXPECT_GT(cv::countNonZero((mask == 0) & (reference > 0)), 100);
  cv::Mat colour, colour_reference;
  cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
  warper.Warp(colour, R_real_virtual, &warped, &mask);
  cv::remap(colour, colour_reference, map_xy, map_frac, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  EXPECT_EQ(cv::norm(warped, colour_reference, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace fwslam
