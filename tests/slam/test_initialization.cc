// Early monocular initialization on a jittered flight at the resolution of
// the ORB-SLAM3 comparison (issue 3's bar: >= 99 % of the frames tracked in
// one map, i.e. a start within a handful of frames). The first 1.2 s of the
// jittered 1280x720 circle: ground seen from 25 m at 26 m/s with flapping
// pitch of 3 deg, so the first pairs have 0.4-2 deg of parallax over
// near-planar ground, where the eight-point F alone fits few of its inliers
// (without the five-point fallback: initialized at frame 16, 61 % tracked).

#include <gtest/gtest.h>

#include <cstdio>

#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

constexpr int kMaxInitializationFrame = 6;  ///< Frame by which the map must exist.
constexpr int kBarFeatures = 2000;          ///< ORB-SLAM3 comparison: 2000 features at 1280x720.

TEST(SlamInitialization, JitteredCircleAt720pStartsWithinTheFirstFrames) {
  const std::string dir = SequenceDir("circle_jitter_720");
  SystemSettings settings = SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/true);
  settings.orb.num_features = kBarFeatures;
  const RunOutcome run = RunSequence(dir, settings, /*max_frames=*/-1, VocabularyPath());
  const double path_length = PathLength(dir + "/meta.json");
  const double ate = AbsoluteTrajectoryError(run.trajectory, ReadGroundTruth(dir + "/groundtruth.txt"));
  const double tracked = static_cast<double>(run.trajectory.size()) / run.frames;
  std::printf("circle_jitter_720 (deterministic): initialized at frame %d, tracked %.1f %% of %d, ATE %.3f m = %.2f %% "
              "of %.1f m, %d initializations, %zu maps, %zu keyframes\n",
              run.first_tracked_index, 100 * tracked, run.frames, ate, 100 * ate / path_length, path_length,
              run.initializations, run.maps, run.keyframes);
  ASSERT_GE(run.first_tracked_index, 0) << "never initialized";
  EXPECT_LE(run.first_tracked_index, kMaxInitializationFrame);
  EXPECT_EQ(run.initializations, 1);
  // Every frame from the initialization on is tracked (on the 534-frame bar
  // flight a start by frame 6 and no loss after it is >= 98.9 %).
  EXPECT_GE(static_cast<int>(run.trajectory.size()), run.frames - run.first_tracked_index);
  EXPECT_LE(ate, 0.01 * path_length);
}

}  // namespace
}  // namespace fwslam::test
