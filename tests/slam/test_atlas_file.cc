// The atlas file (issue #17, save and load): a map saved after a run and read
// back equals the live one in every stored field; loaded into a new System it
// is the same map again, and a flight over the same ground relocalizes into
// it from its first frames; every bad file is one Error naming the file and
// the reason, before any frame is processed.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "../map/map_data_compare.h"
#include "../testing/error_message.h"
#include "fwslam/map/map_builder.h"
#include "fwslam/slam/atlas_file.h"
#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

namespace fs = std::filesystem;

constexpr size_t kMappedFrames = 120;  ///< Four seconds of the clean straight flight.

std::string TempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "fwslam_test_atlas_file";
  fs::create_directories(dir);
  return (dir / name).string();
}

/// Runs frames [begin, end) of the sequence through `system`, then shuts it down.
void Feed(System& system, const std::string& dir, double fps, size_t begin, size_t end) {
  const std::unique_ptr<ImageSequence> sequence = ImageSequence::Open(dir, fps);
  for (size_t i = begin; i < std::min(end, sequence->size()); ++i) {
    const ImageSequence::Frame frame = sequence->Read(i);
    if (!frame.ok()) throw Error(frame.error);
    system.TrackMonocular(frame.image, sequence->timestamp(i));
  }
  system.Shutdown();
}

/// A deterministic run over the first seconds of the clean flight, saved once
/// for every test of this file: {the saved file, the live map's data, the run's trajectory}.
struct SavedRun {
  std::string path;
  MapData map;
  NextIds next_ids;
  AtlasFingerprints fingerprints;
  std::vector<StampedPose> trajectory;
};

const SavedRun& Saved() {
  static const SavedRun run = [] {
    const std::string dir = SequenceDir("straight_clean");
    const SystemSettings settings = SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/true);
    System system(VocabularyPath(), settings);
    Feed(system, dir, settings.fps, 0, kMappedFrames);
    SavedRun saved;
    saved.path = TempPath("straight_clean.atlas");
    system.SaveAtlas(saved.path);
    const std::shared_ptr<Map> map = system.GetAtlas().ActiveMap();
    saved.map = MapBuilder::Snapshot(*map);
    saved.next_ids = system.GetAtlas().PeekNextIds();
    saved.fingerprints = system.Fingerprints();
    saved.trajectory = system.GetTrajectory();
    return saved;
  }();
  return run;
}

TEST(AtlasFile, SavedThenReadEqualsTheLiveMapInEveryField) {
  const SavedRun& saved = Saved();
  ASSERT_GE(saved.map.keyframes.size(), 5u);
  const AtlasFileContents contents = ReadAtlasFile(saved.path);
  std::printf("atlas file: %zu keyframes, %zu points, %zu observations, %.2f MB\n", saved.map.keyframes.size(),
              saved.map.points.size(), saved.map.observations.size(), fs::file_size(saved.path) / 1e6);
  EXPECT_EQ(contents.fingerprints, saved.fingerprints);
  EXPECT_NE(contents.fingerprints.vocabulary, 0u);
  EXPECT_EQ(contents.next_ids.keyframe, saved.next_ids.keyframe);
  EXPECT_EQ(contents.next_ids.map_point, saved.next_ids.map_point);
  EXPECT_EQ(contents.next_ids.map, saved.next_ids.map);
  ASSERT_EQ(contents.maps.size(), 1u);
  ASSERT_TRUE(contents.active_map.has_value());
  EXPECT_EQ(*contents.active_map, saved.map.id);
  EXPECT_TRUE(MapDataEqual(contents.maps[0], saved.map));
}

TEST(AtlasFile, LoadedIntoANewSystemTheMapIsTheSameAndIdsContinueAfterIt) {
  const SavedRun& saved = Saved();
  const std::string dir = SequenceDir("straight_clean");
  System system(VocabularyPath(), SequenceSettings(dir, true, true));
  system.LoadAtlas(saved.path);
  const Atlas& atlas = system.GetAtlas();
  ASSERT_EQ(atlas.NumMaps(), 2u);  // The loaded map and the empty one tracking starts in.
  const std::shared_ptr<Map> loaded = atlas.GetMap(saved.map.id);
  EXPECT_TRUE(MapDataEqual(MapBuilder::Snapshot(*loaded), saved.map));
  EXPECT_EQ(atlas.ActiveMap()->NumKeyFrames(), 0u);
  EXPECT_GT(atlas.ActiveMap()->Id(), saved.map.id);
  const NextIds next = atlas.PeekNextIds();
  EXPECT_GE(next.keyframe, saved.next_ids.keyframe);
  EXPECT_GE(next.map_point, saved.next_ids.map_point);
  EXPECT_EQ(system.GetKeyFrameDatabase()->Size(), saved.map.keyframes.size());
}

// The same ground flown again from a later frame: the first frames
// relocalize into the loaded map (no new initialization) and their poses are
// in its frame, where the first run put the same frames.
TEST(AtlasFile, AFlightOverTheLoadedGroundRelocalizesIntoItFromTheStart) {
  const SavedRun& saved = Saved();
  const std::string dir = SequenceDir("straight_clean");
  const SystemSettings settings = SequenceSettings(dir, true, true);
  System system(VocabularyPath(), settings);
  system.LoadAtlas(saved.path);
  constexpr size_t kBegin = 40, kEnd = 100;
  Feed(system, dir, settings.fps, kBegin, kEnd);
  const SystemSummary summary = system.Summary();
  EXPECT_EQ(summary.initializations, 0);
  EXPECT_EQ(summary.active_map, saved.map.id);
  EXPECT_EQ(system.GetAtlas().NumMaps(), 1u);  // The empty start map is dropped.
  const std::vector<StampedPose> second = system.GetTrajectory();
  std::map<double, SE3> first;
  for (const StampedPose& pose : saved.trajectory) first[pose.timestamp] = pose.T_w_c;
  size_t compared = 0, from_second_run = 0;
  double worst_m = 0.0;
  for (const StampedPose& pose : second) {
    const auto it = first.find(pose.timestamp);
    if (it == first.end()) continue;
    ++from_second_run;
    worst_m = std::max(worst_m, (it->second.translation() - pose.T_w_c.translation()).norm());
    ++compared;
  }
  std::printf("second flight: %zu of %zu frames tracked, first tracked at index %d, worst offset to the first run "
              "%.3f map units\n",
              second.size(), kEnd - kBegin, summary.first_tracked_index, worst_m);
  EXPECT_GE(second.size(), static_cast<size_t>(0.9 * (kEnd - kBegin)));
  EXPECT_GE(compared, static_cast<size_t>(0.8 * (kEnd - kBegin)));
  // The map's scale: its median depth is 1 at initialization (about 25 m here),
  // so 0.02 is about half a metre.
  EXPECT_LT(worst_m, 0.02);
  EXPECT_GT(from_second_run, 0u);
}

// ---- Bad files: one line naming the file and the reason. ----

::testing::AssertionResult StartsWith(const std::string& text, const std::string& prefix) {
  if (text.rfind(prefix, 0) == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not start with '" << prefix << "'";
}

std::vector<char> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}

void WriteBytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void ExpectLoadError(const std::string& path, const std::string& reason,
                     const SystemSettings* settings_override = nullptr) {
  const std::string dir = SequenceDir("straight_clean");
  const SystemSettings settings = settings_override ? *settings_override : SequenceSettings(dir, true, true);
  System system(VocabularyPath(), settings);
  EXPECT_EQ(ErrorMessage([&] { system.LoadAtlas(path); }), path + ": " + reason);
}

TEST(AtlasFile, EveryBadFileIsOneLineNamingItAndTheReason) {
  const SavedRun& saved = Saved();
  const std::vector<char> good = ReadBytes(saved.path);
  ASSERT_GT(good.size(), 1000u);

  ExpectLoadError(TempPath("missing.atlas"), "no such file");
  ExpectLoadError(fs::temp_directory_path().string(), "not a regular file");
  const std::string bad = TempPath("bad.atlas");
  WriteBytes(bad, {});
  ExpectLoadError(bad, "is empty");
  std::vector<char> bytes = good;
  bytes[0] = 'X';
  WriteBytes(bad, bytes);
  ExpectLoadError(bad, "not an atlas file (wrong magic bytes)");
  bytes = good;
  bytes[8] = 7;  // Format version 7.
  WriteBytes(bad, bytes);
  ExpectLoadError(bad, "format version 7, this build reads version 1");
  bytes.assign(good.begin(), good.end() - 100);
  WriteBytes(bad, bytes);
  ExpectLoadError(bad, "truncated (" + std::to_string(good.size() - 100 - 24) + " of " +
                           std::to_string(good.size() - 24) + " payload bytes)");
  bytes.assign(good.begin(), good.begin() + 20);
  WriteBytes(bad, bytes);
  ExpectLoadError(bad, "truncated header");
  bytes = good;
  bytes[good.size() / 2] ^= 0x10;
  WriteBytes(bad, bytes);
  ExpectLoadError(bad, "checksum mismatch (the file is corrupt)");

  AtlasFileContents contents = ReadAtlasFile(saved.path);
  contents.fingerprints.vocabulary ^= 1;
  WriteAtlasFile(bad, contents);
  ExpectLoadError(bad, "made with another vocabulary");

  const std::string dir = SequenceDir("straight_clean");
  SystemSettings other_camera = SequenceSettings(dir, true, true);
  PinholeIntrinsics intrinsics = other_camera.camera->Intrinsics();
  intrinsics.fx *= 1.01;
  other_camera.camera = std::make_shared<PinholeRadTanCamera>(
      intrinsics, PinholeRadTanCamera::Distortion{}, other_camera.camera->width, other_camera.camera->height);
  {
    System system(VocabularyPath(), other_camera);
    EXPECT_TRUE(StartsWith(ErrorMessage([&] { system.LoadAtlas(saved.path); }),
                           saved.path + ": made with other camera intrinsics or lens"));
  }

  // A map that is not consistent (a point observed by a keypoint that does not exist).
  contents = ReadAtlasFile(saved.path);
  ASSERT_FALSE(contents.maps[0].observations.empty());
  contents.maps[0].observations[0].index = 1u << 30;
  WriteAtlasFile(bad, contents);
  {
    System system(VocabularyPath(), SequenceSettings(dir, true, true));
    EXPECT_TRUE(StartsWith(ErrorMessage([&] { system.LoadAtlas(bad); }), bad + ": MapData of map"));
    EXPECT_EQ(system.GetAtlas().NumMaps(), 1u);  // Left as it was: its empty start map only.
  }
}

TEST(AtlasFile, LoadingAfterTheFirstFrameIsRefused) {
  const SavedRun& saved = Saved();
  const std::string dir = SequenceDir("straight_clean");
  const SystemSettings settings = SequenceSettings(dir, true, true);
  System system(VocabularyPath(), settings);
  const std::unique_ptr<ImageSequence> sequence = ImageSequence::Open(dir, settings.fps);
  system.TrackMonocular(sequence->Read(0).image, sequence->timestamp(0));
  EXPECT_EQ(ErrorMessage([&] { system.LoadAtlas(saved.path); }),
            saved.path + ": an atlas can only be loaded before the first frame");
}

TEST(AtlasFile, AFileThatCannotBeWrittenLeavesNoHalfFile) {
  const std::string dir = SequenceDir("straight_clean");
  System system(VocabularyPath(), SequenceSettings(dir, true, true));
  system.Shutdown();
  const std::string path = "/nonexistent_folder_fwslam/map.atlas";
  EXPECT_TRUE(StartsWith(ErrorMessage([&] { system.SaveAtlas(path); }), path + ": cannot open for writing"));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

}  // namespace
}  // namespace fwslam::test
