// Loop closing end to end (deterministic, with the vocabulary): a circle that
// returns to its start closes a loop and its ATE drops well below the run with
// LoopClosing.enable off; a straight flight accepts no loop; deterministic
// mode stays bit-identical with loop closing on; a threaded run (the loop
// thread correcting while Tracking and LocalMapping run; the ThreadSanitizer
// case) keeps one map and, loop or not, no wrong correction.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

SystemSettings LoopSettings(const std::string& dir, bool loop_closing) {
  SystemSettings settings = SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/true);
  settings.loop_closing.enable = loop_closing;
  return settings;
}

void Print(const char* label, const RunOutcome& run, double ate) {
  std::printf("%s: ATE %.3f m, %zu poses, %zu keyframes, %zu loops, loop closing %.2f ms per keyframe (median)\n",
              label, ate, run.trajectory.size(), run.keyframes, run.loops.size(), run.median_loop_ms);
  for (const LoopRecord& loop : run.loops) {
    std::printf("  loop: keyframe %llu -> %llu, scale %.4f, %d matches, correction %.1f ms\n",
                static_cast<unsigned long long>(loop.current.value()),
                static_cast<unsigned long long>(loop.loop.value()), loop.scale, loop.matches, loop.correction_ms);
  }
}

/// ATE bound of the circle with loop closing, metres (see the test for the run without).
constexpr double kCircleAteBound_m = 0.2;

TEST(SlamLoopClosing, CircleLoopIsClosedAndRemovesTheDrift) {
  const std::string dir = SequenceDir("circle_loop");
  const std::map<double, Vec3> truth = ReadGroundTruth(dir + "/groundtruth.txt");
  const RunOutcome with = RunSequence(dir, LoopSettings(dir, true), -1, VocabularyPath());
  const RunOutcome without = RunSequence(dir, LoopSettings(dir, false), -1, VocabularyPath());
  const double ate_with = AbsoluteTrajectoryError(with.trajectory, truth);
  const double ate_without = AbsoluteTrajectoryError(without.trajectory, truth);
  Print("loop closing on ", with, ate_with);
  Print("loop closing off", without, ate_without);
  EXPECT_TRUE(without.loops.empty());
  ASSERT_GE(with.loops.size(), 1u);
  EXPECT_EQ(with.maps, 1u);
  EXPECT_GT(with.trajectory.size(), 0.95 * with.frames);
  EXPECT_LT(ate_with, kCircleAteBound_m);
  EXPECT_LT(ate_with, 0.5 * ate_without);
}

// A threaded run of the test circle with the defaults (global BA after the
// loop, running while mapping and tracking go on): one map, nearly every
// frame tracked, and the drift removed if a loop was closed. Whether the last
// keyframes find the loop in time depends on the threads' timing; a wrong
// loop (11.9 m when the recent past was taken for a loop) must not happen
// either way.
TEST(SlamLoopClosing, ThreadedRunKeepsOneConsistentMap) {
  const std::string dir = SequenceDir("circle_loop");
  SystemSettings settings = SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/false);
  settings.loop_closing.enable = true;
  const RunOutcome run = RunSequence(dir, settings, -1, VocabularyPath());
  const double ate = AbsoluteTrajectoryError(run.trajectory, ReadGroundTruth(dir + "/groundtruth.txt"));
  Print("threaded", run, ate);
  constexpr double kOnePercentOfPath_m = 2.4;  // The 240 m circle.
  EXPECT_EQ(run.maps, 1u);
  EXPECT_GT(run.trajectory.size(), 0.95 * run.frames);
  EXPECT_LT(ate, run.loops.empty() ? kOnePercentOfPath_m : kCircleAteBound_m);
}

// The jittered twin of the test circle (flapping, motor vibration, motion
// blur; another seed), threaded with the defaults: the loop is required in
// every run. The return over the start is short (the last 2-3 keyframes see
// the first ones), so the neighbourhood verification must find it on the
// first sighting.
TEST(SlamLoopClosing, JitteredCircleClosesTheLoopInEveryThreadedRun) {
  const std::string dir = SequenceDir("circle_loop_jitter");
  const std::map<double, Vec3> truth = ReadGroundTruth(dir + "/groundtruth.txt");
  SystemSettings settings = SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/false);
  settings.loop_closing.enable = false;
  const RunOutcome without = RunSequence(dir, settings, -1, VocabularyPath());
  const double ate_without = AbsoluteTrajectoryError(without.trajectory, truth);
  Print("threaded, loop closing off", without, ate_without);
  settings.loop_closing.enable = true;
  constexpr int kRuns = 3;
  for (int run_index = 0; run_index < kRuns; ++run_index) {
    const RunOutcome run = RunSequence(dir, settings, -1, VocabularyPath());
    const double ate = AbsoluteTrajectoryError(run.trajectory, truth);
    Print("threaded, loop closing on", run, ate);
    EXPECT_EQ(run.maps, 1u) << "run " << run_index;
    EXPECT_GT(run.trajectory.size(), 0.95 * run.frames) << "run " << run_index;
    EXPECT_GE(run.loops.size(), 1u) << "run " << run_index << ": no loop closed";
    EXPECT_LT(ate, kCircleAteBound_m) << "run " << run_index;
    EXPECT_LT(ate, 0.5 * ate_without) << "run " << run_index;
  }
}

// A figure eight crosses its own start at half time and flies on over new
// ground: the loop is closed at the crossing, mid-flight, not only where a
// flight ends over its start (threaded, the defaults).
TEST(SlamLoopClosing, FigureEightClosesTheLoopAtItsCrossing) {
  const std::string dir = SequenceDir("figure8_jitter");
  const std::map<double, Vec3> truth = ReadGroundTruth(dir + "/groundtruth.txt");
  SystemSettings settings = SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/false);
  settings.loop_closing.enable = false;
  const RunOutcome without = RunSequence(dir, settings, -1, VocabularyPath());
  const double ate_without = AbsoluteTrajectoryError(without.trajectory, truth);
  Print("figure eight, loop closing off", without, ate_without);
  settings.loop_closing.enable = true;
  const RunOutcome run = RunSequence(dir, settings, -1, VocabularyPath());
  const double ate = AbsoluteTrajectoryError(run.trajectory, truth);
  Print("figure eight, loop closing on", run, ate);
  EXPECT_EQ(run.maps, 1u);
  EXPECT_GT(run.trajectory.size(), 0.95 * run.frames);
  ASSERT_GE(run.loops.size(), 1u);
  // The crossing is at half the flight: the first loop's keyframe was made
  // before the last quarter of the keyframes (ids grow with time).
  EXPECT_LT(run.loops.front().current.value(), run.loops.front().loop.value() + 0.75 * run.keyframes);
  EXPECT_LT(ate, 0.5 * ate_without);
}

TEST(SlamLoopClosing, DeterministicWithLoopsIsBitIdentical) {
  const std::string dir = SequenceDir("circle_loop");
  const RunOutcome first = RunSequence(dir, LoopSettings(dir, true), -1, VocabularyPath());
  const RunOutcome second = RunSequence(dir, LoopSettings(dir, true), -1, VocabularyPath());
  ASSERT_GE(first.loops.size(), 1u);
  ASSERT_EQ(first.loops.size(), second.loops.size());
  ASSERT_EQ(first.trajectory.size(), second.trajectory.size());
  for (size_t i = 0; i < first.trajectory.size(); ++i) {
    ASSERT_EQ(0, std::memcmp(first.trajectory[i].T_w_c.matrix().data(), second.trajectory[i].T_w_c.matrix().data(),
                             sizeof(double) * 16))
        << "pose " << i << " differs";
  }
}

TEST(SlamLoopClosing, NoLoopOnAStraightFlight) {
  const std::string dir = SequenceDir("straight_clean");
  const RunOutcome run = RunSequence(dir, LoopSettings(dir, true), -1, VocabularyPath());
  const double ate = AbsoluteTrajectoryError(run.trajectory, ReadGroundTruth(dir + "/groundtruth.txt"));
  Print("straight", run, ate);
  EXPECT_GT(run.keyframes, 10u);  // Enough keyframes for loop detection to have run.
  EXPECT_TRUE(run.loops.empty());
}

}  // namespace
}  // namespace fwslam::test
