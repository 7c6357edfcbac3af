// Frames as cameras deliver them (issue #20), end to end:
//  - dropped frames: the jittered straight flight with 2 of every 10 frames
//    removed (30 gaps of three frame periods) still tracks within the bounds
//    of the whole flight (test_jitter: >= 95 % of the frames, ATE <= 0.2 % of
//    the path), the motion model predicting each gap by its real time step;
//  - a repeated and a backwards timestamp handed to System::TrackMonocular
//    directly (a live camera): the frame is refused, counted, and the frames
//    after it track as before.

#include <gtest/gtest.h>

#include <cstdio>

#include "../testing/sequence_edit.h"
#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

constexpr size_t kDropEvery = 10;  ///< Frames 10k+4 and 10k+5 are dropped: gaps of 3 periods.

TEST(SlamTimestamps, DroppedFramesStillTrackWithinTheWholeFlightsBounds) {
  const std::string source = SequenceDir("straight_flap8");
  const std::string dir = SequenceDir("straight_flap8_dropped");
  WriteEditedSequence(source, dir, KeptFrames(source, [](size_t i) {
                        return i % kDropEvery != 4 && i % kDropEvery != 5;
                      }));
  const RunOutcome run = RunSequence(dir, SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/true));
  const double path_length = PathLength(dir + "/meta.json");
  const double ate = AbsoluteTrajectoryError(run.trajectory, ReadGroundTruth(dir + "/groundtruth.txt"));
  const double tracked = static_cast<double>(run.trajectory.size()) / run.frames;
  std::printf("straight_flap8 without 2 of every %zu frames (deterministic): %d frames, first tracked %d, tracked "
              "%.1f %%, ATE %.4f m = %.3f %% of %.1f m, %d initializations\n",
              kDropEvery, run.frames, run.first_tracked_index, 100 * tracked, ate, 100 * ate / path_length,
              path_length, run.initializations);
  EXPECT_EQ(run.frames, 240);
  EXPECT_GE(tracked, 0.95);
  EXPECT_LE(ate, 0.002 * path_length);
  EXPECT_EQ(run.initializations, 1);
}

TEST(SlamTimestamps, ARepeatedOrBackwardsTimestampIsRefusedAndTrackingGoesOn) {
  const std::string dir = SequenceDir("straight_clean");
  const std::unique_ptr<ImageSequence> sequence = ImageSequence::Open(dir, 30.0);
  System system("", SequenceSettings(dir, /*frontend=*/false, /*deterministic=*/true));
  constexpr size_t kFrames = 60;
  int refused = 0;
  for (size_t i = 0; i < kFrames; ++i) {
    const ImageSequence::Frame frame = sequence->Read(i);
    ASSERT_TRUE(frame.ok()) << frame.error;
    system.TrackMonocular(frame.image, sequence->timestamp(i));
    if (i == 40) {
      // The same frame again under its own timestamp, then stamped before it.
      EXPECT_FALSE(system.TrackMonocular(frame.image, sequence->timestamp(i)).has_value());
      EXPECT_FALSE(system.TrackMonocular(frame.image, sequence->timestamp(i) - 0.5).has_value());
      EXPECT_FALSE(system.TrackMonocular(frame.image, std::nan("")).has_value());
      refused += 3;
    }
  }
  system.Shutdown();
  EXPECT_EQ(system.Summary().frames_out_of_order, static_cast<size_t>(refused));
  EXPECT_EQ(system.NumFramesPushed(), static_cast<int>(kFrames));
  const std::vector<TrackedFrame>& frames = system.GetTrackedFrames();
  ASSERT_EQ(frames.size(), kFrames);
  for (size_t i = 41; i < kFrames; ++i) EXPECT_TRUE(frames[i].T_c_w.has_value()) << "frame " << i;
}

}  // namespace
}  // namespace fwslam::test
