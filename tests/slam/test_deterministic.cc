// Deterministic mode: local mapping synchronous after each keyframe, seeded
// RANSAC, single-threaded Ceres -> two runs give bit-identical trajectories.

#include <gtest/gtest.h>

#include <cstring>

#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

TEST(SlamDeterministic, TwoRunsAreBitIdentical) {
  const std::string dir = SequenceDir("straight_clean");
  const SystemSettings settings = SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/true);
  constexpr int kFrames = 150;  // Half the sequence keeps the test short; several keyframes and BAs.
  const RunOutcome first = RunSequence(dir, settings, kFrames);
  const RunOutcome second = RunSequence(dir, settings, kFrames);
  ASSERT_GT(first.trajectory.size(), 100u);
  ASSERT_GT(first.keyframes, 5u);
  ASSERT_EQ(first.trajectory.size(), second.trajectory.size());
  for (size_t i = 0; i < first.trajectory.size(); ++i) {
    const StampedPoseTUM& a = first.trajectory[i];
    const StampedPoseTUM& b = second.trajectory[i];
    ASSERT_EQ(a.timestamp, b.timestamp) << "pose " << i;
    ASSERT_EQ(0, std::memcmp(a.T_w_c.matrix().data(), b.T_w_c.matrix().data(), sizeof(double) * 16))
        << "pose " << i << " differs";
  }
  EXPECT_EQ(first.keyframes, second.keyframes);
}

}  // namespace
}  // namespace fwslam::test
