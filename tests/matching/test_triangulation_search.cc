// SearchForTriangulation's bucketed epipolar search against a brute-force
// reference that compares every free keypoint pair, on synthetic scenes at
// ORB-SLAM scale (~2000 keypoints per view) and under several motions: the
// epipole inside the image (forward motion), far outside (sideways), and
// lines steeper than 45 degrees (vertical motion), which walk the buckets by rows.

#include <gtest/gtest.h>

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "fwslam/core/error.h"
#include "fwslam/features/descriptor.h"
#include "fwslam/geometry/two_view_geometry.h"
#include "fwslam/map/atlas.h"
#include "fwslam/matching/orb_matcher.h"
#include "synthetic_scene.h"

namespace fwslam {
namespace {

double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/// The search as a plain double loop over free keypoints, without the
/// orientation check (the matcher under test runs with it off too).
std::vector<std::pair<size_t, size_t>> BruteForceSearch(const KeyFrame& kf1, const KeyFrame& kf2, const Mat3& F12,
                                                        const ORBmatcherOptions& options) {
  const FeatureSet& f1 = kf1.Features();
  const FeatureSet& f2 = kf2.Features();
  const Vec3 c1_in_2 = kf2.T_c_w() * kf1.CameraCenter();
  const bool has_epipole = c1_in_2.z() > 0;
  const Vec2 epipole = has_epipole ? f2.Intrinsics().Project(c1_in_2) : Vec2::Zero();
  auto is_free = [](const KeyFrame& kf, size_t i) {
    const std::shared_ptr<MapPoint> point = kf.GetMapPoint(i);
    return !point || point->IsBad();
  };
  constexpr int kNone = -1, kFar = std::numeric_limits<int>::max();
  std::vector<int> best_for_2(f2.NumFeatures(), kNone), best_distance_2(f2.NumFeatures(), kFar);
  for (size_t i1 = 0; i1 < f1.NumFeatures(); ++i1) {
    if (!is_free(kf1, i1)) continue;
    const cv::Point2f& p1 = f1.UndistortedKeypoint(i1).pt;
    const Vec3 line = F12.transpose() * Vec3(p1.x, p1.y, 1.0);
    const double norm2 = line.head<2>().squaredNorm();
    // The candidates' part of the line: in front of both cameras.
    const int axis = std::abs(line.y()) >= std::abs(line.x()) ? 0 : 1;
    const EpipolarSegment segment = EpipolarSegmentOfRay(f1.Intrinsics().Unproject(Vec2(p1.x, p1.y)),
                                                         kf2.T_c_w() * kf1.T_w_c(), f2.Intrinsics(), axis);
    if (segment.empty) continue;
    int best = kFar, second = kFar;
    size_t best_i2 = 0;
    for (size_t i2 = 0; i2 < f2.NumFeatures(); ++i2) {
      if (!is_free(kf2, i2)) continue;
      const cv::KeyPoint& kp2 = f2.UndistortedKeypoint(i2);
      const auto level = static_cast<size_t>(kp2.octave);
      const double residual = line.x() * kp2.pt.x + line.y() * kp2.pt.y + line.z();
      if (residual * residual > options.epipolar_chi2 * f2.Pyramid().level_sigma2[level] * norm2) continue;
      const double pad = std::sqrt(options.epipolar_chi2 * f2.Pyramid().level_sigma2[level]);
      const double u = axis == 0 ? kp2.pt.x : kp2.pt.y;
      if (u < segment.lo - pad || u > segment.hi + pad) continue;
      const double min_distance = options.epipole_min_distance_px * f2.Pyramid().scale_factors[level];
      if (has_epipole && (Vec2(kp2.pt.x, kp2.pt.y) - epipole).squaredNorm() < min_distance * min_distance) continue;
      const int distance = DescriptorDistance(f1.Descriptor(i1), f2.Descriptor(i2));
      if (distance < best) {
        second = best;
        best = distance;
        best_i2 = i2;
      } else if (distance < second) {
        second = distance;
      }
    }
    if (best > options.low_threshold || (second != kFar && best > options.pair_nn_ratio * second)) continue;
    if (best < best_distance_2[best_i2]) {
      best_distance_2[best_i2] = best;
      best_for_2[best_i2] = static_cast<int>(i1);
    }
  }
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t i2 = 0; i2 < best_for_2.size(); ++i2) {
    if (best_for_2[i2] != kNone) pairs.emplace_back(static_cast<size_t>(best_for_2[i2]), i2);
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

struct Motion {
  const char* name;
  Vec3 center;
  Vec3 rotation;
};

class BucketedTriangulationSearch : public ::testing::TestWithParam<Motion> {};

TEST_P(BucketedTriangulationSearch, FindsTheBruteForcePairsFaster) {
  const Motion motion = GetParam();
  std::mt19937 rng(2024);
  test::SceneOptions scene_options;
  scene_options.num_points = 1000;  // With as many distractors: ~2000 keypoints per view.
  const auto scene = test::MakeScene(rng, scene_options);
  Atlas atlas;
  const auto map = atlas.ActiveMap();
  const SE3 T1 = test::CameraPose(Vec3(0, 0, 0));
  const SE3 T2 = test::CameraPose(motion.center, motion.rotation);
  const auto v1 = test::RenderView(scene, T1, rng, scene_options);
  const auto v2 = test::RenderView(scene, T2, rng, scene_options);
  const auto kf1 = map->CreateKeyFrame(test::ViewFrame(1, v1, T1));
  const auto kf2 = map->CreateKeyFrame(test::ViewFrame(2, v2, T2));
  ASSERT_GT(kf1->NumFeatures(), 1500u);
  ASSERT_GT(kf2->NumFeatures(), 1500u);
  // Keypoints that already hold a point take no part, in either view.
  for (size_t s = 0; s < scene.size(); s += 7) {
    if (v1.keypoint_of_point[s] < 0 || v2.keypoint_of_point[s] < 0) continue;
    auto point = map->CreateMapPoint(scene[s].position, kf1);
    map->AddObservation(kf1, static_cast<size_t>(v1.keypoint_of_point[s]), point);
    map->AddObservation(kf2, static_cast<size_t>(v2.keypoint_of_point[s]), point);
  }

  ORBmatcherOptions options;
  options.check_orientation = false;  // The reference has no rotation histogram.
  const ORBmatcher matcher(options);
  const Mat3 F12 = ORBmatcher::ComputeF12(*kf1, *kf2);
  constexpr int kRepeats = 3;
  std::vector<std::pair<size_t, size_t>> fast, reference;
  double start = ThreadCpuMs();
  for (int r = 0; r < kRepeats; ++r) fast = matcher.SearchForTriangulation(*kf1, *kf2, F12);
  const double fast_ms = (ThreadCpuMs() - start) / kRepeats;
  start = ThreadCpuMs();
  for (int r = 0; r < kRepeats; ++r) reference = BruteForceSearch(*kf1, *kf2, F12, options);
  const double brute_ms = (ThreadCpuMs() - start) / kRepeats;

  size_t common = 0;
  for (const auto& pair : fast) common += std::binary_search(reference.begin(), reference.end(), pair) ? 1 : 0;
  std::printf("[ timing   ] %s: %zu x %zu keypoints, %zu pairs (%zu brute force, %zu common); bucketed %.2f ms, "
              "brute force %.2f ms CPU\n",
              motion.name, kf1->NumFeatures(), kf2->NumFeatures(), fast.size(), reference.size(), common, fast_ms,
              brute_ms);
  ASSERT_GT(reference.size(), 300u);
  // Same candidates, same tie-breaking: the same pairs, not just 95 % of them.
  EXPECT_EQ(fast, reference);
  // CPU time of this thread: insensitive to other load; the ratio is ~10-40.
  EXPECT_LT(fast_ms * 4, brute_ms);

  // With the orientation check on, the result is the same pairs minus those
  // the rotation histogram rejects.
  const auto checked = ORBmatcher().SearchForTriangulation(*kf1, *kf2, F12);
  EXPECT_GE(checked.size(), fast.size() * 9 / 10);
  for (const auto& pair : checked) EXPECT_TRUE(std::binary_search(fast.begin(), fast.end(), pair));
}

INSTANTIATE_TEST_SUITE_P(
    Motions, BucketedTriangulationSearch,
    ::testing::Values(Motion{"sideways", Vec3(0.5, 0.05, 0.1), Vec3(0.01, -0.04, 0.02)},
                      Motion{"forward", Vec3(0.05, 0.03, 0.6), Vec3(0.02, 0.01, -0.01)},
                      Motion{"vertical", Vec3(0.04, 0.45, 0.05), Vec3(-0.03, 0.01, 0.05)}),
    [](const ::testing::TestParamInfo<Motion>& info) { return std::string(info.param.name); });

TEST(BucketedTriangulationSearch, RejectsANonPositiveBucketSide) {
  ORBmatcherOptions options;
  options.triangulation_keypoints_per_cell = 0;
  try {
    ORBmatcher matcher(options);
    FAIL() << "expected Error";
  } catch (const Error& error) {
    EXPECT_STREQ(error.what(), "ORBmatcher.triangulationKeypointsPerCell must be > 0");
  }
}

}  // namespace
}  // namespace fwslam
