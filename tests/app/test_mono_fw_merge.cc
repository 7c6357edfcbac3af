// mono_fw on the circle with a gap (issue #17, map merging; fixture
// seq_circle_gap_jitter, threaded with the defaults): the run ends with one
// map, stats.json reports the merge (summary.merges, merge_events with its
// maps and time, merge_mean_ms per stage), CameraTrajectory.txt holds the
// frames of both stretches (ATE through scripts/evaluate_ate.py within 0.5 %
// of the path) and no other map's file is written; with MapMerging.enable 0
// in the settings file the run ends with two maps, each with its files.

#include <gtest/gtest.h>

#include <filesystem>

#include "app_test_helpers.h"
#include "fwslam/io/trajectory_io.h"

namespace fwslam::test {
namespace {

namespace fs = std::filesystem;

constexpr double kGapStart_s = 4.0;  ///< fw_synth --blackout 4:4.5 (tests/sequences/CMakeLists.txt).
constexpr double kGapEnd_s = 8.5;
constexpr double kMaxAtePathFraction = 0.005;

std::string FixtureDir() { return std::string(FWSLAM_TEST_DATA_DIR) + "/circle_gap_jitter"; }

/// Files CameraTrajectory_map<ID>.txt in `dir`.
int OtherMapFiles(const std::string& dir) {
  int count = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename().string().rfind("CameraTrajectory_map", 0) == 0) ++count;
  }
  return count;
}

TEST(MonoFwMerge, GapIsMergedAndReportedInStatsJson) {
  const std::string dir = FreshDir("merge");
  const CommandResult run = RunCommand(
      MonoFwCommand({VocabularyPath(), FixtureDir() + "/camera.yaml", FixtureDir(), "--out", dir + "/out", "--quiet"}),
      dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("merges      1 (map 1 into map 0); mean ms per merge: move "), std::string::npos) << run.out;
  const std::string stats = dir + "/out/stats.json";
  const std::vector<std::string> v = JsonQuery(
      stats,
      {"summary.maps", "summary.merges", "summary.merge_events.#", "summary.merge_events.0.merged_map",
       "summary.merge_events.0.into_map", "summary.main_map", "summary.merge_events.0.ms",
       "summary.merge_mean_ms.weld_ba", "summary.merge_mean_ms.total", "summary.merge_events.0.keyframes_moved",
       "summary.initializations"},
      dir);
  EXPECT_EQ(v[0], "1");
  EXPECT_EQ(v[1], "1");
  EXPECT_EQ(v[2], "1");
  EXPECT_EQ(v[3], "1");
  EXPECT_EQ(v[4], "0");
  EXPECT_EQ(v[5], "0");
  EXPECT_GT(std::stod(v[6]), std::stod(v[8]));  // With the global BA after it.
  EXPECT_GT(std::stod(v[7]), 0.0);
  EXPECT_GT(std::stoi(v[9]), 10);
  EXPECT_EQ(v[10], "2");
  EXPECT_EQ(OtherMapFiles(dir + "/out"), 0);

  size_t before = 0, after = 0;
  for (const StampedPose& pose : ReadTumTrajectory(dir + "/out/CameraTrajectory.txt")) {
    before += pose.timestamp < kGapStart_s ? 1 : 0;
    after += pose.timestamp >= kGapEnd_s ? 1 : 0;
  }
  EXPECT_GT(before, 60u);
  EXPECT_GT(after, 150u);
  const std::string ate = dir + "/ate.json";
  const CommandResult evaluated =
      RunCommand("/usr/bin/python3 " + ShellQuote(std::string(FWSLAM_SOURCE_DIR) + "/scripts/evaluate_ate.py") +
                     " --est " + ShellQuote(dir + "/out/CameraTrajectory.txt") + " --gt " +
                     ShellQuote(FixtureDir() + "/groundtruth.txt") + " --json " + ShellQuote(ate),
                 dir);
  ASSERT_EQ(evaluated.exit_code, 0) << evaluated.err;
  const double rmse = JsonNumber(ate, "ate_m.rmse", dir);
  const double path = JsonNumber(FixtureDir() + "/meta.json", "path_length_m", dir);
  std::printf("mono_fw circle_gap_jitter: ATE %.3f m (%.3f %% of %.1f m), merge %s ms (%s ms with the global BA)\n",
              rmse, 100 * rmse / path, path, v[8].c_str(), v[6].c_str());
  EXPECT_LE(rmse, kMaxAtePathFraction * path);
}

TEST(MonoFwMerge, WithMergingOffTheGapLeavesTwoMaps) {
  const std::string dir = FreshDir("merge_off");
  const std::string settings = dir + "/no_merging.yaml";
  WriteText(settings, ReadText(FixtureDir() + "/camera.yaml") + "\nMapMerging.enable: 0\n");
  const CommandResult run =
      RunCommand(MonoFwCommand({VocabularyPath(), settings, FixtureDir(), "--out", dir + "/out", "--quiet"}), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> v =
      JsonQuery(dir + "/out/stats.json", {"summary.maps", "summary.merges", "summary.merge_events.#"}, dir);
  EXPECT_EQ(v[0], "2");
  EXPECT_EQ(v[1], "0");
  EXPECT_EQ(v[2], "0");
  EXPECT_EQ(OtherMapFiles(dir + "/out"), 1);
  EXPECT_EQ(run.out.find("merges "), std::string::npos) << run.out;
}

}  // namespace
}  // namespace fwslam::test
