// Issue #18, "a scale that collapses while tracking says OK".
// - A low flight with the horizon entering the frame at each wing beat, over
//   clusters of tall buildings, keeps its scale within 5 % over 10 s: the
//   ratio of estimated to true distance between frames 1 s apart, after one
//   Sim(3) alignment of the whole trajectory.
// - The self-check (ScaleMonitor) finds the collapse of a map initialized on a
//   wrong motion and the young map is dropped: the trajectory kept is the
//   re-initialized map's, whose scale holds.
// - It stays silent on the healthy jittered straight flight.
// Deterministic runs (bit-identical: the verdicts cannot flake).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <functional>

#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

constexpr double kMaxScaleError = 0.05;  // Issue #18: within 5 %.
constexpr double kScaleSpan_s = 10.0;    // ... over 10 s.

struct ScaleRun {
  RunOutcome run;
  std::vector<ScaleSample> ratios;
  std::vector<ScaleCollapse> collapses;
  double ate = 0.0;
};

ScaleRun RunDeterministic(const std::string& name, const std::function<void(SystemSettings*)>& adjust = nullptr) {
  const std::string dir = SequenceDir(name);
  SystemSettings settings = SequenceSettings(dir, true, true);
  if (adjust) adjust(&settings);
  ScaleRun out;
  out.run = RunSequence(dir, settings, -1, VocabularyPath());
  out.collapses = out.run.scale_collapses;
  const std::map<double, Vec3> truth = ReadGroundTruth(dir + "/groundtruth.txt");
  out.ratios = ScaleRatios(out.run.trajectory, truth);
  out.ate = AbsoluteTrajectoryError(out.run.trajectory, truth);
  double lo = 1e9, hi = 0;
  for (const ScaleSample& s : out.ratios) lo = std::min(lo, s.ratio), hi = std::max(hi, s.ratio);
  std::printf("%s: %zu of %d frames in the trajectory, %zu maps, %d initializations, ATE %.3f m, scale ratio "
              "(1 s apart) %.3f-%.3f over %.1f s, %zu scale collapses\n",
              name.c_str(), out.run.trajectory.size(), out.run.frames, out.run.maps, out.run.initializations,
              out.ate, lo, hi, out.ratios.empty() ? 0.0 : out.ratios.back().timestamp - out.ratios.front().timestamp,
              out.collapses.size());
  return out;
}

void ExpectScaleHolds(const ScaleRun& r) {
  ASSERT_FALSE(r.ratios.empty());
  EXPECT_GE(r.ratios.back().timestamp - r.ratios.front().timestamp, kScaleSpan_s - 1.0 - 0.05)
      << "frames 1 s apart over 10 s of trajectory";
  for (const ScaleSample& s : r.ratios) {
    EXPECT_NEAR(s.ratio, 1.0, kMaxScaleError) << "at " << s.timestamp << " s";
  }
}

TEST(SlamScale, LowFlightWithHorizonAndTallBuildingsKeepsItsScale) {
  const ScaleRun r = RunDeterministic("low_horizon_towns");
  EXPECT_EQ(r.run.maps, 1u);
  ExpectScaleHolds(r);
  EXPECT_TRUE(r.collapses.empty());
}

// The dark flight with lagging auto-exposure and a 129 px enhancer block
// (test_dark_illumination.cc's disabled case) initializes at frame 3 on a
// wrong motion: the camera taken to fly into the ground at 65 deg. Tracking
// stays OK and, before the self-check, the scale shrank to 1/7 of its start
// (ratio 1.9 -> 0.27, ATE 17.5 m over 110 m).
TEST(SlamScale, CollapsingMapIsReportedAndDropped) {
  const ScaleRun r = RunDeterministic("straight_dark_auto_exposure",
                                      [](SystemSettings* s) { s->preprocess.enhancer.block_size_px = 129; });
  ASSERT_FALSE(r.collapses.empty());
  EXPECT_TRUE(r.collapses.front().map_dropped);
  EXPECT_LT(r.collapses.front().check.speed_ratio, 0.8);
  EXPECT_LT(r.collapses.front().check.depth_ratio, 0.8);
  EXPECT_GE(r.run.initializations, 2);
  // What is kept is the map initialized again, at the right scale.
  ASSERT_GT(r.run.trajectory.size(), 90u);
  for (const ScaleSample& s : r.ratios) EXPECT_NEAR(s.ratio, 1.0, kMaxScaleError) << "at " << s.timestamp << " s";
  EXPECT_LT(r.ate, 0.2);
}

TEST(SlamScale, HealthyJitteredFlightRaisesNoWarning) {
  const ScaleRun r = RunDeterministic("straight_flap8");
  EXPECT_TRUE(r.collapses.empty());
  ExpectScaleHolds(r);
}

}  // namespace
}  // namespace fwslam::test
