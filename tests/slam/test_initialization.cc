// Early monocular initialization on a jittered flight at the resolution of
// the ORB-SLAM3 comparison (issue 3's bar: >= 99 % of the frames tracked in
// one map, i.e. a start within a handful of frames). The first 1.2 s of the
// jittered 1280x720 circle: ground seen from 25 m at 26 m/s with flapping
// pitch of 3 deg, so the first pairs have 0.4-2 deg of parallax over
// near-planar ground, where the eight-point F alone fits few of its inliers
// (without the five-point fallback: initialized at frame 16, 61 % tracked).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

constexpr int kMaxInitializationFrame = 6;  ///< Frame by which the map must exist.
constexpr int kBarFeatures = 2000;          ///< ORB-SLAM3 comparison: 2000 features at 1280x720.
/// Issue 18's bar for a turning flight in a look that is not fw_synth's own.
constexpr int kMaxInitializationFrameOtherLook = 15;
constexpr double kMinYawRateDegPerS = 6.0;  ///< A turning flight: at least this heading rate.

/// Heading rate of the flight's ground track (deg/s), from the first and last
/// frames' direction of travel (flapping does not move the centre sideways).
double MeanYawRateDegPerS(const std::map<double, Vec3>& truth) {
  constexpr size_t kSpan = 4;  // Frames over which a direction of travel is taken.
  std::vector<std::pair<double, Vec3>> samples(truth.begin(), truth.end());
  if (samples.size() < 2 * kSpan + 1) return 0.0;
  const Vec3 start = samples[kSpan].second - samples[0].second;
  const Vec3 end = samples.back().second - samples[samples.size() - 1 - kSpan].second;
  const double turn = std::abs(std::atan2(start.x() * end.y() - start.y() * end.x(),
                                          start.x() * end.x() + start.y() * end.y()));
  return turn * kRadToDeg / (samples.back().first - samples.front().first);
}

/// Runs a 720p sequence deterministically with the bar's features and checks
/// the start: initialized by `max_frame`, once, every frame from then on
/// tracked, ATE within 1 % of the path.
void ExpectEarlyStart(const std::string& name, int max_frame) {
  const std::string dir = SequenceDir(name);
  SystemSettings settings = SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/true);
  settings.orb.num_features = kBarFeatures;
  const RunOutcome run = RunSequence(dir, settings, /*max_frames=*/-1, VocabularyPath());
  const double path_length = PathLength(dir + "/meta.json");
  const std::map<double, Vec3> truth = ReadGroundTruth(dir + "/groundtruth.txt");
  const double ate = AbsoluteTrajectoryError(run.trajectory, truth);
  const double tracked = static_cast<double>(run.trajectory.size()) / run.frames;
  std::printf("%s (deterministic): initialized at frame %d, tracked %.1f %% of %d, ATE %.3f m = %.2f %% "
              "of %.1f m, %d initializations, %zu maps, %zu keyframes, yaw rate %.1f deg/s\n",
              name.c_str(), run.first_tracked_index, 100 * tracked, run.frames, ate, 100 * ate / path_length,
              path_length, run.initializations, run.maps, run.keyframes, MeanYawRateDegPerS(truth));
  ASSERT_GE(run.first_tracked_index, 0) << "never initialized";
  EXPECT_LE(run.first_tracked_index, max_frame);
  EXPECT_EQ(run.initializations, 1);
  // Every frame from the initialization on is tracked (on the 534-frame bar
  // flight a start by frame 6 and no loss after it is >= 98.9 %).
  EXPECT_GE(static_cast<int>(run.trajectory.size()), run.frames - run.first_tracked_index);
  EXPECT_LE(ate, 0.01 * path_length);
}

TEST(SlamInitialization, JitteredCircleAt720pStartsWithinTheFirstFrames) {
  ExpectEarlyStart("circle_jitter_720", kMaxInitializationFrame);
}

// The same turning start in two looks that are not fw_synth's defaults
// (tests/sequences/CMakeLists.txt: procedural textures, other lenses, pitch,
// altitude, flapping amplitude, objects): issue 18's other renderer started
// only at frame 44 on its circle, so the start must not depend on one look.
TEST(SlamInitialization, TurningFlightsInOtherLooksStartWithinHalfASecond) {
  for (const std::string name : {"circle_jitter_720_narrow", "circle_jitter_720_wide"}) {
    SCOPED_TRACE(name);
    ASSERT_GE(MeanYawRateDegPerS(ReadGroundTruth(SequenceDir(name) + "/groundtruth.txt")), kMinYawRateDegPerS)
        << "not a turning flight";
    ExpectEarlyStart(name, kMaxInitializationFrameOtherLook);
  }
}

}  // namespace
}  // namespace fwslam::test
