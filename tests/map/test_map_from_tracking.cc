// The map a deterministic System builds over the first seconds of a rendered
// flight, snapshot and rebuilt with MapBuilder, equals the original in every
// field of every keyframe and point and in every graph edge (exact equality):
// what a saved and loaded map must be.

#include <gtest/gtest.h>

#include <algorithm>

#include "../slam/slam_test_helpers.h"
#include "fwslam/map/map_builder.h"
#include "map_data_compare.h"

namespace fwslam::test {
namespace {

TEST(MapFromTracking, RebuiltFromItsSnapshotTheMapEqualsTheTrackedOne) {
  const std::string dir = SequenceDir("straight_clean");
  const SystemSettings settings = SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/true);
  const std::unique_ptr<ImageSequence> sequence = ImageSequence::Open(dir, settings.fps);
  System system(VocabularyPath(), settings);
  constexpr size_t kFrames = 120;  // Four seconds: initialization, keyframes, local BAs, culling.
  for (size_t i = 0; i < std::min(kFrames, sequence->size()); ++i) {
    const ImageSequence::Frame frame = sequence->Read(i);
    ASSERT_TRUE(frame.ok()) << frame.error;
    system.TrackMonocular(frame.image, sequence->timestamp(i));
  }
  system.Shutdown();
  const std::shared_ptr<Map> map = system.GetAtlas().ActiveMap();
  ASSERT_GE(map->NumKeyFrames(), 5u);
  ASSERT_GE(map->NumMapPoints(), 200u);

  const MapData data = MapBuilder::Snapshot(*map);
  std::vector<KeyFrameId> erased;
  for (const ErasedKeyFrame& record : data.erased_keyframes) erased.push_back(record.id);
  std::cout << "[ map      ] " << data.keyframes.size() << " keyframes, " << data.points.size() << " points, "
            << data.observations.size() << " observations, " << data.covisibility.size()
            << " covisibility entries, " << erased.size() << " erased keyframes\n";
  ASSERT_EQ(data.spanning_tree.size() + 1, data.keyframes.size());  // One tree over all keyframes.

  const std::shared_ptr<Map> rebuilt = MapBuilder::Build(data, std::make_shared<IdSource>());
  EXPECT_TRUE(MapsEqual(*map, *rebuilt, erased));
  EXPECT_TRUE(MapDataEqual(MapBuilder::Snapshot(*rebuilt), data));

  // Tracking's records name their reference keyframe by id: every tracked
  // frame's resolves through the map, erased (culled) ones included.
  size_t frames_on_erased = 0;
  const TrajectoryRecorder& trajectory = system.GetTrajectoryRecorder();
  for (size_t i = 0; i < trajectory.Size(); ++i) {
    const FrameRecord& record = trajectory.At(i);
    if (!record.tracked || record.map != map->Id()) continue;
    EXPECT_TRUE(map->ResolveKeyFrame(record.reference)) << "keyframe " << record.reference;
    if (map->HasErasedKeyFrame(record.reference)) ++frames_on_erased;
  }
  std::cout << "[ map      ] " << frames_on_erased << " frames follow an erased reference keyframe\n";
}

}  // namespace
}  // namespace fwslam::test
