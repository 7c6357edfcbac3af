#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "fwslam/features/feature_matching.h"
#include "fwslam/features/orb_extractor.h"
#include "fwslam/geometry/two_view_geometry.h"
#include "fwslam/geometry/two_view_reconstruction.h"
#include "procedural_image.h"

namespace fwslam {
namespace {

// A textured plane seen by two pinhole cameras: view 2 sits T_2_1 from view 1
// and its image is view 1's warped by the plane homography, so the true match
// of every pixel, and the epipolar geometry, are known exactly.
struct PlaneScene {
  PinholeIntrinsics k{500.0, 500.0, 320.0, 240.0};
  SE3 T_2_1;
  Mat3 H21;  // x2 ~ H21 x1.
  cv::Mat image1, image2;

  explicit PlaneScene(uint64_t seed, const Vec3& t_2_1 = Vec3(-0.15, 0.03, 0.05)) {
    // Plane n^T p_1 = d in view 1: tilted 20 degrees about x, 4 m away.
    const Vec3 n = Eigen::AngleAxisd(20.0 * M_PI / 180.0, Vec3::UnitX()) * Vec3::UnitZ();
    const double d = 4.0;
    T_2_1 = MakeSE3(Quat(Eigen::AngleAxisd(2.0 * M_PI / 180.0, Vec3(0.2, 1.0, 0.1).normalized())),
                    t_2_1);
    // p_2 = R p_1 + t and n^T p_1 / d = 1 give p_2 = (R + t n^T / d) p_1.
    H21 = k.K() * (T_2_1.linear() + T_2_1.translation() * n.transpose() / d) * k.Kinv();
    image1 = testing::ProceduralTexture({640, 480}, seed);
    cv::Mat H(3, 3, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) H.at<double>(r, c) = H21(r, c);
    cv::warpPerspective(image1, image2, H, image1.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT_101);
  }

  double TransferError(const cv::KeyPoint& k1, const cv::KeyPoint& k2) const {
    const Vec3 x2 = H21 * Vec3(k1.pt.x, k1.pt.y, 1.0);
    return (x2.head<2>() / x2.z() - Vec2(k2.pt.x, k2.pt.y)).norm();
  }
};

struct Features {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

Features Extract(const cv::Mat& image) {
  ORBextractorConfig config;
  config.num_features = 1000;
  ORBextractor extractor(config);
  Features f;
  extractor.Extract(image, cv::Mat(), &f.keypoints, &f.descriptors);
  return f;
}

TEST(KeypointGrid, WindowQueryEqualsBruteForce) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> x(-5.f, 645.f), y(-5.f, 485.f);
  std::vector<cv::KeyPoint> keypoints;
  for (int i = 0; i < 2000; ++i) keypoints.emplace_back(cv::Point2f(x(rng), y(rng)), 31.f, 0.f, 0.f, i % 4);
  const KeypointGrid grid(keypoints, {640, 480});
  std::vector<int> found;
  for (int q = 0; q < 50; ++q) {
    const float cx = x(rng), cy = y(rng), radius = 5.f + q;
    grid.FeaturesInArea(cx, cy, radius, 1, 2, &found);
    std::vector<int> expected;
    for (int i = 0; i < 2000; ++i) {
      const cv::KeyPoint& k = keypoints[static_cast<size_t>(i)];
      if (k.octave >= 1 && k.octave <= 2 && std::abs(k.pt.x - cx) < radius && std::abs(k.pt.y - cy) < radius)
        expected.push_back(i);
    }
    EXPECT_EQ(found, expected);
  }
  // Every keypoint within the band of a line is among the line's candidates.
  for (int q = 0; q < 50; ++q) {
    const double angle = q * 0.37;
    const Vec3 line(std::cos(angle), std::sin(angle), -(std::cos(angle) * x(rng) + std::sin(angle) * y(rng)));
    grid.CellsNearLine(line, 4.f, &found);
    std::sort(found.begin(), found.end());
    for (int i = 0; i < 2000; ++i) {
      const cv::KeyPoint& k = keypoints[static_cast<size_t>(i)];
      if (std::abs(line.dot(Vec3(k.pt.x, k.pt.y, 1.0))) < 4.0) {
        EXPECT_TRUE(std::binary_search(found.begin(), found.end(), i)) << "line " << q << " point " << i;
      }
    }
    EXPECT_LT(found.size(), 2000u / 4);  // And the band is narrow.
  }
}

// Keypoints beyond the image (undistorted ones can be) sit in the edge cells:
// a line whose band passes them there still finds them (a clang build's
// random keypoints of the test above found the case; gcc's draw did not).
TEST(KeypointGrid, LineBandReachesKeypointsBeyondTheImage) {
  std::vector<cv::KeyPoint> keypoints;
  keypoints.emplace_back(cv::Point2f(-4.f, 95.5f), 31.f);  // Left of the image, on y = x + 99.5.
  keypoints.emplace_back(cv::Point2f(300.f, -3.5f), 31.f);  // Above it, on y = -3.5.
  keypoints.emplace_back(cv::Point2f(-3.5f, 200.f), 31.f);  // Left of it, on x = -3.5.
  const KeypointGrid grid(keypoints, {640, 480});
  std::vector<int> found;
  const std::vector<std::pair<Vec3, int>> lines = {
      {Vec3(1.0, -1.0, 99.5), 0}, {Vec3(0.0, 1.0, 3.5), 1}, {Vec3(1.0, 0.0, 3.5), 2}};
  for (const auto& [line, index] : lines) {
    grid.CellsNearLine(line, 2.f, &found);
    EXPECT_NE(std::find(found.begin(), found.end(), index), found.end()) << "keypoint " << index;
  }
}

TEST(SearchForInitialization, MostMatchesAreCorrectUnderASmallMotion) {
  const PlaneScene scene(21);
  const Features f1 = Extract(scene.image1), f2 = Extract(scene.image2);
  const KeypointGrid grid2(f2.keypoints, scene.image2.size());
  std::vector<cv::Point2f> search(f1.keypoints.size());
  for (size_t i = 0; i < search.size(); ++i) search[i] = f1.keypoints[i].pt;
  std::vector<int> matches12;
  const int count = SearchForInitialization(f1.keypoints, f1.descriptors, grid2, f2.descriptors,
                                            InitializationMatchOptions(), &search, &matches12);
  int level0 = 0, correct = 0, counted = 0;
  std::vector<int> used(f2.keypoints.size(), 0);
  for (size_t i1 = 0; i1 < matches12.size(); ++i1) {
    level0 += f1.keypoints[i1].octave == 0 ? 1 : 0;
    const int i2 = matches12[i1];
    if (i2 < 0) continue;
    ++counted;
    EXPECT_EQ(f1.keypoints[i1].octave, 0);
    EXPECT_EQ(f2.keypoints[static_cast<size_t>(i2)].octave, 0);
    EXPECT_EQ(search[i1], f2.keypoints[static_cast<size_t>(i2)].pt);
    EXPECT_EQ(++used[static_cast<size_t>(i2)], 1) << "target matched twice";
    if (scene.TransferError(f1.keypoints[i1], f2.keypoints[static_cast<size_t>(i2)]) < 2.0) ++correct;
  }
  EXPECT_EQ(count, counted);
  const double precision = static_cast<double>(correct) / count;
  std::printf("initialization matching: %d matches of %d level-0 keypoints, precision %.3f\n", count, level0,
              precision);
  EXPECT_GT(precision, 0.95);
  EXPECT_GT(count, level0 / 3);
}

TEST(SearchEpipolar, FindsCorrectMatchesAlongEpipolarLines) {
  const PlaneScene scene(22);
  const Features f1 = Extract(scene.image1), f2 = Extract(scene.image2);
  const KeypointGrid grid2(f2.keypoints, scene.image2.size());
  const Mat3 F12 = ComputeF12(scene.k, scene.k, scene.T_2_1.inverse());
  ORBextractorConfig config;
  const ORBextractor extractor(config);
  const auto matches = SearchEpipolar(f1.keypoints, f1.descriptors, grid2, f2.descriptors, F12,
                                      extractor.LevelSigma2(), EpipolarMatchOptions());
  int correct = 0;
  for (const auto& [i1, i2] : matches) {
    const cv::KeyPoint& k1 = f1.keypoints[static_cast<size_t>(i1)];
    const cv::KeyPoint& k2 = f2.keypoints[static_cast<size_t>(i2)];
    const double d2 = SquaredEpipolarDistance2(F12, Vec2(k1.pt.x, k1.pt.y), Vec2(k2.pt.x, k2.pt.y));
    EXPECT_LT(d2, 3.841 * extractor.LevelSigma2()[static_cast<size_t>(k2.octave)]);
    if (scene.TransferError(k1, k2) < 2.0 * extractor.ScaleFactors()[static_cast<size_t>(k2.octave)]) ++correct;
  }
  const double precision = static_cast<double>(correct) / matches.size();
  std::printf("epipolar matching: %zu matches, precision %.3f\n", matches.size(), precision);
  EXPECT_GT(precision, 0.95);
  EXPECT_GT(matches.size(), 300u);

  // Keypoints flagged unusable are never matched.
  std::vector<bool> usable1(f1.keypoints.size(), true);
  for (size_t i = 0; i < usable1.size(); i += 2) usable1[i] = false;
  for (const auto& [i1, i2] : SearchEpipolar(f1.keypoints, f1.descriptors, grid2, f2.descriptors, F12,
                                              extractor.LevelSigma2(), EpipolarMatchOptions(), usable1)) {
    EXPECT_TRUE(usable1[static_cast<size_t>(i1)]);
  }
}

// The monocular initialization chain on images: extract, match in windows,
// reconstruct. The textured plane must give the homography and the true motion.
TEST(InitializationPipeline, RecoversThePlaneMotionFromImages) {
  const PlaneScene scene(23, Vec3(-0.3, 0.02, 0.0));
  const Features f1 = Extract(scene.image1), f2 = Extract(scene.image2);
  const KeypointGrid grid2(f2.keypoints, scene.image2.size());
  std::vector<cv::Point2f> search(f1.keypoints.size());
  for (size_t i = 0; i < search.size(); ++i) search[i] = f1.keypoints[i].pt;
  std::vector<int> matches12;
  SearchForInitialization(f1.keypoints, f1.descriptors, grid2, f2.descriptors, InitializationMatchOptions(),
                          &search, &matches12);
  const TwoViewReconstruction reconstruction(scene.k, TwoViewReconstructionOptions());
  TwoViewReconstruction::Result result;
  const auto summary = reconstruction.Reconstruct(f1.keypoints, f2.keypoints, matches12, &result);
  ASSERT_TRUE(summary.success) << summary.message;
  EXPECT_EQ(summary.model, TwoViewReconstruction::Model::kHomography);
  const double rotation_error = LogSO3(result.R21.transpose() * scene.T_2_1.linear()).norm() * 180.0 / M_PI;
  const double translation_error =
      std::acos(std::clamp(result.t21.dot(scene.T_2_1.translation().normalized()), -1.0, 1.0)) * 180.0 / M_PI;
  std::printf("pipeline: %s | R error %.3f deg, t error %.3f deg\n", summary.message.c_str(), rotation_error,
              translation_error);
  EXPECT_LT(rotation_error, 0.1);
  EXPECT_LT(translation_error, 2.0);
}

TEST(ComputeF12, TrueCorrespondencesSatisfyTheConstraint) {
  const PinholeIntrinsics k1{400.0, 410.0, 300.0, 200.0}, k2{520.0, 515.0, 330.0, 250.0};
  const SE3 T_1_2 = MakeSE3(Quat(Eigen::AngleAxisd(0.2, Vec3(1, 2, 3).normalized())), Vec3(0.5, -0.1, 0.2));
  const Mat3 F12 = ComputeF12(k1, k2, T_1_2);
  for (int i = 0; i < 10; ++i) {
    const Vec3 p2(0.3 * i - 1.0, 0.1 * i - 0.5, 3.0 + 0.2 * i);
    const Vec3 p1 = T_1_2 * p2;
    EXPECT_LT(SquaredEpipolarDistance2(F12, k1.Project(p1), k2.Project(p2)), 1e-16);
  }
}

}  // namespace
}  // namespace fwslam
