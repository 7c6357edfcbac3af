// Erased keyframes: the Map's records resolve a pose exactly (==) as the
// erased KeyFrame objects do while someone holds them, and keep doing so once
// the objects are freed.

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "fwslam/core/error.h"
#include "fwslam/map/atlas.h"
#include "fwslam/map/map.h"
#include "fwslam/map/map_builder.h"
#include "map_test_helpers.h"

namespace fwslam {
namespace {

constexpr int kKeyFrames = 6;
constexpr size_t kKeypoints = 200;

/// Six keyframes, each sharing 20 points with the next and 16 with the one
/// after, so that UpdateConnections(15) hangs them in a chain 0 <- 1 <- ... <- 5.
class ErasedKeyFrames : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int i = 0; i < kKeyFrames; ++i) {
      const Frame frame = test::MakeGridFrame(static_cast<uint64_t>(i), kKeypoints,
                                              test::CameraPose(Vec3(0.3 * i, 0.01 * i * i, 0.05 * i),
                                                               Vec3(0.02 * i, -0.01 * i, 0.03)),
                                              rng_);
      keyframes_[i] = map_->CreateKeyFrame(frame);
      weak_[i] = keyframes_[i];
      ids_[i] = keyframes_[i]->Id();
    }
    for (int i = 0; i + 1 < kKeyFrames; ++i) AddPoints(20, i, i + 1);
    for (int i = 0; i + 2 < kKeyFrames; ++i) AddPoints(16, i, i + 2);
    for (auto& [i, keyframe] : keyframes_) keyframe->UpdateConnections(15);
    for (int i = 1; i < kKeyFrames; ++i) ASSERT_EQ(keyframes_[i]->GetParent(), keyframes_[i - 1]);
  }

  void AddPoints(int count, int a, int b) {
    for (int c = 0; c < count; ++c) {
      const auto point = map_->CreateMapPoint(Vec3(0.1 * c, 0.2 * a, 5), keyframes_[a]);
      map_->AddObservation(keyframes_[a], next_index_[a]++, point);
      map_->AddObservation(keyframes_[b], next_index_[b]++, point);
    }
  }

  KeyFrameId Id(int i) const { return ids_.at(i); }

  void Erase(int i) {
    ASSERT_TRUE(map_->EraseKeyFrame(ids_[i]));
    erased_[i] = keyframes_.at(i);
    keyframes_.erase(i);
  }

  /// Every keyframe, live or erased (held), resolves exactly as its object says.
  void ExpectResolutionMatchesTheObjects() {
    std::map<int, std::shared_ptr<KeyFrame>> all = keyframes_;
    all.insert(erased_.begin(), erased_.end());
    const KeyFrameOffset offset{MakeSE3(Quat(Eigen::AngleAxisd(0.1, Vec3::UnitX())), Vec3(0.4, -0.2, 1.5)), 0.9};
    for (const auto& [i, keyframe] : all) {
      SCOPED_TRACE("keyframe " + std::to_string(i));
      const std::optional<KeyFramePoseAndScale> resolved = map_->ResolveKeyFrame(keyframe->Id());
      ASSERT_TRUE(resolved);
      EXPECT_EQ(resolved->T_c_w.matrix(), keyframe->T_c_w().matrix());
      EXPECT_EQ(resolved->map_scale, keyframe->MapScale());
      EXPECT_EQ(offset.Apply(*resolved).matrix(), offset.Apply(*keyframe).matrix());
      EXPECT_EQ(offset.ScaleChange(*resolved), offset.ScaleChange(*keyframe));
      const SE3 T_camera_w = MakeSE3(Quat(Eigen::AngleAxisd(0.2, Vec3::UnitY())), Vec3(1, 2, 3));
      const KeyFrameOffset measured = KeyFrameOffset::Measure(T_camera_w, *resolved);
      const KeyFrameOffset measured_on_object = KeyFrameOffset::Measure(T_camera_w, *keyframe);
      EXPECT_EQ(measured.T_c_ref.matrix(), measured_on_object.T_c_ref.matrix());
      EXPECT_EQ(measured.map_scale, measured_on_object.map_scale);
    }
  }

  /// A correction of live keyframe i: a new pose and a rescale, as CorrectLoop makes them.
  void Correct(int i, double angle, double scale_factor) {
    const std::shared_ptr<KeyFrame>& keyframe = keyframes_.at(i);
    keyframe->SetPose(MakeSE3(Quat(Eigen::AngleAxisd(angle, Vec3(1, 2, 3).normalized())),
                              keyframe->T_c_w().translation() * 1.1 + Vec3(0.3, -0.1, 0.2)));
    keyframe->RescaleMap(scale_factor);
  }

  std::mt19937 rng_{21};
  Atlas atlas_;
  std::shared_ptr<Map> map_ = atlas_.ActiveMap();
  std::map<int, std::shared_ptr<KeyFrame>> keyframes_;  ///< Live.
  std::map<int, std::shared_ptr<KeyFrame>> erased_;     ///< Erased, still held.
  std::map<int, std::weak_ptr<KeyFrame>> weak_;         ///< All, taken before any erasure.
  std::map<int, KeyFrameId> ids_;
  std::map<int, size_t> next_index_;
};

TEST_F(ErasedKeyFrames, ResolutionEqualsTheErasedObjectsThroughAChainOfErasures) {
  ExpectResolutionMatchesTheObjects();

  // kf2 goes while its parent kf1 lives (rescaled before, so that "then" is
  // not 1 and the order of the scale arithmetic shows); kf3 moves under kf1.
  Correct(1, 0.15, 1.7);
  const SE3 T_2_w = keyframes_[2]->T_c_w();
  const SE3 T_w_1 = keyframes_[1]->T_w_c();
  const double scale_1_then = keyframes_[1]->MapScale();
  Erase(2);
  EXPECT_EQ(keyframes_[3]->GetParent(), keyframes_[1]);
  Correct(1, 0.2, 1.3);
  ExpectResolutionMatchesTheObjects();
  // The arithmetic spelt out once: T_c_parent frozen at erasure, its
  // translation times the parent's scale now over then, on the parent's pose.
  SE3 T_2_1 = T_2_w * T_w_1;
  T_2_1.translation() *= keyframes_[1]->MapScale() / scale_1_then;
  EXPECT_EQ(map_->ResolveKeyFrame(Id(2))->T_c_w.matrix(), (T_2_1 * keyframes_[1]->T_c_w()).matrix());
  EXPECT_EQ(map_->ResolveKeyFrame(Id(2))->map_scale, 1.0 * keyframes_[1]->MapScale() / scale_1_then);

  Erase(3);  // A child erased after its (original) parent: its record names kf1.
  ExpectResolutionMatchesTheObjects();
  Erase(5);  // A leaf, whose parent kf4 is erased next (a parent after its child).
  Correct(4, -0.1, 0.8);
  Correct(0, 0.05, 1.1);
  ExpectResolutionMatchesTheObjects();
  Erase(4);
  Correct(1, 0.3, 0.6);
  ExpectResolutionMatchesTheObjects();
  Erase(1);  // Now kf5 -> kf4 -> kf1 -> kf0 and kf2, kf3 -> kf1 -> kf0.
  EXPECT_EQ(map_->NumKeyFrames(), 1u);
  EXPECT_EQ(map_->NumErasedKeyFrames(), 5u);
  const KeyFramePoseAndScale before = *map_->ResolveKeyFrame(Id(5));
  Correct(0, -0.4, 2.5);
  ExpectResolutionMatchesTheObjects();
  // The erased chain did follow the correction.
  EXPECT_NE(map_->ResolveKeyFrame(Id(5))->T_c_w.matrix(), before.T_c_w.matrix());
  EXPECT_EQ(map_->ResolveKeyFrame(Id(5))->map_scale, erased_[5]->MapScale());
  EXPECT_NE(map_->ResolveKeyFrame(Id(5))->map_scale, before.map_scale);

  EXPECT_FALSE(map_->ResolveKeyFrame(KeyFrameId(1000)));  // Never in this map.
}

TEST_F(ErasedKeyFrames, FreedOnceReleasedAndStillResolved) {
  Erase(3);
  Correct(2, 0.1, 1.2);
  Correct(1, 0.1, 1.3);  // kf2's record then holds a parent scale other than 1.
  Erase(2);
  Erase(5);
  Correct(1, -0.2, 0.7);
  std::map<int, KeyFramePoseAndScale> expected;
  for (const auto& [i, keyframe] : erased_) expected[i] = keyframe->PoseAndScale();

  erased_.clear();  // Nothing outside the map holds them now.
  for (int i : {2, 3, 5}) EXPECT_TRUE(weak_[i].expired()) << "keyframe " << i;
  for (int i : {0, 1, 4}) EXPECT_FALSE(weak_[i].expired()) << "keyframe " << i;
  for (const auto& [i, pose] : expected) {
    const std::optional<KeyFramePoseAndScale> resolved = map_->ResolveKeyFrame(Id(i));
    ASSERT_TRUE(resolved);
    EXPECT_EQ(resolved->T_c_w.matrix(), pose.T_c_w.matrix());
    EXPECT_EQ(resolved->map_scale, pose.map_scale);
  }

  // A later correction still moves them, as their records say.
  Correct(1, 0.25, 1.4);
  std::map<KeyFrameId, ErasedKeyFrame> records;
  for (const ErasedKeyFrame& record : MapBuilder::Snapshot(*map_).erased_keyframes) records[record.id] = record;
  ASSERT_EQ(records.size(), 3u);
  const ErasedKeyFrame& record_2 = records.at(Id(2));
  EXPECT_EQ(record_2.parent, Id(1));
  SE3 T_2_1 = record_2.T_c_parent;
  T_2_1.translation() *= keyframes_[1]->MapScale() / record_2.parent_map_scale;
  EXPECT_EQ(map_->ResolveKeyFrame(Id(2))->T_c_w.matrix(), (T_2_1 * keyframes_[1]->T_c_w()).matrix());
  EXPECT_EQ(records.at(Id(3)).parent, Id(2));  // Erased before its parent.
  EXPECT_EQ(map_->ResolveKeyFrame(Id(3))->T_c_w.matrix(),
            records.at(Id(3)).Follow(*map_->ResolveKeyFrame(Id(2))).T_c_w.matrix());

  // Clear drops the records with everything else.
  map_->Clear();
  EXPECT_EQ(map_->NumErasedKeyFrames(), 0u);
  EXPECT_FALSE(map_->ResolveKeyFrame(Id(2)));
}

TEST_F(ErasedKeyFrames, AnErasedKeyFrameIsNeverReparented) {
  const std::shared_ptr<KeyFrame> keyframe = keyframes_[2];
  Erase(2);
  EXPECT_FALSE(keyframes_[1]->HasChild(keyframe->Id()));
  try {
    keyframe->ChangeParent(keyframes_[0]);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "KeyFrame " + std::to_string(keyframe->Id().value()) +
                                         ": erased, its parent is frozen");
  }
  EXPECT_EQ(keyframe->GetParent(), keyframes_[1]);
  // Its own scale is frozen too: it only follows the parent's.
  const double scale = keyframe->MapScale();
  keyframe->RescaleMap(3.0);
  EXPECT_EQ(keyframe->MapScale(), scale);
  // An erased id cannot come back into the map.
  EXPECT_THROW(map_->AddKeyFrame(keyframe), Error);
}

}  // namespace
}  // namespace fwslam
