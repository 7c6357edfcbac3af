#include <gtest/gtest.h>

#include <atomic>
#include <random>
#include <thread>

#include "fwslam/map/atlas.h"
#include "map_test_helpers.h"

namespace fwslam {
namespace {

// One writer (LocalMapping-like: poses, positions, observations, erasures,
// connections) and two readers (Tracking-like) share a map. Run under
// -DFWSLAM_SANITIZE=thread to check the locking; the asserts check invariants.
TEST(MapConcurrency, WriterAndReadersShareTheMap) {
  Atlas atlas;
  const auto map = atlas.ActiveMap();
  std::mt19937 rng(21);
  constexpr int kKeyFrames = 6;
  constexpr size_t kKeypoints = 200;
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  for (int k = 0; k < kKeyFrames; ++k) {
    keyframes.push_back(map->CreateKeyFrame(
        test::MakeGridFrame(static_cast<uint64_t>(k), kKeypoints, test::CameraPose(Vec3(0.2 * k, 0, 0)), rng)));
  }
  for (size_t i = 0; i < kKeypoints; ++i) {
    auto point = map->CreateMapPoint(Vec3(0, 0, 5), keyframes[0]);
    for (const auto& keyframe : keyframes) map->AddObservation(keyframe, i, point);
  }
  for (const auto& keyframe : keyframes) keyframe->UpdateConnections(15);

  constexpr int kIterations = 200;  // One erasure each: index `it` of keyframe 1 + it % 5.
  std::atomic<bool> done{false};
  std::thread writer([&] {
    std::mt19937 wrng(1);
    for (int it = 0; it < kIterations; ++it) {
      const auto& keyframe = keyframes[static_cast<size_t>(1 + it % (kKeyFrames - 1))];
      std::lock_guard<std::mutex> update(map->UpdateMutex());
      keyframe->SetPose(test::CameraPose(Vec3(0.001 * it, 0, 0)));
      const size_t index = static_cast<size_t>(it) % kKeypoints;
      if (auto point = keyframe->GetMapPoint(index)) {
        point->SetPosition(Vec3(0, 0, 5 + 0.001 * it));
        point->UpdateNormalAndDepth();
        point->ComputeDistinctiveDescriptor();
        map->EraseObservation(keyframe, index);
      }
      keyframe->UpdateConnections(15);
    }
    done = true;
  });
  auto reader = [&] {
    int reads = 0;
    while (!done || reads < 10) {
      for (const auto& keyframe : map->GetAllKeyFrames()) {
        const SE3 T_c_w = keyframe->T_c_w();
        EXPECT_NEAR(T_c_w.linear().determinant(), 1.0, 1e-9);
        for (const auto& point : keyframe->GetMapPoints()) {
          EXPECT_GT(point->Position().z(), 4.0);
          (void)point->Normal();
          (void)point->Descriptor();
          (void)point->Observations();
        }
        for (const auto& covisible : keyframe->GetCovisibles()) EXPECT_NE(covisible, keyframe);
        (void)keyframe->GetParent();
      }
      ++reads;
    }
  };
  std::thread reader1(reader), reader2(reader);
  writer.join();
  reader1.join();
  reader2.join();
  // Each of the 200 erasures removed one observation from a 6-view point.
  size_t observations = 0;
  for (const auto& point : map->GetAllMapPoints()) observations += point->NumObservations();
  EXPECT_EQ(observations, kKeypoints * kKeyFrames - kIterations);
}

// Structural edits (LocalMapping-like: new keyframes and points, duplicate
// replacement, keyframe culling) and a LoopClosing-like pose writer run while
// a Tracking-like reader walks the graph. Under ThreadSanitizer this checks
// the lock order; the asserts check that the graph stays consistent.
TEST(MapConcurrency, StructuralEditsWhileReading) {
  Atlas atlas;
  const auto map = atlas.ActiveMap();
  std::mt19937 rng(33);
  constexpr size_t kKeypoints = 120;
  constexpr int kNewKeyFrames = 40;
  auto add_keyframe = [&](int k, std::mt19937& r) {
    auto keyframe = map->CreateKeyFrame(
        test::MakeGridFrame(static_cast<uint64_t>(k), kKeypoints, test::CameraPose(Vec3(0.1 * k, 0, 0)), r));
    return keyframe;
  };
  std::vector<std::shared_ptr<KeyFrame>> keyframes{add_keyframe(0, rng), add_keyframe(1, rng)};
  for (size_t i = 0; i < kKeypoints; ++i) {
    auto point = map->CreateMapPoint(Vec3(0, 0, 5), keyframes[0]);
    map->AddObservation(keyframes[0], i, point);
    map->AddObservation(keyframes[1], i, point);
  }
  keyframes[0]->UpdateConnections(15);
  keyframes[1]->UpdateConnections(15);

  std::atomic<bool> done{false};
  std::thread mapper([&] {
    std::mt19937 r(2);
    for (int k = 2; k < 2 + kNewKeyFrames; ++k) {
      auto keyframe = add_keyframe(k, r);
      const auto previous = keyframes.back();
      // Half the keypoints continue the previous keyframe's points, the rest are new.
      for (size_t i = 0; i < kKeypoints; ++i) {
        std::shared_ptr<MapPoint> point = i % 2 == 0 ? previous->GetMapPoint(i) : nullptr;
        if (!point) {
          point = map->CreateMapPoint(Vec3(0.1 * k, 0, 5), previous);
          map->AddObservation(previous, i, point);
        }
        map->AddObservation(keyframe, i, point);
        point->ComputeDistinctiveDescriptor();
        point->UpdateNormalAndDepth();
      }
      keyframe->UpdateConnections(15);
      // Fuse-like: two points of the new keyframe merge.
      const auto a = keyframe->GetMapPoint(1), b = keyframe->GetMapPoint(3);
      if (a && b) map->ReplaceMapPoint(b, a);
      // Culling-like: erase the keyframe before the previous one now and then.
      if (k % 3 == 0 && keyframes.size() > 2) map->EraseKeyFrame(keyframes[keyframes.size() - 2]->Id());
      keyframes.push_back(keyframe);
    }
    done = true;
  });
  std::thread loop_closer([&] {
    int it = 0;
    while (!done) {
      for (const auto& keyframe : map->GetAllKeyFrames()) {
        std::lock_guard<std::mutex> update(map->UpdateMutex());
        keyframe->SetPose(test::CameraPose(Vec3(0.1 * static_cast<double>(keyframe->Id().value()), 0.001 * (it % 7), 0)));
      }
      ++it;
    }
  });
  std::thread tracker([&] {
    int reads = 0;
    while (!done || reads < 5) {
      for (const auto& keyframe : map->GetAllKeyFrames()) {
        for (const auto& covisible : keyframe->GetBestCovisibles(10)) {
          EXPECT_NE(covisible, keyframe);
          (void)covisible->T_c_w();
        }
        if (const auto parent = keyframe->GetParent()) {
          EXPECT_LT(parent->Id(), keyframe->Id());
        }
        for (const auto& child : keyframe->GetChildren()) (void)child->CameraCenter();
        for (const auto& point : keyframe->GetMapPoints()) {
          (void)point->Observations();
          (void)point->ReferenceKeyFrame();
        }
      }
      ++reads;
    }
  });
  mapper.join();
  loop_closer.join();
  tracker.join();

  // Consistency: every observation is mirrored in its keyframe and vice versa,
  // and every keyframe but the root has a live parent in the map.
  for (const auto& point : map->GetAllMapPoints()) {
    EXPECT_FALSE(point->IsBad());
    for (const auto& [id, observation] : point->Observations()) {
      const auto keyframe = observation.keyframe.lock();
      ASSERT_TRUE(keyframe);
      EXPECT_EQ(keyframe->GetMapPoint(observation.index), point);
    }
  }
  for (const auto& keyframe : map->GetAllKeyFrames()) {
    for (size_t i = 0; i < keyframe->NumFeatures(); ++i) {
      if (const auto point = keyframe->GetMapPoint(i)) {
        EXPECT_EQ(point->IndexIn(keyframe->Id()), std::optional<size_t>(i));
      }
    }
    if (keyframe == map->RootKeyFrame()) continue;
    ASSERT_TRUE(keyframe->GetParent());
    EXPECT_TRUE(map->HasKeyFrame(keyframe->GetParent()->Id()));
    EXPECT_TRUE(keyframe->GetParent()->HasChild(keyframe->Id()));
  }
  EXPECT_LT(map->NumKeyFrames(), static_cast<size_t>(2 + kNewKeyFrames));  // Some were culled.
}

}  // namespace
}  // namespace fwslam
