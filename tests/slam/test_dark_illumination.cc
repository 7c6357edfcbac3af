// End to end on a jittered flight whose light alternates between bright and
// dark stretches (fw_synth --illumination dark-alternating; issue #18): the
// contrast enhancer exists for the dark frames and must help there, not hurt.
// Three threaded runs with the whole front-end on must each track >= 98 % of
// the frames in one map, and none may track fewer frames than the same
// front-end with the enhancer off (the stabilizer alone).

#include <gtest/gtest.h>

#include <cstdio>

#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

constexpr int kEnhancedRuns = 3;          // Threaded runs differ from run to run: each must pass.
constexpr double kMinTrackedFraction = 0.98;

struct DarkRun {
  RunOutcome run;
  double tracked = 0;
  double ate = 0;
};

DarkRun Run(const std::string& dir, bool enhancer, const std::map<double, Vec3>& truth) {
  SystemSettings settings = SequenceSettings(dir, true, false);
  settings.preprocess.enhancer_enable = enhancer;
  DarkRun out{RunSequence(dir, settings, -1, VocabularyPath())};
  out.tracked = static_cast<double>(out.run.trajectory.size()) / out.run.frames;
  out.ate = AbsoluteTrajectoryError(out.run.trajectory, truth);
  std::printf("  enhancer %s: tracked %.1f %% (%zu of %d frames), %zu maps, %d initializations, ATE %.3f m\n",
              enhancer ? "on " : "off", 100 * out.tracked, out.run.trajectory.size(), out.run.frames, out.run.maps,
              out.run.initializations, out.ate);
  return out;
}

TEST(SlamDarkIllumination, EnhancerTracksTheDarkStretchesInOneMap) {
  const std::string dir = SequenceDir("straight_dark_alternating");
  const std::map<double, Vec3> truth = ReadGroundTruth(dir + "/groundtruth.txt");
  std::printf("straight_dark_alternating (threaded, path %.1f m):\n", PathLength(dir + "/meta.json"));
  const DarkRun off = Run(dir, false, truth);
  for (int i = 0; i < kEnhancedRuns; ++i) {
    const DarkRun on = Run(dir, true, truth);
    EXPECT_GE(on.tracked, kMinTrackedFraction) << "run " << i;
    EXPECT_EQ(on.run.maps, 1u) << "run " << i;
    EXPECT_GE(on.run.trajectory.size(), off.run.trajectory.size()) << "run " << i;
  }
}

}  // namespace
}  // namespace fwslam::test
