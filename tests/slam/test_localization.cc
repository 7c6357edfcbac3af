// Localization-only mode (issue #17): flight A (clean) saves its map; flight
// B flies the same path over the same ground with flapping jitter and loads
// it. With localization on, B tracks in A's map without adding or changing
// anything (the map's data is equal before and after, field by field), and
// its trajectory, scored with A's alignment to the ground truth (none of its
// own), is within 0.5 % of B's path; where B flies on past A's map, the pose
// is visual odometry. With localization off, B extends the loaded map.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "../map/map_data_compare.h"
#include "fwslam/map/map_builder.h"
#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

namespace fs = std::filesystem;

/// Flight A over its first `frames` frames, saved once per length.
struct FlightA {
  std::string atlas;
  MapData map;
  Eigen::Matrix4d alignment;  ///< A's trajectory onto the ground truth.
  double ate = 0.0;
};

const FlightA& SavedFlightA(int frames) {
  static std::map<int, FlightA> flights;
  auto it = flights.find(frames);
  if (it != flights.end()) return it->second;
  const std::string dir = SequenceDir("straight_clean");
  const SystemSettings settings = SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/true);
  const std::unique_ptr<ImageSequence> sequence = ImageSequence::Open(dir, settings.fps);
  System system(VocabularyPath(), settings);
  for (int i = 0; i < std::min<int>(frames, static_cast<int>(sequence->size())); ++i) {
    system.TrackMonocular(sequence->Read(static_cast<size_t>(i)).image, sequence->timestamp(static_cast<size_t>(i)));
  }
  system.Shutdown();
  FlightA a;
  const fs::path folder = fs::temp_directory_path() / "fwslam_test_localization";
  fs::create_directories(folder);
  a.atlas = (folder / ("flight_a_" + std::to_string(frames) + ".atlas")).string();
  system.SaveAtlas(a.atlas);
  a.map = MapBuilder::Snapshot(*system.GetAtlas().ActiveMap());
  const std::map<double, Vec3> truth = ReadGroundTruth(dir + "/groundtruth.txt");
  a.alignment = SimilarityAlignment(system.GetTrajectory(), truth);
  a.ate = AbsoluteTrajectoryError(system.GetTrajectory(), truth);
  return flights.emplace(frames, std::move(a)).first->second;
}

struct FlightB {
  std::vector<StampedPose> trajectory;
  SystemSummary summary;
  int frames = 0;
  int odometry_frames = 0;
  MapData loaded_map_after;
  size_t atlas_keyframes = 0;
};

FlightB FlyB(const FlightA& a, bool localization) {
  const std::string dir = SequenceDir("straight_clean_jittered");
  SystemSettings settings = SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/true);
  settings.system.localization_only = localization;
  const std::unique_ptr<ImageSequence> sequence = ImageSequence::Open(dir, settings.fps);
  System system(VocabularyPath(), settings);
  system.LoadAtlas(a.atlas);
  FlightB b;
  for (size_t i = 0; i < sequence->size(); ++i) {
    system.TrackMonocular(sequence->Read(i).image, sequence->timestamp(i));
    ++b.frames;
  }
  system.Shutdown();
  b.summary = system.Summary();
  b.trajectory = system.GetTrajectory(a.map.id);
  for (const TrackedFrame& frame : system.GetTrackedFrames()) b.odometry_frames += frame.from_odometry ? 1 : 0;
  b.loaded_map_after = MapBuilder::Snapshot(*system.GetAtlas().GetMap(a.map.id));
  b.atlas_keyframes = system.GetAtlas().NumKeyFrames();
  return b;
}

void Print(const char* label, const FlightA& a, const FlightB& b, double error, double path) {
  std::printf("%s: A's map %zu keyframes (ATE %.3f m); B tracked %zu of %d frames (%d by odometry), "
              "%d initializations, atlas keyframes %zu; B's error with A's alignment %.3f m = %.3f %% of %.1f m\n",
              label, a.map.keyframes.size(), a.ate, b.trajectory.size(), b.frames, b.odometry_frames,
              b.summary.initializations, b.atlas_keyframes, error, 100 * error / path, path);
}

TEST(SlamLocalization, ASecondFlightTracksInTheLoadedMapAndChangesNothing) {
  const FlightA& a = SavedFlightA(/*frames=*/1 << 30);
  const FlightB b = FlyB(a, /*localization=*/true);
  const std::string dir = SequenceDir("straight_clean_jittered");
  const double path = PathLength(dir + "/meta.json");
  const double error = AlignedCentreError(b.trajectory, ReadGroundTruth(dir + "/groundtruth.txt"), a.alignment);
  Print("localization", a, b, error, path);
  EXPECT_EQ(b.summary.initializations, 0);
  EXPECT_GE(b.trajectory.size(), static_cast<size_t>(0.95 * b.frames));
  EXPECT_EQ(b.atlas_keyframes, a.map.keyframes.size());  // No keyframe added...
  EXPECT_TRUE(MapDataEqual(b.loaded_map_after, a.map));  // ... and nothing changed.
  EXPECT_LE(error, 0.005 * path);
}

TEST(SlamLocalization, LocalizingTheSameFlightTwiceIsBitIdentical) {
  const FlightA& a = SavedFlightA(1 << 30);
  const FlightB first = FlyB(a, true);
  const FlightB second = FlyB(a, true);
  ASSERT_EQ(first.trajectory.size(), second.trajectory.size());
  for (size_t i = 0; i < first.trajectory.size(); ++i) {
    ASSERT_TRUE(first.trajectory[i].T_w_c.matrix() == second.trajectory[i].T_w_c.matrix()) << "pose " << i;
  }
}

// A's map covers the first 5.7 s of the 10 s path: B sees its points until
// near the end, beyond that it has none to match and is posed by visual
// odometry, still in A's frame (measured with A's first 180 frames: 34
// frames; once A's last frame became a keyframe, Tracking::FinishFlight, its
// map reached further and 30; hence 170 frames).
TEST(SlamLocalization, PastTheEndOfTheMapThePoseComesFromOdometry) {
  const FlightA& a = SavedFlightA(/*frames=*/170);
  const FlightB b = FlyB(a, true);
  const std::string dir = SequenceDir("straight_clean_jittered");
  const double path = PathLength(dir + "/meta.json");
  const double error = AlignedCentreError(b.trajectory, ReadGroundTruth(dir + "/groundtruth.txt"), a.alignment);
  Print("past the map", a, b, error, path);
  EXPECT_EQ(b.summary.initializations, 0);
  EXPECT_EQ(b.atlas_keyframes, a.map.keyframes.size());
  EXPECT_TRUE(MapDataEqual(b.loaded_map_after, a.map));
  EXPECT_GT(b.odometry_frames, 30);
  EXPECT_GE(b.trajectory.size(), static_cast<size_t>(0.95 * b.frames));
  EXPECT_LE(error, 0.005 * path);
}

TEST(SlamLocalization, WithoutLocalizationTheLoadedMapIsExtended) {
  const FlightA& a = SavedFlightA(180);
  const FlightB b = FlyB(a, /*localization=*/false);
  const std::string dir = SequenceDir("straight_clean_jittered");
  const double path = PathLength(dir + "/meta.json");
  const double error = AlignedCentreError(b.trajectory, ReadGroundTruth(dir + "/groundtruth.txt"), a.alignment);
  Print("mapping", a, b, error, path);
  EXPECT_EQ(b.summary.initializations, 0);
  EXPECT_EQ(b.odometry_frames, 0);
  EXPECT_GT(b.loaded_map_after.keyframes.size(), a.map.keyframes.size());
  EXPECT_GE(b.trajectory.size(), static_cast<size_t>(0.95 * b.frames));
  EXPECT_LE(error, 0.005 * path);
}

}  // namespace
}  // namespace fwslam::test
