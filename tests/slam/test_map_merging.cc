// Map merging end to end (issue #17, section 1) on the rendered circle with a
// gap (fixture seq_circle_gap_jitter: 1.25 laps of a 240 m circle, flapping
// on, black frames from 4 s to 8.5 s): tracking is lost in the gap and a new
// map starts after it; when the flight comes back over its start that map is
// merged into the first one. Threaded with the defaults (several runs: the
// merge must not depend on the threads' timing; the ThreadSanitizer case),
// the run ends with one map, every tracked frame before and after the gap in
// the main trajectory, ATE (Sim(3)) within 0.5 % of the path (with merging
// off it ends with two maps: tests/app/test_mono_fw_merge.cc, through the
// settings file); deterministic mode stays bit-identical with a merge; and a flight that starts away from a loaded map is merged into it
// when it reaches the mapped ground.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

namespace fs = std::filesystem;

constexpr double kGapStart_s = 4.0;  ///< fw_synth --blackout 4:4.5 (tests/sequences/CMakeLists.txt).
constexpr double kGapEnd_s = 8.5;
constexpr double kMaxAtePathFraction = 0.005;

std::string GapDir() { return SequenceDir("circle_gap_jitter"); }

/// One run over frames [begin, end) of the gap circle.
struct GapRun {
  std::vector<StampedPose> trajectory;  ///< The main map's (CameraTrajectory.txt).
  std::vector<double> tracked;          ///< Timestamps of the frames that had a pose.
  size_t maps = 0;
  std::vector<MergeRecord> merges;
  MapId main_map;
  size_t keyframes = 0;                 ///< Of the main map.
  std::vector<MapId> loaded_maps;       ///< With `load`: the maps of the file.
  double merge_ms = 0.0;                ///< Mean of the merges' totals (without the global BA).
};

GapRun RunGap(const SystemSettings& settings, size_t begin, size_t end, const std::string& load = "",
           const std::string& save = "") {
  const std::unique_ptr<ImageSequence> sequence = ImageSequence::Open(GapDir(), settings.fps);
  System system(VocabularyPath(), settings);
  GapRun run;
  if (!load.empty()) {
    system.LoadAtlas(load);
    for (const std::shared_ptr<Map>& map : system.GetAtlas().GetAllMaps()) {
      if (map->NumKeyFrames() > 0) run.loaded_maps.push_back(map->Id());
    }
  }
  for (size_t i = begin; i < std::min(end, sequence->size()); ++i) {
    const ImageSequence::Frame frame = sequence->Read(i);
    if (!frame.ok()) throw Error(frame.error);
    system.TrackMonocular(frame.image, sequence->timestamp(i));
  }
  system.Shutdown();
  if (!save.empty()) system.SaveAtlas(save);
  run.main_map = system.MainMapId();
  run.keyframes = system.GetAtlas().GetMap(run.main_map)->NumKeyFrames();
  run.trajectory = system.GetTrajectory(run.main_map);
  for (const TrackedFrame& frame : system.GetTrackedFrames()) {
    if (frame.T_c_w) run.tracked.push_back(frame.timestamp);
  }
  const SystemSummary summary = system.Summary();
  run.maps = summary.maps;
  run.merges = summary.merges;
  run.merge_ms = summary.map_merging.Mean("total");
  return run;
}

void Print(const char* label, const GapRun& run, double ate) {
  std::printf("%s: %zu maps, %zu of %zu tracked frames in the main trajectory, ATE %.3f m, %zu merges\n", label,
              run.maps, run.trajectory.size(), run.tracked.size(), ate, run.merges.size());
  for (const MergeRecord& m : run.merges) {
    std::printf("  merge: keyframe %llu -> %llu, map %llu into map %llu, scale %.4f, %d matches, %zu keyframes "
                "moved, %.1f ms (merge alone %.1f ms)\n",
                static_cast<unsigned long long>(m.current.value()), static_cast<unsigned long long>(m.other.value()),
                static_cast<unsigned long long>(m.merged.value()), static_cast<unsigned long long>(m.into.value()),
                m.scale, m.matches, m.keyframes_moved, m.ms, run.merge_ms);
  }
}

/// Every frame tracked (in any map) is in the main trajectory (which also has
/// the frames an initialization registered before it returned a pose), and
/// some are from before the gap and some from after it.
void ExpectEveryFrameInTheMainTrajectory(const GapRun& run) {
  std::set<double> written;
  for (const StampedPose& pose : run.trajectory) written.insert(pose.timestamp);
  for (const double t : run.tracked) EXPECT_EQ(written.count(t), 1u) << "frame at " << t << " s is not written";
  size_t before = 0, after = 0;
  for (const StampedPose& pose : run.trajectory) {
    before += pose.timestamp < kGapStart_s ? 1 : 0;
    after += pose.timestamp >= kGapEnd_s ? 1 : 0;
  }
  EXPECT_GT(before, 60u);  // Of the 120 frames before the gap (the first ones initialize).
  EXPECT_GT(after, 150u);  // Of the 195 after it (tracking starts again after a few).
}

// Threaded with the defaults: one map, the gap merged; repeated by CTest
// (--gtest_repeat=3) because whether the loop thread finds the other map in
// time depends on the threads' timing.
TEST(SlamMapMerging, ThreadedRunMergesTheMapsAcrossTheGap) {
  const std::map<double, Vec3> truth = ReadGroundTruth(GapDir() + "/groundtruth.txt");
  const double path_m = PathLength(GapDir() + "/meta.json");
  const GapRun run = RunGap(SequenceSettings(GapDir(), /*frontend=*/true, /*deterministic=*/false), 0, SIZE_MAX);
  const double ate = AbsoluteTrajectoryError(run.trajectory, truth);
  Print("threaded", run, ate);
  EXPECT_EQ(run.maps, 1u);
  ASSERT_EQ(run.merges.size(), 1u);
  EXPECT_EQ(run.merges[0].into, run.main_map);
  ExpectEveryFrameInTheMainTrajectory(run);
  EXPECT_LT(ate, kMaxAtePathFraction * path_m);
}

TEST(SlamMapMerging, DeterministicRunWithAMergeIsBitIdentical) {
  const SystemSettings settings = SequenceSettings(GapDir(), /*frontend=*/true, /*deterministic=*/true);
  const GapRun first = RunGap(settings, 0, SIZE_MAX);
  const GapRun second = RunGap(settings, 0, SIZE_MAX);
  const std::map<double, Vec3> truth = ReadGroundTruth(GapDir() + "/groundtruth.txt");
  const double ate = AbsoluteTrajectoryError(first.trajectory, truth);
  Print("deterministic", first, ate);
  EXPECT_LT(ate, kMaxAtePathFraction * PathLength(GapDir() + "/meta.json"));
  EXPECT_EQ(first.maps, 1u);
  ASSERT_EQ(first.merges.size(), 1u);
  ExpectEveryFrameInTheMainTrajectory(first);
  ASSERT_EQ(second.merges.size(), 1u);
  EXPECT_EQ(first.merges[0].current, second.merges[0].current);
  EXPECT_EQ(first.merges[0].other, second.merges[0].other);
  ASSERT_EQ(first.trajectory.size(), second.trajectory.size());
  for (size_t i = 0; i < first.trajectory.size(); ++i) {
    ASSERT_EQ(0, std::memcmp(first.trajectory[i].T_w_c.matrix().data(), second.trajectory[i].T_w_c.matrix().data(),
                             sizeof(double) * 16))
        << "pose " << i << " differs";
  }
}

// Flight A maps the first stretch and saves it; flight B loads it and starts
// after the gap, away from A's ground: it makes a map of its own, merged into
// A's when it comes over A's start. B's trajectory then is in A's frame: A's
// own alignment to the ground truth scores it.
TEST(SlamMapMerging, FlightStartingAwayFromALoadedMapIsMergedIntoIt) {
  const SystemSettings settings = SequenceSettings(GapDir(), /*frontend=*/true, /*deterministic=*/true);
  const fs::path dir = fs::temp_directory_path() / "fwslam_test_map_merging";
  fs::create_directories(dir);
  const std::string atlas = (dir / "first_stretch.atlas").string();
  const size_t gap_start = static_cast<size_t>(kGapStart_s * settings.fps);
  const size_t gap_end = static_cast<size_t>(kGapEnd_s * settings.fps);
  const std::string merged_atlas = (dir / "merged.atlas").string();
  const GapRun a = RunGap(settings, 0, gap_start, "", atlas);
  const GapRun b = RunGap(settings, gap_end, SIZE_MAX, atlas, merged_atlas);
  const std::map<double, Vec3> truth = ReadGroundTruth(GapDir() + "/groundtruth.txt");
  const double ate_b = AlignedCentreError(b.trajectory, truth, SimilarityAlignment(a.trajectory, truth));
  Print("flight B in the loaded map", b, ate_b);
  ASSERT_EQ(b.loaded_maps.size(), 1u);
  EXPECT_EQ(b.maps, 1u);
  ASSERT_EQ(b.merges.size(), 1u);
  EXPECT_EQ(b.merges[0].into, b.loaded_maps[0]);
  EXPECT_EQ(b.main_map, b.loaded_maps[0]);
  std::set<double> written;
  for (const StampedPose& pose : b.trajectory) written.insert(pose.timestamp);
  for (const double t : b.tracked) EXPECT_EQ(written.count(t), 1u) << "frame at " << t << " s is not written";
  EXPECT_GT(b.trajectory.size(), 150u);
  std::vector<Vec3> centres, truth_centres;
  MatchCentres(b.trajectory, truth, &centres, &truth_centres);
  double path_b = 0.0;
  for (size_t i = 1; i < truth_centres.size(); ++i) path_b += (truth_centres[i] - truth_centres[i - 1]).norm();
  EXPECT_LT(ate_b, 0.01 * path_b);
  // The merged map is a whole map again: saved, it loads (one spanning tree,
  // every keyframe and point of both flights).
  System reloaded(VocabularyPath(), settings);
  reloaded.LoadAtlas(merged_atlas);
  EXPECT_EQ(reloaded.GetAtlas().NumKeyFrames(), b.keyframes);
  EXPECT_GT(b.keyframes, a.keyframes);
}

}  // namespace
}  // namespace fwslam::test
