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

}  // namespace
}  // namespace fwslam
