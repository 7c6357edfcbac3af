// MapBuilder: a Map from MapData and back is the identity, the rebuilt map
// behaves as the original under further edits, and bad data is rejected with
// an error naming what is wrong.

#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "fwslam/core/error.h"
#include "fwslam/map/atlas.h"
#include "fwslam/map/map_builder.h"
#include "map_data_compare.h"
#include "map_test_helpers.h"

namespace fwslam {
namespace {

constexpr size_t kKeypoints = 120;

/// A small map with every kind of state: covisibility, a spanning tree
/// reshaped by erasures, loop edges, protection, rescaled keyframes, erased
/// records, points with descriptors, normals, counts and reassigned references.
class MapBuilderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    map_ = atlas_.ActiveMap();
    for (int i = 0; i < 6; ++i) {
      Frame frame = test::MakeGridFrame(static_cast<uint64_t>(10 + i), kKeypoints,
                                        test::CameraPose(Vec3(0.25 * i, 0, 0), Vec3(0, 0.01 * i, 0)), rng_);
      frame.SetR_virtual_real(ExpSO3(Vec3(0.01 * i, -0.02, 0.005 * i)));
      keyframes_.push_back(map_->CreateKeyFrame(frame));
    }
    AddPoints(20, {0, 1, 2});
    AddPoints(18, {1, 2});
    AddPoints(17, {2, 3, 4});
    AddPoints(16, {3, 4, 5});
    AddPoints(15, {0, 5});
    for (const auto& keyframe : keyframes_) keyframe->UpdateConnections(15);
    for (const auto& point : map_->GetAllMapPoints()) {
      point->ComputeDistinctiveDescriptor();
      point->UpdateNormalAndDepth();
      point->IncreaseVisible(3);
      point->IncreaseFound(static_cast<int>(point->Id().value() % 3));
    }
    keyframes_[5]->AddLoopEdge(keyframes_[0]);
    keyframes_[0]->AddLoopEdge(keyframes_[5]);
    keyframes_[0]->SetProtected(false);  // Protection is state of its own, not implied by the loop edge.
    keyframes_[4]->RescaleMap(1.25);
    ASSERT_TRUE(map_->EraseKeyFrame(keyframes_[2]->Id()));
    keyframes_[3]->RescaleMap(0.8);
    ASSERT_TRUE(map_->EraseKeyFrame(keyframes_[1]->Id()));
    erased_ = {keyframes_[1]->Id(), keyframes_[2]->Id()};
    keyframes_.erase(keyframes_.begin() + 1, keyframes_.begin() + 3);
    keyframes_[2]->SetPose(keyframes_[2]->T_c_w() * test::CameraPose(Vec3(0.01, 0, 0)));
  }

  void AddPoints(int count, const std::vector<int>& observers) {
    for (int c = 0; c < count; ++c) {
      const auto point = map_->CreateMapPoint(Vec3(0.05 * c - 0.5, 0.02 * observers[0], 4 + 0.1 * c),
                                              keyframes_[static_cast<size_t>(observers[0])]);
      for (int k : observers) {
        map_->AddObservation(keyframes_[static_cast<size_t>(k)], next_index_[k]++, point);
      }
    }
  }

  std::mt19937 rng_{5};
  Atlas atlas_;
  std::shared_ptr<Map> map_;
  std::vector<std::shared_ptr<KeyFrame>> keyframes_;
  std::vector<KeyFrameId> erased_;
  std::map<int, size_t> next_index_;
};

TEST_F(MapBuilderTest, SnapshotBuildSnapshotIsTheIdentity) {
  const MapData data = MapBuilder::Snapshot(*map_);
  ASSERT_EQ(data.keyframes.size(), 4u);
  ASSERT_EQ(data.erased_keyframes.size(), 2u);
  EXPECT_FALSE(data.loop_edges.empty());
  EXPECT_FALSE(data.covisibility.empty());
  EXPECT_EQ(data.root, std::optional<KeyFrameId>(keyframes_[0]->Id()));

  const auto ids = std::make_shared<IdSource>();
  const std::shared_ptr<Map> rebuilt = MapBuilder::Build(data, ids);
  EXPECT_TRUE(test::MapDataEqual(MapBuilder::Snapshot(*rebuilt), data));
  EXPECT_TRUE(test::MapsEqual(*map_, *rebuilt, erased_));
  // The features are shared, not copied.
  EXPECT_EQ(&rebuilt->GetKeyFrame(keyframes_[0]->Id())->Features(), &keyframes_[0]->Features());
  EXPECT_EQ(rebuilt->GetKeyFrame(keyframes_[1]->Id())->R_virtual_real(), keyframes_[1]->R_virtual_real());
  EXPECT_NE(keyframes_[1]->R_virtual_real(), Mat3::Identity());

  // New ids continue after every loaded one, erased keyframes included.
  EXPECT_GT(ids->Peek().keyframe, data.keyframes.back().id.value());
  EXPECT_EQ(ids->Peek().keyframe, atlas_.ActiveMap()->MaxKeyFrameId().value() + 1);
  EXPECT_EQ(ids->Peek().map_point, data.points.back().id.value() + 1);
  EXPECT_EQ(ids->Peek().map, data.id.value() + 1);
}

TEST_F(MapBuilderTest, TheRebuiltMapBehavesAsTheOriginal) {
  const std::shared_ptr<Map> rebuilt = MapBuilder::Build(MapBuilder::Snapshot(*map_), std::make_shared<IdSource>());
  // The same edits on both: a recount, an erasure (re-parenting, a new
  // record), a point erased, a correction; then everything must still agree.
  for (Map* map : {map_.get(), rebuilt.get()}) {
    map->GetKeyFrame(keyframes_[3]->Id())->UpdateConnections(15);
    ASSERT_TRUE(map->EraseKeyFrame(keyframes_[2]->Id()));
    map->EraseMapPoint(map->GetAllMapPoints().front()->Id());
    const auto keyframe = map->GetKeyFrame(keyframes_[1]->Id());
    keyframe->SetPose(test::CameraPose(Vec3(0.2, 0.1, 0)));
    keyframe->RescaleMap(1.5);
  }
  std::vector<KeyFrameId> erased = erased_;
  erased.push_back(keyframes_[2]->Id());
  EXPECT_TRUE(test::MapsEqual(*map_, *rebuilt, erased));
  EXPECT_TRUE(test::MapDataEqual(MapBuilder::Snapshot(*rebuilt), MapBuilder::Snapshot(*map_)));
}

TEST_F(MapBuilderTest, AtlasRestoresAMapAndContinuesItsIds) {
  const MapData data = MapBuilder::Snapshot(*map_);
  Atlas other;  // Its own ids start at 0: the restore must move them past the loaded ones.
  const std::shared_ptr<Map> active = other.ActiveMap();
  MapData renumbered = data;
  renumbered.id = MapId(7);
  const std::shared_ptr<Map> restored = other.RestoreMap(renumbered);
  EXPECT_EQ(other.ActiveMap(), active);
  EXPECT_EQ(other.GetMap(MapId(7)), restored);
  EXPECT_TRUE(test::MapsEqual(*map_, *restored, erased_));
  std::mt19937 rng(1);
  const auto keyframe = active->CreateKeyFrame(test::MakeGridFrame(99, 5, SE3::Identity(), rng));
  EXPECT_GT(keyframe->Id(), map_->MaxKeyFrameId());
  EXPECT_EQ(other.CreateNewMap()->Id(), MapId(8));
  try {
    other.RestoreMap(renumbered);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "Atlas: map 7 already exists");
  }
}

/// Build(data) must throw exactly `message`.
void ExpectBuildError(const MapData& data, const std::string& message) {
  try {
    MapBuilder::Build(data, std::make_shared<IdSource>());
    ADD_FAILURE() << "no error, expected: " << message;
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST_F(MapBuilderTest, BadDataIsRejectedNamingTheProblem) {
  const MapData good = MapBuilder::Snapshot(*map_);
  ASSERT_NO_THROW(MapBuilder::Build(good, std::make_shared<IdSource>()));
  const std::string prefix = "MapData of map 0: ";
  const KeyFrameId k0 = good.keyframes[0].id, k1 = good.keyframes[1].id, k3 = good.keyframes[3].id;
  const std::string n0 = std::to_string(k0.value()), n1 = std::to_string(k1.value());
  auto with = [&](const std::function<void(MapData&)>& edit) {
    MapData data = good;
    edit(data);
    return data;
  };

  ExpectBuildError(with([](MapData& d) { d.keyframes.push_back(d.keyframes[1]); }), prefix + "duplicate keyframe " + n1);
  ExpectBuildError(with([](MapData& d) { d.root.reset(); }), prefix + "keyframes but no root");
  ExpectBuildError(with([](MapData& d) { d.root = KeyFrameId(77); }),
                   prefix + "the root names keyframe 77, which is not in the map");
  ExpectBuildError(with([](MapData& d) { d.keyframes[1].features = nullptr; }), prefix + "KeyFrame " + n1 + ": no features");
  ExpectBuildError(with([](MapData& d) { d.keyframes[1].R_virtual_real(0, 0) = 2; }),
                   prefix + "KeyFrame " + n1 + ": R_virtual_real is not a rotation");
  ExpectBuildError(with([](MapData& d) { d.keyframes[1].map_scale = 0; }),
                   prefix + "KeyFrame " + n1 + ": map scale must be finite and positive");

  const MapPointId p0 = good.points[0].id;
  const std::string np0 = std::to_string(p0.value());
  ExpectBuildError(with([](MapData& d) { d.points.push_back(d.points[0]); }), prefix + "duplicate map point " + np0);
  ExpectBuildError(with([](MapData& d) { d.points[0].reference_keyframe = KeyFrameId(77); }),
                   prefix + "map point " + np0 + "'s reference names keyframe 77, which is not in the map");
  ExpectBuildError(with([](MapData& d) { d.points[0].position_w.x() = std::nan(""); }),
                   prefix + "MapPoint " + np0 + ": position or normal is not finite");

  const ObservationData& obs = good.observations[0];
  const std::string where = "observation of map point " + std::to_string(obs.point.value()) + " by keyframe " +
                            std::to_string(obs.keyframe.value());
  ExpectBuildError(with([](MapData& d) { d.observations[0].index = kKeypoints; }),
                   prefix + "the " + where + " is at keypoint " + std::to_string(kKeypoints) + " of " +
                       std::to_string(kKeypoints));
  ExpectBuildError(with([](MapData& d) { d.observations[0].point = MapPointId(9999); }),
                   prefix + "an observation of map point 9999 by keyframe " + std::to_string(obs.keyframe.value()) +
                       " names a point that is not in the map");
  ExpectBuildError(with([](MapData& d) { d.observations.push_back(d.observations[0]); }),
                   prefix + "keypoint " + std::to_string(obs.index) + " of keyframe " +
                       std::to_string(obs.keyframe.value()) + " sees two points");
  ExpectBuildError(with([](MapData& d) {
                     ObservationData twice = d.observations[0];
                     twice.index = kKeypoints - 1;
                     d.observations.push_back(twice);
                   }),
                   prefix + "the " + where + " appears twice");

  ExpectBuildError(with([&](MapData& d) { d.covisibility.push_back({k0, k0, 5}); }),
                   prefix + "a covisibility edge keyframe " + n0 + " -> keyframe " + n0 + " to itself");
  ExpectBuildError(with([](MapData& d) { d.covisibility[0].weight = 0; }),
                   prefix + "the covisibility edge keyframe " + std::to_string(good.covisibility[0].keyframe.value()) +
                       " -> keyframe " + std::to_string(good.covisibility[0].other.value()) + " has weight 0 (< 1)");
  ExpectBuildError(with([](MapData& d) { d.covisibility.push_back(d.covisibility[0]); }),
                   prefix + "the covisibility edge keyframe " + std::to_string(good.covisibility[0].keyframe.value()) +
                       " -> keyframe " + std::to_string(good.covisibility[0].other.value()) + " appears twice");

  ExpectBuildError(with([&](MapData& d) { d.spanning_tree.push_back({k0, k1}); }),
                   prefix + "the root has a parent (spanning-tree edge keyframe " + n0 + " -> keyframe " + n1 + ")");
  ExpectBuildError(with([&](MapData& d) { d.spanning_tree.push_back({k3, k0}); }),
                   prefix + "keyframe " + std::to_string(k3.value()) + " has two parents");
  {
    // k1 <-> k3 under each other, cut off from the root.
    MapData cycle = with([&](MapData& d) {
      d.spanning_tree.clear();
      d.spanning_tree.push_back({k1, k3});
      d.spanning_tree.push_back({k3, k1});
    });
    const long holders = good.keyframes[1].features.use_count();
    ExpectBuildError(cycle, prefix + "the spanning tree has a cycle through keyframe " + n1);
    // Nothing of the failed build survives (parents are held strongly: a
    // linked cycle would keep both keyframes, and their features, alive).
    EXPECT_EQ(good.keyframes[1].features.use_count(), holders);
  }
  ExpectBuildError(with([&](MapData& d) { d.loop_edges.push_back({k1, k1}); }),
                   prefix + "a loop edge keyframe " + n1 + " -> keyframe " + n1 + " to itself");

  const std::string ne = std::to_string(good.erased_keyframes[0].id.value());
  ExpectBuildError(with([&](MapData& d) { d.erased_keyframes[0].id = k1; }),
                   prefix + "erased keyframe " + n1 + " is also a live keyframe");
  ExpectBuildError(with([](MapData& d) { d.erased_keyframes.push_back(d.erased_keyframes[0]); }),
                   prefix + "duplicate erased keyframe " + ne);
  ExpectBuildError(with([](MapData& d) { d.erased_keyframes[0].parent_map_scale = -1; }),
                   prefix + "erased keyframe " + ne + ": map scales must be finite and positive");
  ExpectBuildError(with([](MapData& d) {
                     for (ErasedKeyFrame& record : d.erased_keyframes) record.parent = KeyFrameId(88);
                   }),
                   prefix + "erased keyframe " + ne + "'s parent keyframe 88 is neither live nor erased");
  ExpectBuildError(with([](MapData& d) {
                     d.erased_keyframes[0].parent = d.erased_keyframes[1].id;
                     d.erased_keyframes[1].parent = d.erased_keyframes[0].id;
                   }),
                   prefix + "erased keyframes form a cycle through keyframe " + ne);
}

TEST(MapBuilderEmpty, AnEmptyMapRoundTrips) {
  Atlas atlas;
  const MapData data = MapBuilder::Snapshot(*atlas.ActiveMap());
  EXPECT_FALSE(data.root);
  const auto rebuilt = MapBuilder::Build(data, std::make_shared<IdSource>());
  EXPECT_EQ(rebuilt->NumKeyFrames(), 0u);
  EXPECT_TRUE(test::MapDataEqual(MapBuilder::Snapshot(*rebuilt), data));
  EXPECT_THROW(MapBuilder::Build(data, nullptr), Error);
}

}  // namespace
}  // namespace fwslam
