// End to end on the clean straight flight (no jitter), threaded mode as
// ORB-SLAM3 runs: early initialization, nearly every frame tracked, ATE after
// Sim(3) alignment within 0.3 % of the path length.

#include <gtest/gtest.h>

#include <cstdio>

#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

TEST(SlamStraightClean, InitializesEarlyTracksAndIsAccurate) {
  const std::string dir = SequenceDir("straight_clean");
  const RunOutcome run = RunSequence(dir, SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/false));
  const double path_length = PathLength(dir + "/meta.json");
  const double ate = AbsoluteTrajectoryError(run.trajectory, ReadGroundTruth(dir + "/groundtruth.txt"));
  const double tracked = static_cast<double>(run.trajectory.size()) / run.frames;
  const double rotation_deg =
      RelativeRotationErrorDeg(run.trajectory, ReadGroundTruthRotations(dir + "/groundtruth.txt"));
  std::printf(
      "straight_clean (front-end on, threaded): first tracked frame %d, tracked %.1f %% of %d, "
      "ATE %.4f m = %.3f %% of %.1f m, rotation error %.3f deg, %zu keyframes, %zu maps, tracking %.1f "
      "ms/frame, "
      "mapping %.1f ms/keyframe (medians)\n",
      run.first_tracked_index, 100 * tracked, run.frames, ate, 100 * ate / path_length, path_length,
      rotation_deg, run.keyframes, run.maps, run.median_track_ms, run.median_mapping_ms);
  EXPECT_GE(run.first_tracked_index, 0);
  EXPECT_LE(run.first_tracked_index, 30);
  EXPECT_GE(tracked, 0.98);
  EXPECT_LE(ate, 0.003 * path_length);
  EXPECT_LE(rotation_deg, 0.5);
  EXPECT_EQ(run.initializations, 1);
}

TEST(SlamStraightClean, ALiveCameraFallingBehindGetsFewerKeyframesAndStillTracks) {
  // Frames stamped ten times closer than rendered: a 300 FPS camera, which
  // the system cannot keep up with, so a live camera's frames fall behind.
  constexpr double kFastCamera = 0.1;
  const std::string dir = SequenceDir("straight_clean");
  SystemSettings settings = SequenceSettings(dir, /*frontend=*/false, /*deterministic=*/false);
  const RunOutcome every = RunSequence(dir, settings, -1, "", kFastCamera);
  settings.system.live_camera = true;
  RunOutcome shed = RunSequence(dir, settings, -1, "", kFastCamera);
  for (StampedPose& pose : shed.trajectory) pose.timestamp /= kFastCamera;
  const double path_length = PathLength(dir + "/meta.json");
  const double ate = AbsoluteTrajectoryError(shed.trajectory, ReadGroundTruth(dir + "/groundtruth.txt"));
  const double tracked = static_cast<double>(shed.trajectory.size()) / shed.frames;
  std::printf("straight_clean at 10x its frame rate: %zu keyframes offline, %zu as a live camera falling behind "
              "(tracked %.1f %%, ATE %.4f m = %.3f %% of the path)\n",
              every.keyframes, shed.keyframes, 100 * tracked, ate, 100 * ate / path_length);
  EXPECT_LT(shed.keyframes, 0.85 * every.keyframes);
  EXPECT_GE(tracked, 0.98);
  EXPECT_LE(ate, 0.005 * path_length);
  EXPECT_EQ(shed.initializations, 1);
}

}  // namespace
}  // namespace fwslam::test
