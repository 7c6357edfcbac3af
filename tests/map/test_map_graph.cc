#include <gtest/gtest.h>

#include <random>

#include "fwslam/core/error.h"
#include "fwslam/geometry/sim3.h"
#include "fwslam/map/atlas.h"
#include "fwslam/map/map.h"
#include "map_test_helpers.h"

namespace fwslam {
namespace {

using Weights = std::vector<std::pair<KeyFrameId, int>>;

/// A map with `n` keyframes (100 keypoints each) and a helper that adds points
/// seen by a given set of keyframes, each at the keyframe's next free keypoint.
class GraphFixture : public ::testing::Test {
 protected:
  void MakeKeyFrames(int n) {
    for (int i = 0; i < n; ++i) {
      const Frame frame = test::MakeGridFrame(static_cast<uint64_t>(i), kKeypoints,
                                              test::CameraPose(Vec3(0.1 * i, 0, 0)), rng_);
      keyframes_.push_back(map_->CreateKeyFrame(frame));
      next_index_.push_back(0);
    }
  }
  std::vector<std::shared_ptr<MapPoint>> AddPoints(int count, const std::vector<int>& observers) {
    std::vector<std::shared_ptr<MapPoint>> points;
    for (int c = 0; c < count; ++c) {
      auto point = map_->CreateMapPoint(Vec3(0, 0, 5), keyframes_[static_cast<size_t>(observers[0])]);
      for (int k : observers) {
        map_->AddObservation(keyframes_[static_cast<size_t>(k)], next_index_[static_cast<size_t>(k)]++, point);
      }
      points.push_back(point);
    }
    return points;
  }
  KeyFrameId Id(int k) const { return keyframes_[static_cast<size_t>(k)]->Id(); }
  void UpdateAll(int min_shared) {
    for (auto& keyframe : keyframes_) keyframe->UpdateConnections(min_shared);
  }

  static constexpr size_t kKeypoints = 100;
  std::mt19937 rng_{11};
  Atlas atlas_;
  std::shared_ptr<Map> map_ = atlas_.ActiveMap();
  std::vector<std::shared_ptr<KeyFrame>> keyframes_;
  std::vector<size_t> next_index_;
};

TEST_F(GraphFixture, CovisibilityWeightsAndSpanningTreeAreExact) {
  MakeKeyFrames(4);
  AddPoints(20, {0, 1, 2});
  const auto only_01 = AddPoints(5, {0, 1});
  AddPoints(2, {1, 2});
  AddPoints(16, {2, 3});
  AddPoints(3, {1, 3});
  UpdateAll(15);
  // w01 = 20 + 5, w02 = 20, w12 = 20 + 2, w23 = 16, w13 = 3 (below 15: dropped).
  EXPECT_EQ(keyframes_[0]->GetConnectionWeights(), (Weights{{Id(1), 25}, {Id(2), 20}}));
  EXPECT_EQ(keyframes_[1]->GetConnectionWeights(), (Weights{{Id(0), 25}, {Id(2), 22}}));
  EXPECT_EQ(keyframes_[2]->GetConnectionWeights(), (Weights{{Id(1), 22}, {Id(0), 20}, {Id(3), 16}}));
  EXPECT_EQ(keyframes_[3]->GetConnectionWeights(), (Weights{{Id(2), 16}}));
  EXPECT_EQ(keyframes_[1]->GetWeight(Id(3)), 0);
  EXPECT_EQ(keyframes_[2]->GetBestCovisibles(2),
            (std::vector<std::shared_ptr<KeyFrame>>{keyframes_[1], keyframes_[0]}));
  EXPECT_EQ(keyframes_[2]->GetCovisiblesWithWeight(20).size(), 2u);

  // Spanning tree: each keyframe hangs under its best older covisible.
  EXPECT_EQ(keyframes_[0]->GetParent(), nullptr);
  EXPECT_EQ(keyframes_[1]->GetParent(), keyframes_[0]);
  EXPECT_EQ(keyframes_[2]->GetParent(), keyframes_[1]);
  EXPECT_EQ(keyframes_[3]->GetParent(), keyframes_[2]);
  EXPECT_EQ(keyframes_[1]->GetChildren(), (std::vector<std::shared_ptr<KeyFrame>>{keyframes_[2]}));
  EXPECT_EQ(map_->RootKeyFrame(), keyframes_[0]);

  // With a threshold nobody reaches, each keyframe keeps its single best edge.
  keyframes_[3]->UpdateConnections(100);
  EXPECT_EQ(keyframes_[3]->GetConnectionWeights(), (Weights{{Id(2), 16}}));

  // Losing shared points lowers the weight at both ends once recounted.
  for (size_t i = 0; i < 5; ++i) map_->EraseObservation(keyframes_[1], 20 + i);
  for (const auto& point : only_01) EXPECT_TRUE(point->IsBad());  // Left with one view.
  keyframes_[1]->UpdateConnections(15);
  EXPECT_EQ(keyframes_[0]->GetWeight(Id(1)), 20);
  EXPECT_EQ(keyframes_[1]->GetWeight(Id(0)), 20);
}

TEST_F(GraphFixture, ErasingAKeyFrameUpdatesCovisibilityReparentsAndFrees) {
  MakeKeyFrames(4);
  const auto shared_by_three = AddPoints(20, {0, 1, 2});
  const auto only_01 = AddPoints(5, {0, 1});
  AddPoints(2, {1, 2});
  AddPoints(16, {2, 3});
  AddPoints(3, {1, 3});
  UpdateAll(15);
  ASSERT_EQ(map_->NumMapPoints(), 46u);

  const std::weak_ptr<KeyFrame> erased = keyframes_[1];
  const std::weak_ptr<MapPoint> orphan = only_01[0];
  EXPECT_FALSE(map_->EraseKeyFrame(Id(0)));  // The root stays.
  keyframes_[1]->SetProtected(true);
  EXPECT_FALSE(map_->EraseKeyFrame(Id(1)));
  keyframes_[1]->SetProtected(false);
  EXPECT_TRUE(map_->EraseKeyFrame(Id(1)));
  EXPECT_FALSE(map_->HasKeyFrame(Id(1)));
  EXPECT_TRUE(keyframes_[1]->IsBad());

  // Covisibility: every edge to the erased keyframe is gone at the other end.
  EXPECT_EQ(keyframes_[0]->GetConnectionWeights(), (Weights{{Id(2), 20}}));
  EXPECT_EQ(keyframes_[2]->GetConnectionWeights(), (Weights{{Id(0), 20}, {Id(3), 16}}));
  // Points seen only by kf0 and kf1, kf1 and kf2, kf1 and kf3 lost their second view.
  EXPECT_EQ(map_->NumMapPoints(), 46u - 10u);
  // Spanning tree: kf2 moves under kf0 (its best connection among candidates).
  EXPECT_EQ(keyframes_[2]->GetParent(), keyframes_[0]);
  EXPECT_EQ(keyframes_[0]->GetChildren(), (std::vector<std::shared_ptr<KeyFrame>>{keyframes_[2]}));

  keyframes_.erase(keyframes_.begin() + 1);
  EXPECT_TRUE(erased.expired());
  EXPECT_FALSE(orphan.expired());  // Still held by `only_01`...
  const MapPointId orphan_id = only_01[0]->Id();
  EXPECT_TRUE(only_01[0]->IsBad());
  EXPECT_FALSE(map_->HasMapPoint(orphan_id));
  const_cast<std::vector<std::shared_ptr<MapPoint>>&>(only_01).clear();
  EXPECT_TRUE(orphan.expired());  // ...and freed once released.
  for (const auto& point : shared_by_three) {
    EXPECT_FALSE(point->IsBad());
    EXPECT_EQ(point->NumObservations(), 2u);
  }
}

TEST_F(GraphFixture, ReparentingFollowsCovisibilityAmongSiblings) {
  MakeKeyFrames(5);
  AddPoints(30, {1, 2});
  AddPoints(20, {0, 2});
  AddPoints(25, {1, 3});
  AddPoints(18, {2, 3});
  AddPoints(20, {0, 1});
  AddPoints(15, {1, 4});  // kf4 shares points with kf1 only.
  UpdateAll(15);
  ASSERT_EQ(keyframes_[2]->GetParent(), keyframes_[1]);
  ASSERT_EQ(keyframes_[3]->GetParent(), keyframes_[1]);
  ASSERT_EQ(keyframes_[4]->GetParent(), keyframes_[1]);
  ASSERT_TRUE(map_->EraseKeyFrame(Id(1)));
  EXPECT_EQ(keyframes_[2]->GetParent(), keyframes_[0]);  // w02 = 20.
  EXPECT_EQ(keyframes_[3]->GetParent(), keyframes_[2]);  // No edge to kf0; w23 = 18.
  EXPECT_EQ(keyframes_[4]->GetParent(), keyframes_[0]);  // No candidate edge: the parent.
  EXPECT_EQ(keyframes_[0]->GetChildren(),
            (std::vector<std::shared_ptr<KeyFrame>>{keyframes_[2], keyframes_[4]}));
  EXPECT_EQ(keyframes_[2]->GetChildren(), (std::vector<std::shared_ptr<KeyFrame>>{keyframes_[3]}));
  EXPECT_TRUE(keyframes_[1]->GetChildren().empty());
}

TEST_F(GraphFixture, ErasedKeyFramePoseFollowsItsParent) {
  MakeKeyFrames(2);
  AddPoints(20, {0, 1});
  UpdateAll(15);
  const SE3 T_1_w = keyframes_[1]->T_c_w();
  const SE3 T_0_w = keyframes_[0]->T_c_w();
  ASSERT_TRUE(map_->EraseKeyFrame(Id(1)));
  // A later correction moves the parent; the erased keyframe moves rigidly with it.
  const SE3 T_0_w_corrected = MakeSE3(Quat(Eigen::AngleAxisd(0.2, Vec3::UnitY())), Vec3(1, 2, 3));
  keyframes_[0]->SetPose(T_0_w_corrected);
  const SE3 expected = T_1_w * T_0_w.inverse() * T_0_w_corrected;
  EXPECT_LT((keyframes_[1]->T_c_w().matrix() - expected.matrix()).norm(), 1e-12);
}

// A loop correction that rescales the map by a Sim(3) around a keyframe: the
// points move by S_new_old, the keyframe takes S_after.ToSE3() and its map
// scale the change of depths. An offset measured before must land where the
// same Sim(3) puts that camera; so must an erased child's pose.
TEST_F(GraphFixture, OffsetsAndErasedKeyFramesFollowARescaledMap) {
  MakeKeyFrames(2);
  AddPoints(20, {0, 1});
  UpdateAll(15);
  ASSERT_EQ(keyframes_[1]->GetParent(), keyframes_[0]);
  const SE3 T_1_w = keyframes_[1]->T_c_w();
  ASSERT_TRUE(map_->EraseKeyFrame(Id(1)));
  const std::shared_ptr<KeyFrame>& keyframe = keyframes_[0];
  const SE3 T_frame_w = MakeSE3(Quat(Eigen::AngleAxisd(0.1, Vec3::UnitX())), Vec3(0.4, -0.2, 1.5));
  const KeyFrameOffset offset = KeyFrameOffset::Measure(T_frame_w, *keyframe);
  EXPECT_LT((offset.Apply(*keyframe).matrix() - T_frame_w.matrix()).norm(), 1e-12);

  // Two corrections in a row, as CorrectLoop makes them (propagation, then the graph).
  const Sim3 before(keyframe->T_c_w());
  const Sim3 middle(Mat3(Eigen::AngleAxisd(0.3, Vec3::UnitZ())), Vec3(1, -2, 0.5), 1.25);
  const Sim3 after(Mat3(Eigen::AngleAxisd(0.35, Vec3::UnitZ())), Vec3(0.9, -2.1, 0.6), 0.8);
  keyframe->SetPose(middle.ToSE3());
  keyframe->RescaleMap(before.scale() / middle.scale());
  keyframe->SetPose(after.ToSE3());
  keyframe->RescaleMap(middle.scale() / after.scale());
  EXPECT_NEAR(keyframe->MapScale(), 1.0 / 0.8, 1e-12);

  // Where the world similarity S_new_old = after^-1 * before takes each camera.
  const Sim3 S_new_old = after.inverse() * before;
  auto expected_pose = [&](const SE3& T_c_w_old) {
    const Vec3 centre = S_new_old * T_c_w_old.inverse().translation();
    const Mat3 R_c_w = T_c_w_old.linear() * before.rotation().transpose() * after.rotation();
    SE3 T = SE3::Identity();
    T.linear() = R_c_w;
    T.translation() = -R_c_w * centre;
    return T;
  };
  EXPECT_LT((offset.Apply(*keyframe).matrix() - expected_pose(T_frame_w).matrix()).norm(), 1e-9);
  EXPECT_NEAR(offset.ScaleChange(*keyframe), 1.0 / 0.8, 1e-12);
  EXPECT_LT((keyframes_[1]->T_c_w().matrix() - expected_pose(T_1_w).matrix()).norm(), 1e-9);
  EXPECT_NEAR(keyframes_[1]->MapScale(), 1.0 / 0.8, 1e-12);
  // An erased keyframe's own scale is frozen: it follows its parent only.
  keyframes_[1]->RescaleMap(3.0);
  EXPECT_NEAR(keyframes_[1]->MapScale(), 1.0 / 0.8, 1e-12);
}

TEST_F(GraphFixture, ObservationsStayConsistentOnBothSides) {
  MakeKeyFrames(2);
  auto p = AddPoints(1, {0, 1})[0];  // kf0 index 0, kf1 index 0.
  auto q = map_->CreateMapPoint(Vec3(1, 0, 5), keyframes_[0]);
  map_->AddObservation(keyframes_[0], 7, q);
  map_->AddObservation(keyframes_[1], 7, q);
  // Moving p inside kf0 frees its old slot.
  map_->AddObservation(keyframes_[0], 3, p);
  EXPECT_EQ(keyframes_[0]->GetMapPoint(0), nullptr);
  EXPECT_EQ(p->IndexIn(Id(0)), std::optional<size_t>(3));
  // Overwriting q's slot in kf1 takes away q's observation there; q, left with
  // one view, is erased.
  map_->AddObservation(keyframes_[1], 7, p);
  EXPECT_EQ(p->IndexIn(Id(1)), std::optional<size_t>(7));
  EXPECT_EQ(keyframes_[1]->GetMapPoint(0), nullptr);
  EXPECT_TRUE(q->IsBad());
  EXPECT_EQ(keyframes_[0]->GetMapPoint(7), nullptr);
  EXPECT_EQ(map_->NumMapPoints(), 1u);
  EXPECT_THROW(map_->AddObservation(keyframes_[0], kKeypoints, p), Error);
}

TEST_F(GraphFixture, ReplaceMergesObservationsAndFreesTheOldPoint) {
  MakeKeyFrames(3);
  auto old_point = map_->CreateMapPoint(Vec3(0, 0, 5), keyframes_[0]);
  auto new_point = map_->CreateMapPoint(Vec3(0, 0, 5), keyframes_[1]);
  map_->AddObservation(keyframes_[0], 3, old_point);
  map_->AddObservation(keyframes_[1], 3, old_point);
  map_->AddObservation(keyframes_[1], 5, new_point);
  map_->AddObservation(keyframes_[2], 5, new_point);
  old_point->IncreaseVisible(4);
  old_point->IncreaseFound(2);
  const std::weak_ptr<MapPoint> weak_old = old_point;
  map_->ReplaceMapPoint(old_point, new_point);

  EXPECT_TRUE(old_point->IsBad());
  EXPECT_EQ(old_point->ReplacedBy(), new_point);
  EXPECT_EQ(old_point->NumObservations(), 0u);
  EXPECT_EQ(new_point->NumObservations(), 3u);
  EXPECT_EQ(new_point->IndexIn(Id(0)), std::optional<size_t>(3));
  EXPECT_EQ(new_point->IndexIn(Id(1)), std::optional<size_t>(5));  // kf1 keeps its own match.
  EXPECT_EQ(keyframes_[0]->GetMapPoint(3), new_point);
  EXPECT_EQ(keyframes_[1]->GetMapPoint(3), nullptr);
  EXPECT_EQ(new_point->Visible(), 1 + 5);
  EXPECT_EQ(new_point->Found(), 1 + 3);
  EXPECT_FALSE(new_point->Descriptor().empty());
  EXPECT_EQ(map_->NumMapPoints(), 1u);
  old_point.reset();
  EXPECT_TRUE(weak_old.expired());
}

TEST(MapOwnership, ErasingAPointFreesItAndBadIdsThrow) {
  Atlas atlas;
  const auto map = atlas.ActiveMap();
  std::mt19937 rng(2);
  auto keyframe = map->CreateKeyFrame(test::MakeGridFrame(0, 10, SE3::Identity(), rng));
  std::weak_ptr<MapPoint> weak;
  MapPointId id;
  {
    auto point = map->CreateMapPoint(Vec3(0, 0, 4), keyframe);
    map->AddObservation(keyframe, 2, point);
    weak = point;
    id = point->Id();
  }
  EXPECT_FALSE(weak.expired());  // The map owns it.
  EXPECT_EQ(keyframe->GetMapPoint(2), weak.lock());
  map->EraseMapPoint(id);
  EXPECT_TRUE(weak.expired());
  EXPECT_EQ(keyframe->GetMapPoint(2), nullptr);
  try {
    map->GetMapPoint(id);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "Map 0: no map point " + std::to_string(id.value()));
  }
  try {
    map->GetKeyFrame(KeyFrameId(99));
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "Map 0: no keyframe 99");
  }
  Frame no_pose(FrameId(5), 0, test::MakeGridFrame(5, 3, SE3::Identity(), rng).SharedFeatures());
  try {
    map->CreateKeyFrame(no_pose);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "Map::CreateKeyFrame: frame 5 has no pose");
  }
  // Clear frees everything that nobody else holds.
  const std::weak_ptr<KeyFrame> weak_keyframe = keyframe;
  keyframe.reset();
  map->Clear();
  EXPECT_TRUE(weak_keyframe.expired());
  EXPECT_EQ(map->NumKeyFrames(), 0u);
}

TEST(MapKeyFrameInsertion, AddObservationsLinksTheFramesInliers) {
  Atlas atlas;
  const auto map = atlas.ActiveMap();
  std::mt19937 rng(8);
  const auto first = map->CreateKeyFrame(test::MakeGridFrame(0, 10, SE3::Identity(), rng));
  std::vector<std::shared_ptr<MapPoint>> points;
  for (size_t i = 0; i < 6; ++i) {
    points.push_back(map->CreateMapPoint(Vec3(0, 0, 1.0 + static_cast<double>(i)), first));
    map->AddObservation(first, i, points.back());
  }
  Frame frame = test::MakeGridFrame(1, 10, SE3::Identity(), rng);
  for (size_t i = 0; i < 6; ++i) frame.SetMapPoint(i, points[i]);
  frame.SetOutlier(2, true);
  map->EraseMapPoint(points[4]->Id());  // Culled meanwhile: the frame still holds it, bad.
  const auto keyframe = map->CreateKeyFrame(frame);
  EXPECT_EQ(map->AddObservations(keyframe, frame), 4);
  EXPECT_EQ(keyframe->GetMapPoint(2), nullptr);
  EXPECT_EQ(keyframe->GetMapPoint(4), nullptr);
  EXPECT_EQ(points[3]->IndexIn(keyframe->Id()), std::optional<size_t>(3));
  EXPECT_EQ(points[0]->NumObservations(), 2u);
  try {
    map->AddObservations(first, frame);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "Map::AddObservations: keyframe 0 was not made from frame 1");
  }
  // Depths of the first keyframe's live points: 1, 2, 3, 4, 6 (5 was erased).
  EXPECT_DOUBLE_EQ(first->SceneDepthQuantile(0.5), 3.0);
  EXPECT_DOUBLE_EQ(first->SceneDepthQuantile(0.0), 1.0);
  EXPECT_DOUBLE_EQ(first->SceneDepthQuantile(1.0), 6.0);
}

TEST(AtlasTest, MapsHaveUniqueIdsAndOneActive) {
  Atlas atlas;
  std::mt19937 rng(4);
  const auto first = atlas.ActiveMap();
  const auto a = first->CreateKeyFrame(test::MakeGridFrame(0, 5, SE3::Identity(), rng));
  const auto second = atlas.CreateNewMap();
  EXPECT_EQ(atlas.ActiveMap(), second);
  EXPECT_NE(first->Id(), second->Id());
  const auto b = second->CreateKeyFrame(test::MakeGridFrame(1, 5, SE3::Identity(), rng));
  EXPECT_NE(a->Id(), b->Id());  // Ids are unique across maps.
  EXPECT_EQ(second->RootKeyFrame(), b);
  EXPECT_EQ(atlas.NumMaps(), 2u);
  EXPECT_EQ(atlas.NumKeyFrames(), 2u);
  atlas.SetActiveMap(first->Id());
  EXPECT_EQ(atlas.ActiveMap(), first);
  try {
    atlas.EraseMap(first->Id());
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "Atlas: cannot erase the active map 0");
  }
  atlas.EraseMap(second->Id());
  EXPECT_EQ(atlas.NumMaps(), 1u);
  EXPECT_THROW(atlas.SetActiveMap(MapId(7)), Error);
}

// Map merging's hand-over: every keyframe, point and erasure record of the
// active map moves into the other map, which keeps its root and knows what it
// absorbed; the Atlas drops the empty map and makes the survivor active.
TEST(AtlasTest, MergedMapHandsEverythingToTheSurvivor) {
  Atlas atlas;
  std::mt19937 rng(5);
  const std::shared_ptr<Map> old_map = atlas.ActiveMap();
  const auto old_root = old_map->CreateKeyFrame(test::MakeGridFrame(0, 40, SE3::Identity(), rng));
  const std::shared_ptr<Map> current = atlas.CreateNewMap();
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  for (int i = 0; i < 3; ++i) {
    keyframes.push_back(current->CreateKeyFrame(
        test::MakeGridFrame(static_cast<uint64_t>(i + 1), 40, test::CameraPose(Vec3(0.1 * i, 0, 0)), rng)));
  }
  for (int p = 0; p < 20; ++p) {
    const auto point = current->CreateMapPoint(Vec3(0, 0, 5), keyframes[0]);
    for (size_t k = 0; k < keyframes.size(); ++k) current->AddObservation(keyframes[k], static_cast<size_t>(p), point);
  }
  for (const auto& keyframe : keyframes) keyframe->UpdateConnections(15);
  const SE3 T_2_w = keyframes[2]->T_c_w();
  ASSERT_TRUE(current->EraseKeyFrame(keyframes[2]->Id()));
  const size_t points = current->NumMapPoints();

  current->MergeInto(old_map);
  EXPECT_EQ(current->NumKeyFrames(), 0u);
  EXPECT_EQ(current->NumMapPoints(), 0u);
  EXPECT_EQ(current->MergedInto(), old_map);
  EXPECT_EQ(SurvivingMap(current), old_map);
  EXPECT_EQ(old_map->NumKeyFrames(), 3u);
  EXPECT_EQ(old_map->NumMapPoints(), points + 0u);
  EXPECT_EQ(old_map->RootKeyFrame(), old_root);
  EXPECT_TRUE(old_map->HasKeyFrame(keyframes[1]->Id()));
  EXPECT_TRUE(old_map->Absorbed(current->Id()));
  EXPECT_FALSE(old_map->Absorbed(old_map->Id()));
  // The erased keyframe's record came along: its pose still resolves.
  const std::optional<KeyFramePoseAndScale> erased = old_map->ResolveKeyFrame(keyframes[2]->Id());
  ASSERT_TRUE(erased);
  EXPECT_LT((erased->T_c_w.matrix() - T_2_w.matrix()).norm(), 1e-12);
  EXPECT_THROW(current->MergeInto(old_map), Error);  // Merged already.
  EXPECT_THROW(old_map->MergeInto(old_map), Error);

  try {
    atlas.RemoveMergedMap(old_map->Id(), current->Id());
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "Atlas: map 0 was not merged into map 1");
  }
  atlas.RemoveMergedMap(current->Id(), old_map->Id());
  EXPECT_EQ(atlas.ActiveMap(), old_map);
  EXPECT_EQ(atlas.NumMaps(), 1u);
  // A map merged into the survivor later brings what it absorbed along.
  const std::shared_ptr<Map> third = atlas.CreateNewMap();
  old_map->MergeInto(third);
  EXPECT_EQ(third->AbsorbedMaps(), (std::vector<MapId>{old_map->Id(), current->Id()}));
  EXPECT_EQ(SurvivingMap(current), third);
}

}  // namespace
}  // namespace fwslam
