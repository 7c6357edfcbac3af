#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <tuple>

#include "fwslam/core/error.h"
#include "fwslam/map/atlas.h"
#include "fwslam/map/frame.h"
#include "map_test_helpers.h"

namespace fwslam {
namespace {

using test::MakeKeypoint;

TEST(FeatureSet, GetFeaturesInAreaMatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0, test::kTestWidth), uy(0, test::kTestHeight);
  std::uniform_int_distribution<int> level(0, 7);
  std::vector<cv::KeyPoint> keypoints;
  std::vector<cv::Mat> descriptors;
  for (int i = 0; i < 3000; ++i) {
    keypoints.push_back(MakeKeypoint(ux(rng), uy(rng), level(rng)));
    descriptors.push_back(test::RandomDescriptor(rng));
  }
  // Points exactly on the search circle must be found (inclusive radius).
  keypoints.push_back(MakeKeypoint(100, 100, 2));
  keypoints.push_back(MakeKeypoint(110, 100, 2));
  descriptors.push_back(test::RandomDescriptor(rng));
  descriptors.push_back(test::RandomDescriptor(rng));
  const Frame frame = test::MakeFrame(0, keypoints, descriptors, SE3::Identity());
  EXPECT_EQ(frame.GetFeaturesInArea(100, 100, 10, 2, 2),
            (std::vector<size_t>{keypoints.size() - 2, keypoints.size() - 1}));

  std::uniform_real_distribution<double> radius(0, 60);
  size_t total_found = 0;
  for (int query = 0; query < 400; ++query) {
    const double x = ux(rng) * 1.2 - 60, y = uy(rng) * 1.2 - 30, r = radius(rng);
    int lo = level(rng), hi = level(rng);
    if (lo > hi) std::swap(lo, hi);
    if (query % 4 == 0) hi = Frame::kAnyLevel;
    std::vector<size_t> expected;
    for (size_t i = 0; i < keypoints.size(); ++i) {
      const double dx = keypoints[i].pt.x - x, dy = keypoints[i].pt.y - y;
      if (keypoints[i].octave >= lo && keypoints[i].octave <= hi && dx * dx + dy * dy <= r * r) {
        expected.push_back(i);
      }
    }
    ASSERT_EQ(frame.GetFeaturesInArea(x, y, r, lo, hi), expected) << "query " << query;
    total_found += expected.size();
  }
  EXPECT_GT(total_found, 2000u);  // The queries are not trivially empty.
}

TEST(FeatureSet, RawPathUndistortsKeypointsThroughTheLens) {
  PinholeRadTanCamera::Distortion distortion;
  distortion.k1 = -0.28;
  distortion.k2 = 0.07;
  distortion.p1 = 1e-3;
  distortion.p2 = -5e-4;
  const PinholeRadTanCamera lens(test::TestIntrinsics(), distortion, test::kTestWidth, test::kTestHeight);
  std::mt19937 rng(3);
  FrameFeatures features;
  features.pyramid = ScalePyramid::Make(8, 1.2);
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{5, 5}, {320, 180}, {630, 350}, {100, 300}}) {
    features.keypoints.push_back(MakeKeypoint(x, y, 1, 30.f));
    features.descriptors.push_back(test::RandomDescriptor(rng));
  }
  const Frame frame(FrameId(1), 0.5, features, lens);
  ASSERT_EQ(frame.NumFeatures(), 4u);
  for (size_t i = 0; i < frame.NumFeatures(); ++i) {
    const cv::KeyPoint& undistorted = frame.UndistortedKeypoint(i);
    const cv::KeyPoint& raw = frame.Features().Keypoints()[i];
    // Re-distorting the undistorted pixel gives the raw pixel back.
    const Vec2 back = lens.Project(frame.Intrinsics().Unproject(Vec2(undistorted.pt.x, undistorted.pt.y)));
    EXPECT_NEAR(back.x(), raw.pt.x, 1e-3);
    EXPECT_NEAR(back.y(), raw.pt.y, 1e-3);
    EXPECT_EQ(undistorted.octave, 1);
    EXPECT_FLOAT_EQ(undistorted.angle, 30.f);
    EXPECT_TRUE(frame.IsInImage(undistorted.pt.x, undistorted.pt.y));
  }
  // Barrel distortion: the corner moves outwards, so the bounds grow past the image.
  EXPECT_LT(frame.UndistortedKeypoint(0).pt.x, 5.f - 1.f);
  EXPECT_LT(frame.Features().Bounds().min_x, 0.0);
  EXPECT_GT(frame.Features().Bounds().max_x, test::kTestWidth);
  // The centre keypoint does not move.
  EXPECT_NEAR(frame.UndistortedKeypoint(1).pt.x, 320.f, 1e-4);
  EXPECT_EQ(frame.GetFeaturesInArea(frame.UndistortedKeypoint(3).pt.x, frame.UndistortedKeypoint(3).pt.y, 0.5),
            std::vector<size_t>{3});
}

TEST(Frame, RejectsInconsistentInputWithClearMessages) {
  std::mt19937 rng(1);
  FrameFeatures features;
  features.pyramid = ScalePyramid::Make(4, 1.2);
  features.keypoints = {MakeKeypoint(1, 1, 0), MakeKeypoint(2, 2, 0)};
  features.descriptors = test::RandomDescriptor(rng);
  try {
    Frame frame(FrameId(0), 0, features, test::TestIntrinsics(), 640, 360);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "FeatureSet: descriptors must be an N x 32 CV_8U Mat with one row per keypoint "
                 "(got 1 x 32 for 2 keypoints)");
  }
  features.descriptors.push_back(test::RandomDescriptor(rng));
  features.keypoints[1].octave = 4;
  EXPECT_THROW(Frame(FrameId(0), 0, features, test::TestIntrinsics(), 640, 360), Error);
  features.keypoints[1].octave = 3;
  Frame frame(FrameId(9), 0, features, test::TestIntrinsics(), 640, 360);
  try {
    frame.T_c_w();
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "Frame 9: pose not set");
  }
  EXPECT_FALSE(frame.HasPose());
  frame.SetOutlier(1, true);
  EXPECT_TRUE(frame.IsOutlier(1));
  EXPECT_EQ(frame.NumTrackedPoints(), 0);
}

TEST(ScalePyramid, MakeAndCheck) {
  const ScalePyramid pyramid = ScalePyramid::Make(3, 1.5);
  EXPECT_EQ(pyramid.scale_factors, (std::vector<double>{1.0, 1.5, 2.25}));
  EXPECT_EQ(pyramid.level_sigma2, (std::vector<double>{1.0, 2.25, 5.0625}));
  EXPECT_DOUBLE_EQ(pyramid.ScaleFactor(), 1.5);
  ScalePyramid bad = pyramid;
  bad.scale_factors[2] = 1.2;
  try {
    bad.Check();
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "ScalePyramid: scale factors must increase with the level");
  }
}

/// All of a FeatureSet's stored fields compare equal.
void ExpectSameData(const FeatureSetData& a, const FeatureSetData& b) {
  ASSERT_EQ(a.keypoints.size(), b.keypoints.size());
  for (size_t i = 0; i < a.keypoints.size(); ++i) {
    EXPECT_EQ(a.keypoints[i].pt, b.keypoints[i].pt);
    EXPECT_EQ(a.undistorted_keypoints[i].pt, b.undistorted_keypoints[i].pt);
    EXPECT_EQ(a.keypoints[i].octave, b.keypoints[i].octave);
    EXPECT_EQ(a.keypoints[i].angle, b.keypoints[i].angle);
  }
  EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_HAMMING), 0);
  EXPECT_EQ(a.pyramid.scale_factors, b.pyramid.scale_factors);
  EXPECT_EQ(a.intrinsics.fx, b.intrinsics.fx);
  EXPECT_EQ(a.intrinsics.cx, b.intrinsics.cx);
  EXPECT_EQ(a.bounds.min_x, b.bounds.min_x);
  EXPECT_EQ(a.bounds.max_y, b.bounds.max_y);
  EXPECT_EQ(a.grid_cols, b.grid_cols);
  EXPECT_EQ(a.grid_rows, b.grid_rows);
}

TEST(FeatureSet, RebuiltFromItsDataIsTheSame) {
  // The raw path: the undistorted positions and bounds come from the lens,
  // which the stored data no longer needs.
  PinholeRadTanCamera::Distortion distortion;
  distortion.k1 = -0.2;
  const PinholeRadTanCamera lens(test::TestIntrinsics(), distortion, test::kTestWidth, test::kTestHeight);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> ux(0, test::kTestWidth), uy(0, test::kTestHeight);
  FrameFeatures features;
  features.pyramid = ScalePyramid::Make(8, 1.2);
  for (int i = 0; i < 500; ++i) {
    features.keypoints.push_back(MakeKeypoint(ux(rng), uy(rng), i % 8, static_cast<float>(i)));
    features.descriptors.push_back(test::RandomDescriptor(rng));
  }
  FrameOptions options;
  options.grid_cols = 40;
  options.grid_rows = 30;
  const FeatureSet original(features, lens, options);
  const FeatureSetData data = original.Data();
  const FeatureSet rebuilt(data);
  ExpectSameData(rebuilt.Data(), data);
  // The search grid is rebuilt the same way.
  for (const auto& [x, y, r] : std::vector<std::tuple<double, double, double>>{
           {320, 180, 40}, {0, 0, 60}, {600, 340, 25}, {100, 250, 80}}) {
    EXPECT_EQ(rebuilt.GetFeaturesInArea(x, y, r, 1, 5), original.GetFeaturesInArea(x, y, r, 1, 5));
  }
  // Data() hands out a copy: writing it leaves the set unchanged.
  FeatureSetData copy = original.Data();
  copy.descriptors.at<uint8_t>(0, 0) ^= 0xFF;
  EXPECT_EQ(cv::norm(original.Descriptors(), data.descriptors, cv::NORM_HAMMING), 0);
}

TEST(FeatureSet, InconsistentDataIsRejected) {
  std::mt19937 rng(4);
  const FeatureSetData good = test::MakeGridFrame(0, 10, SE3::Identity(), rng).Features().Data();
  auto expect_error = [&](const std::function<void(FeatureSetData&)>& edit, const std::string& message) {
    FeatureSetData data = good;
    edit(data);
    try {
      FeatureSet set(std::move(data));
      ADD_FAILURE() << "no error, expected: " << message;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  expect_error([](FeatureSetData& d) { d.undistorted_keypoints.pop_back(); },
               "FeatureSet: 10 keypoints but 9 undistorted keypoints");
  expect_error([](FeatureSetData& d) { d.undistorted_keypoints[3].octave = 2; },
               "FeatureSet: keypoint 3 has octave 0 but its undistorted copy 2");
  expect_error([](FeatureSetData& d) { d.bounds.max_x = d.bounds.min_x; },
               "FeatureSet: image bounds must be finite with min < max");
  expect_error([](FeatureSetData& d) { d.intrinsics.fx = 0; }, "FeatureSet: intrinsics must be finite with fx, fy > 0");
  expect_error([](FeatureSetData& d) { d.grid_cols = 0; }, "FrameOptions: grid_cols and grid_rows must be >= 1");
  // Issue #20 (found by fuzz_atlas_payload): a stored grid size no map has.
  expect_error([](FeatureSetData& d) { d.grid_cols = d.grid_rows = 1 << 16; },
               "FrameOptions: a grid of 65536 x 65536 cells is more than 12288");
  expect_error([](FeatureSetData& d) { d.keypoints[0].octave = d.undistorted_keypoints[0].octave = 9; },
               "FeatureSet: keypoint octave 9 outside the pyramid");
}

TEST(Frame, StabilizerRotationIsCopiedIntoTheKeyFrame) {
  std::mt19937 rng(6);
  Frame frame = test::MakeGridFrame(3, 10, SE3::Identity(), rng);
  EXPECT_EQ(frame.R_virtual_real(), Mat3::Identity());
  const Mat3 R_virtual_real = ExpSO3(Vec3(0.05, -0.02, 0.01));
  frame.SetR_virtual_real(R_virtual_real);
  Atlas atlas;
  const auto keyframe = atlas.ActiveMap()->CreateKeyFrame(frame);
  EXPECT_EQ(keyframe->R_virtual_real(), R_virtual_real);
  EXPECT_EQ(keyframe->Data().R_virtual_real, R_virtual_real);
  // A copy: the frame's later changes do not reach the keyframe.
  frame.SetR_virtual_real(Mat3::Identity());
  EXPECT_EQ(keyframe->R_virtual_real(), R_virtual_real);
}

}  // namespace
}  // namespace fwslam
