// Culled keyframes are freed. Tracking's trajectory keeps each frame's
// reference keyframe by id (TrajectoryRecorder) and resolves it through the
// map's erasure records, so nothing keeps a keyframe that local mapping culls:
// on a long flight the culled keyframes' features do not pile up. Every
// tracked frame's pose is still written, those whose reference was culled too.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>

#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

TEST(KeyFrameLifetime, CulledKeyFramesAreFreedAndEveryTrackedFrameIsStillWritten) {
  const std::string dir = SequenceDir("straight_clean");
  // Deterministic: the mapper keeps up with every keyframe Tracking asks for,
  // so many are made and many culled.
  const SystemSettings settings = SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/true);
  const std::unique_ptr<ImageSequence> sequence = ImageSequence::Open(dir, settings.fps);
  System system(VocabularyPath(), settings);
  // Weak references to every keyframe that was ever in the active map, taken
  // while it was there.
  std::map<KeyFrameId, std::weak_ptr<KeyFrame>> seen;
  for (size_t i = 0; i < sequence->size(); ++i) {
    const ImageSequence::Frame frame = sequence->Read(i);
    ASSERT_TRUE(frame.ok()) << frame.error;
    system.TrackMonocular(frame.image, sequence->timestamp(i));
    for (const std::shared_ptr<KeyFrame>& keyframe : system.GetAtlas().ActiveMap()->GetAllKeyFrames()) {
      seen.emplace(keyframe->Id(), keyframe);
    }
  }
  system.Shutdown();

  const std::shared_ptr<Map> map = system.GetAtlas().ActiveMap();
  ASSERT_EQ(system.GetAtlas().NumMaps(), 1u);
  size_t culled = 0;
  for (const auto& [id, keyframe] : seen) {
    if (map->HasKeyFrame(id)) continue;
    ASSERT_TRUE(map->HasErasedKeyFrame(id)) << "keyframe " << id << " left the map without an erasure record";
    ++culled;
    EXPECT_TRUE(keyframe.expired()) << "culled keyframe " << id << " is still alive (use count "
                                    << keyframe.use_count() << ")";
  }
  std::cout << "[ lifetime ] " << seen.size() << " keyframes made, " << culled << " culled, "
            << map->NumKeyFrames() << " in the map\n";
  EXPECT_GE(culled, 10u) << "the flight must cull keyframes for this test to mean anything";

  // Every tracked frame's record (those registered after initialization
  // included) gives a pose in the trajectory, some of them through a culled
  // reference keyframe.
  size_t tracked = 0;
  size_t on_culled = 0;
  const TrajectoryRecorder& trajectory = system.GetTrajectoryRecorder();
  for (size_t i = 0; i < trajectory.Size(); ++i) {
    const FrameRecord& record = trajectory.At(i);
    if (!record.tracked || record.map != map->Id()) continue;
    ++tracked;
    if (map->HasErasedKeyFrame(record.reference)) ++on_culled;
  }
  EXPECT_EQ(system.GetTrajectory().size(), tracked);
  EXPECT_GE(tracked, sequence->size() * 98 / 100);
  std::cout << "[ lifetime ] " << tracked << " frames tracked, " << on_culled << " of them on a culled keyframe\n";
  EXPECT_GT(on_culled, 0u);
}

// The end of a flight is a keyframe (Tracking::FinishFlight): threaded, where
// the busy mapper keeps most frames from becoming keyframes, the last tracked
// frame of the flight is the map's last keyframe, where the frame is.
TEST(KeyFrameLifetime, TheFlightsLastTrackedFrameBecomesAKeyFrame) {
  const std::string dir = SequenceDir("straight_clean");
  const SystemSettings settings = SequenceSettings(dir, /*frontend=*/true, /*deterministic=*/false);
  const std::unique_ptr<ImageSequence> sequence = ImageSequence::Open(dir, settings.fps);
  System system(VocabularyPath(), settings);
  const size_t n = std::min<size_t>(sequence->size(), 120);
  for (size_t i = 0; i < n; ++i) {
    const ImageSequence::Frame frame = sequence->Read(i);
    ASSERT_TRUE(frame.ok()) << frame.error;
    system.TrackMonocular(frame.image, sequence->timestamp(i));
  }
  system.Shutdown();
  const std::vector<StampedPose> frames = system.GetTrajectory();
  const std::vector<StampedPose> keyframes = system.GetKeyFrameTrajectory();
  ASSERT_FALSE(frames.empty());
  ASSERT_FALSE(keyframes.empty());
  EXPECT_EQ(frames.back().timestamp, sequence->timestamp(n - 1)) << "the last frame must be tracked";
  EXPECT_EQ(keyframes.back().timestamp, frames.back().timestamp);
  // Local BA may move the new keyframe a little after the frame was written.
  const double flown = (frames.back().T_w_c.translation() - frames.front().T_w_c.translation()).norm();
  EXPECT_LT((keyframes.back().T_w_c.translation() - frames.back().T_w_c.translation()).norm(), 0.01 * flown);
}

}  // namespace
}  // namespace fwslam::test
