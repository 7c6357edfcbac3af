// End to end on the jittered straight flight (flapping ~8 Hz, motor
// vibration, motion blur): with the front-end (stabilizer + enhancer) the
// system keeps >= 95 % of the frames with ATE <= 0.2 % of the path (it
// reaches 0.05 %: the bound catches regressions, issue #18); the same run
// without the front-end must track fewer frames or be less accurate (the
// paper's Table IV ablation, asserted). The poses must be the REAL camera's: their
// orientation follows the flapping (relative rotation error well below the
// flapping amplitude).

#include <gtest/gtest.h>

#include <cstdio>

#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

TEST(SlamJitter, FrontEndKeepsTrackingAccurately) {
  const std::string dir = SequenceDir("straight_flap8");
  const double path_length = PathLength(dir + "/meta.json");
  const std::map<double, Vec3> truth = ReadGroundTruth(dir + "/groundtruth.txt");
  const std::map<double, Quat> truth_rotations = ReadGroundTruthRotations(dir + "/groundtruth.txt");
  struct Row {
    const char* name;
    RunOutcome run;
    double tracked;
    double ate;
    double rotation_deg;
  };
  std::vector<Row> rows;
  for (const bool frontend : {true, false}) {
    Row row{frontend ? "front-end on " : "front-end off",
            RunSequence(dir, SequenceSettings(dir, frontend, true)), 0, 0, 0};
    row.tracked = static_cast<double>(row.run.trajectory.size()) / row.run.frames;
    row.ate = AbsoluteTrajectoryError(row.run.trajectory, truth);
    row.rotation_deg = RelativeRotationErrorDeg(row.run.trajectory, truth_rotations);
    rows.push_back(std::move(row));
  }
  std::printf("straight_flap8 ablation (deterministic mode, path %.1f m):\n", path_length);
  for (const Row& row : rows) {
    std::printf(
        "  %s: first tracked %d, tracked %.1f %%, ATE %.4f m = %.3f %% of path, rotation error %.3f deg, "
        "%d initializations, %zu maps, tracking %.1f ms/frame\n",
        row.name, row.run.first_tracked_index, 100 * row.tracked, row.ate, 100 * row.ate / path_length,
        row.rotation_deg, row.run.initializations, row.run.maps, row.run.median_track_ms);
  }
  EXPECT_GE(rows[0].tracked, 0.95);
  EXPECT_LE(rows[0].ate, 0.002 * path_length);
  // Table IV: the front-end is what keeps a flapping flight tracked (off:
  // 16 % tracked, 6 initializations, 2 maps on this flight).
  EXPECT_TRUE(rows[0].tracked > rows[1].tracked || rows[0].ate < rows[1].ate)
      << "front-end on: " << rows[0].tracked << " tracked, ATE " << rows[0].ate << " m; off: " << rows[1].tracked
      << " tracked, ATE " << rows[1].ate << " m";
  // The flapping pitch is 3 deg: poses of the virtual (stabilized) camera
  // would be off by about that much; the real camera's must be well within it.
  EXPECT_LE(rows[0].rotation_deg, 0.5);
}

}  // namespace
}  // namespace fwslam::test
