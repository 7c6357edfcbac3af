// Relocalization end to end: a stretch of kGapFrames frames in the middle of
// a rendered flight is replaced by black images, longer than the motion model
// can coast, so tracking is lost; when the images return, relocalization (BoW
// candidates, EPnP RANSAC, motion-only BA, projection search) must put the
// camera back in the same map within kMaxRecoveryFrames, as the first frame
// tracked after the gap.
//  - Jittered flight (flapping ~8 Hz, vibration, blur; front-end on), threaded
//    and deterministic: the recovered poses (as output while tracking) must agree with the ground truth
//    under the Sim(3) that aligns the trajectory before the gap (same map,
//    same scale, no jump): the first kRecoveredFrames after the gap, or fewer
//    (at least kMinRecoveredFrames) where the stabilizer stops detecting the
//    flapping. The black frames blind its flapping estimator (3 s window) for
//    about a second some frames after they end; the flapping it then leaves
//    uncompensated degrades tracking with or without relocalization (as with
//    the front-end off), so the rest of the run is printed, not asserted.
//  - Clean flight (front-end on), deterministic: the whole trajectory, gap
//    included, within 1 % of the path under one Sim(3).

#include <gtest/gtest.h>

#include <cstdio>
#include <iterator>
#include <limits>

#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

constexpr int kFrames = 180;            ///< 6 s of the 10 s flights keeps the test short.
constexpr int kGapStart = 100;          ///< First black frame (tracking is well established by then).
constexpr int kGapFrames = 20;          ///< 0.67 s at 30 fps.
constexpr int kMaxRecoveryFrames = 10;  ///< Frames after the gap by which tracking must be back.
constexpr int kRecoveredFrames = 12;    ///< Frames after the gap whose poses are checked on the jittered flight ...
constexpr int kMinRecoveredFrames = 5;  ///< ... at least this many while the stabilizer detects the flapping.


struct GapRun {
  std::vector<TrackedFrame> frames;
  std::vector<StampedPose> trajectory;
  int relocalizations = 0;
  int initializations = 0;
  size_t maps = 0;
  size_t database_size = 0;
  size_t keyframes = 0;
  double reloc_median_ms = 0.0;
};

GapRun RunWithGap(const std::string& dir, const SystemSettings& settings, const std::string& vocabulary) {
  const std::unique_ptr<ImageSequence> sequence = ImageSequence::Open(dir, settings.fps);
  System system(vocabulary, settings);
  for (int i = 0; i < kFrames; ++i) {
    const ImageSequence::Frame frame = sequence->Read(static_cast<size_t>(i));
    if (!frame.ok()) throw Error(frame.error);
    const bool black = i >= kGapStart && i < kGapStart + kGapFrames;
    system.TrackMonocular(black ? cv::Mat::zeros(frame.image.size(), frame.image.type()) : frame.image,
                          sequence->timestamp(static_cast<size_t>(i)));
  }
  system.Shutdown();
  GapRun run;
  run.frames = system.GetTrackedFrames();
  run.trajectory = system.GetTrajectory();
  const SystemSummary summary = system.Summary();
  run.relocalizations = summary.relocalizations;
  run.initializations = summary.initializations;
  run.maps = system.GetAtlas().NumMaps();
  run.keyframes = system.GetAtlas().ActiveMap()->NumKeyFrames();
  if (system.GetKeyFrameDatabase()) run.database_size = system.GetKeyFrameDatabase()->Size();
  run.reloc_median_ms = summary.relocalization_successes.Median("total");
  return run;
}

/// Estimated and true camera centres of the poses with a ground-truth match.
void Pair(const std::vector<StampedPose>& poses, const std::map<double, Vec3>& truth, Eigen::Matrix3Xd* est,
          Eigen::Matrix3Xd* gt) {
  std::vector<std::pair<Vec3, Vec3>> pairs;
  for (const StampedPose& pose : poses) {
    const Vec3* c_gt = TruthAt(truth, pose.timestamp);
    if (c_gt) pairs.emplace_back(pose.T_w_c.translation(), *c_gt);
  }
  est->resize(3, static_cast<Eigen::Index>(pairs.size()));
  gt->resize(3, static_cast<Eigen::Index>(pairs.size()));
  for (size_t i = 0; i < pairs.size(); ++i) {
    est->col(static_cast<Eigen::Index>(i)) = pairs[i].first;
    gt->col(static_cast<Eigen::Index>(i)) = pairs[i].second;
  }
}

/// RMS camera-centre error of `poses` under the Sim(3) (4x4) `S`.
double RmsUnder(const std::vector<StampedPose>& poses, const std::map<double, Vec3>& truth,
                const Eigen::Matrix4d& S) {
  Eigen::Matrix3Xd est, gt;
  Pair(poses, truth, &est, &gt);
  if (est.cols() == 0) return std::numeric_limits<double>::infinity();
  const Eigen::Matrix3Xd aligned = (S.topLeftCorner<3, 3>() * est).colwise() + S.topRightCorner<3, 1>();
  return std::sqrt((aligned - gt).colwise().squaredNorm().mean());
}

/// Length of the true path up to `end_time`, metres.
double PathLengthUntil(const std::map<double, Vec3>& truth, double end_time) {
  double length = 0.0;
  for (auto it = std::next(truth.begin()); it != truth.end() && it->first <= end_time; ++it) {
    length += (it->second - std::prev(it)->second).norm();
  }
  return length;
}

void CheckRecovery(const GapRun& run, const std::string& dir, const char* mode, bool check_whole_trajectory) {
  const std::map<double, Vec3> truth = ReadGroundTruth(dir + "/groundtruth.txt");
  const int gap_end = kGapStart + kGapFrames;
  std::map<int, double> time_of;
  for (const TrackedFrame& frame : run.frames) time_of[frame.index] = frame.timestamp;
  ASSERT_EQ(time_of.size(), static_cast<size_t>(kFrames));
  const double path_length = PathLengthUntil(truth, time_of.rbegin()->second + kTruthMatchTolerance_s);

  int first_after = -1;
  int first_relocalized = -1;
  int lost_in_gap = 0;
  for (const TrackedFrame& frame : run.frames) {
    if (frame.index >= kGapStart && frame.index < gap_end && frame.state != TrackingState::kOk && !frame.T_c_w)
      ++lost_in_gap;
    if (frame.relocalized && first_relocalized < 0) first_relocalized = frame.index;
    if (frame.index >= gap_end && first_after < 0 && frame.state == TrackingState::kOk && frame.T_c_w)
      first_after = frame.index;
  }
  // The jittered flight's check window ends where the stabilizer loses the flapping.
  int recovered_end = gap_end + kRecoveredFrames;
  if (!check_whole_trajectory) {
    for (const TrackedFrame& frame : run.frames) {
      if (frame.index >= gap_end && frame.index < recovered_end && frame.flapping_hz <= 0) {
        recovered_end = frame.index;
        break;
      }
    }
  }
  // The poses as output while tracking (later local BA may still move the final trajectory's).
  std::vector<StampedPose> before, recovered;
  for (const TrackedFrame& frame : run.frames) {
    if (!frame.T_c_w) continue;
    const StampedPose pose{frame.timestamp, frame.T_c_w->inverse()};
    if (frame.index < kGapStart) before.push_back(pose);
    if (frame.index >= gap_end && frame.index < recovered_end) recovered.push_back(pose);
  }
  std::vector<StampedPose> after;
  for (const StampedPose& pose : run.trajectory) {
    if (pose.timestamp >= time_of[gap_end]) after.push_back(pose);
  }
  Eigen::Matrix3Xd est, gt;
  Pair(before, truth, &est, &gt);
  ASSERT_GE(est.cols(), 3);
  const Eigen::Matrix4d S_before = Eigen::umeyama(est, gt, true);
  const double ate_before = RmsUnder(before, truth, S_before);
  const double ate_recovered = RmsUnder(recovered, truth, S_before);
  const double ate_all = AbsoluteTrajectoryError(run.trajectory, truth);
  const int frames_after = kFrames - gap_end;
  std::printf(
      "%s: lost %d/%d gap frames, first relocalized frame %d, first tracked after the gap %d (gap ends %d), "
      "%d relocalizations, %d initializations, %zu maps, %zu keyframes (%zu in database); "
      "path %.1f m, ATE of the output poses under the pre-gap Sim(3): before %.4f m, frames %d-%d after %.4f m; "
      "ATE of the whole run %.4f m (%.2f %% of path), after the gap %zu/%d frames tracked; "
      "relocalization %.2f ms (median)\n",
      mode, lost_in_gap, kGapFrames, first_relocalized, first_after, gap_end, run.relocalizations,
      run.initializations, run.maps, run.keyframes, run.database_size, path_length, ate_before,
      gap_end, recovered_end - 1, ate_recovered, ate_all, 100 * ate_all / path_length, after.size(), frames_after,
      run.reloc_median_ms);

  EXPECT_EQ(lost_in_gap, kGapFrames) << "black frames cannot be tracked";
  EXPECT_GE(run.relocalizations, 1);
  ASSERT_GE(first_after, gap_end);
  EXPECT_LT(first_after - gap_end, kMaxRecoveryFrames);
  EXPECT_EQ(first_relocalized, first_after) << "the recovery must be a relocalization";
  EXPECT_EQ(run.maps, 1u);
  EXPECT_EQ(run.initializations, 1);
  // Every frame from the recovery on is tracked, in the same map and scale.
  EXPECT_GE(recovered_end - gap_end, kMinRecoveredFrames);
  EXPECT_GE(static_cast<int>(recovered.size()), recovered_end - first_after);
  EXPECT_LE(ate_recovered, 0.003 * path_length);
  // LocalMapping filled the database with the map's keyframes (culled ones erased).
  EXPECT_EQ(run.database_size, run.keyframes);
  if (check_whole_trajectory) {
    EXPECT_GE(static_cast<int>(after.size()), frames_after - kMaxRecoveryFrames);
    EXPECT_LE(ate_all, 0.01 * path_length);
  }
}

TEST(SlamRelocalization, JitteredFlightThreaded) {
  const std::string dir = SequenceDir("straight_flap8");
  CheckRecovery(RunWithGap(dir, SequenceSettings(dir, true, false), VocabularyPath()), dir, "flap8 threaded",
                false);
}

TEST(SlamRelocalization, JitteredFlightDeterministic) {
  const std::string dir = SequenceDir("straight_flap8");
  CheckRecovery(RunWithGap(dir, SequenceSettings(dir, true, true), VocabularyPath()), dir,
                "flap8 deterministic", false);
}

TEST(SlamRelocalization, CleanFlightWholeTrajectory) {
  const std::string dir = SequenceDir("straight_clean");
  CheckRecovery(RunWithGap(dir, SequenceSettings(dir, true, true), VocabularyPath()), dir,
                "clean deterministic", true);
}

TEST(SlamRelocalization, RejectsBadRelocalizationOptions) {
  TrackingOptions options;
  options.reloc_min_optimized_inliers = options.reloc_min_inliers + 1;
  try {
    options.Check();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "Tracking.relocMinOptimizedInliers must be in (0, Tracking.relocMinInliers]");
  }
}

}  // namespace
}  // namespace fwslam::test
