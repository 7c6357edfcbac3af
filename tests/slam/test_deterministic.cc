// Deterministic mode: local mapping synchronous after each keyframe, seeded
// RANSAC, single-threaded Ceres -> two runs give bit-identical trajectories,
// with the front-end and ORB extraction in the tracking thread or each in a
// thread of its own (System.pipelinePreprocessing / pipelineExtraction: the
// same frames and features, later).

#include <gtest/gtest.h>

#include <cstring>

#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

TEST(SlamDeterministic, TwoRunsAreBitIdentical) {
  const std::string dir = SequenceDir("straight_clean");
  SystemSettings settings = SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/true);
  settings.system.pipeline_preprocessing = false;
  settings.system.pipeline_extraction = false;
  constexpr int kFrames = 150;  // Half the sequence keeps the test short; several keyframes and BAs.
  const RunOutcome first = RunSequence(dir, settings, kFrames);
  ASSERT_GT(first.trajectory.size(), 100u);
  ASSERT_GT(first.keyframes, 5u);
  SystemSettings pipelined = settings;
  pipelined.system.pipeline_preprocessing = true;
  pipelined.system.pipeline_extraction = true;
  for (const bool with_pipeline : {false, true}) {
    const RunOutcome second = RunSequence(dir, with_pipeline ? pipelined : settings, kFrames);
    ASSERT_EQ(first.trajectory.size(), second.trajectory.size()) << "pipelined " << with_pipeline;
    for (size_t i = 0; i < first.trajectory.size(); ++i) {
      const StampedPose& a = first.trajectory[i];
      const StampedPose& b = second.trajectory[i];
      ASSERT_EQ(a.timestamp, b.timestamp) << "pose " << i << ", pipelined " << with_pipeline;
      ASSERT_EQ(0, std::memcmp(a.T_w_c.matrix().data(), b.T_w_c.matrix().data(), sizeof(double) * 16))
          << "pose " << i << " differs, pipelined " << with_pipeline;
    }
    EXPECT_EQ(first.keyframes, second.keyframes) << "pipelined " << with_pipeline;
  }
}

}  // namespace
}  // namespace fwslam::test
