// Timing of the searches at ORB-SLAM scale (about 2000 keypoints per view).
// A benchmark, not a test: disabled by default; run with
//   bin/test_matching --gtest_also_run_disabled_tests --gtest_filter='*Timing*'

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "fwslam/core/timer.h"
#include "fwslam/map/atlas.h"
#include "fwslam/matching/orb_matcher.h"
#include "synthetic_scene.h"

namespace fwslam {
namespace {

TEST(MatcherTiming, DISABLED_SearchesAt2000Keypoints) {
  std::mt19937 rng(5);
  test::SceneOptions options;
  options.num_points = 1300;
  options.distractor_fraction = 1.0;
  const auto scene = test::MakeScene(rng, options);
  Atlas atlas;
  const auto map = atlas.ActiveMap();
  const SE3 T1 = test::CameraPose(Vec3(0, 0, 0));
  const SE3 T2 = test::CameraPose(Vec3(0.3, 0.05, 0), Vec3(0, 0.02, 0));
  const SE3 T3 = test::CameraPose(Vec3(0.6, 0.1, 0.1), Vec3(0, 0.03, 0));
  const auto v1 = test::RenderView(scene, T1, rng, options);
  const auto v2 = test::RenderView(scene, T2, rng, options);
  const auto v3 = test::RenderView(scene, T3, rng, options);
  const auto kf1 = map->CreateKeyFrame(test::ViewFrame(1, v1, T1));
  const auto kf2 = map->CreateKeyFrame(test::ViewFrame(2, v2, T2));
  const ORBmatcher matcher;
  constexpr int kRepeats = 5;

  Timer timer;
  std::vector<std::pair<size_t, size_t>> pairs;
  for (int r = 0; r < kRepeats; ++r) pairs = matcher.SearchForTriangulation(*kf1, *kf2, ORBmatcher::ComputeF12(*kf1, *kf2));
  const double triangulation_ms = timer.ElapsedMs() / kRepeats;

  std::vector<std::shared_ptr<MapPoint>> points;
  for (size_t s = 0; s < scene.size(); ++s) {
    if (v1.keypoint_of_point[s] < 0 || v2.keypoint_of_point[s] < 0) continue;
    auto point = map->CreateMapPoint(scene[s].position, kf1);
    map->AddObservation(kf1, static_cast<size_t>(v1.keypoint_of_point[s]), point);
    map->AddObservation(kf2, static_cast<size_t>(v2.keypoint_of_point[s]), point);
    point->ComputeDistinctiveDescriptor();
    point->UpdateNormalAndDepth();
    points.push_back(point);
  }
  double local_ms = 0, motion_ms = 0;
  int local_matched = 0, motion_matched = 0;
  for (int r = 0; r < kRepeats; ++r) {
    Frame frame = test::ViewFrame(3, v3, T3);
    timer.Restart();
    local_matched = matcher.SearchByProjection(frame, points, 1.0).matched;
    local_ms += timer.ElapsedMs() / kRepeats;
    Frame next = test::ViewFrame(4, v3, T3);
    timer.Restart();
    motion_matched = matcher.SearchByProjection(next, frame, 15.0);
    motion_ms += timer.ElapsedMs() / kRepeats;
  }
  const auto kf3 = map->CreateKeyFrame(test::ViewFrame(3, v3, T3));
  timer.Restart();
  const int fused = matcher.Fuse(*map, kf3, points, 3.0);
  const double fuse_ms = timer.ElapsedMs();

  std::printf("[ timing   ] keypoints per view: %zu, %zu, %zu; map points: %zu\n", v1.keypoints.size(),
              v2.keypoints.size(), v3.keypoints.size(), points.size());
  std::printf("[ timing   ] SearchForTriangulation %.2f ms (%zu pairs)\n", triangulation_ms, pairs.size());
  std::printf("[ timing   ] SearchByProjection local map %.2f ms (%d matched)\n", local_ms, local_matched);
  std::printf("[ timing   ] SearchByProjection motion model %.2f ms (%d matched)\n", motion_ms, motion_matched);
  std::printf("[ timing   ] Fuse %.2f ms (%d fused)\n", fuse_ms, fused);
  EXPECT_GT(pairs.size(), 500u);
}

}  // namespace
}  // namespace fwslam
