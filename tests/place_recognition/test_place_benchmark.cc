// Timing of the place-recognition calls at realistic sizes, printed (timings
// on a shared machine are not asserted); what is asserted is that the answers
// stay right at that size.

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "fwslam/core/timer.h"
#include "fwslam/place_recognition/bow_matcher.h"
#include "fwslam/place_recognition/key_frame_database.h"
#include "place_test_helpers.h"

namespace fwslam {
namespace {

// 500 keyframes along a path through a world of features: keyframe k sees the
// window [k * kStride, k * kStride + kSeen) of the world, so neighbours share
// 60 % of their features; every 10th world feature is a map point, which makes
// neighbours covisible.
TEST(PlaceRecognitionBenchmark, DatabaseQueryWith500KeyFramesAndSearchByBoWWith2000Features) {
  constexpr size_t kKeyFrames = 500;
  constexpr size_t kSeen = 1000;
  constexpr size_t kStride = 400;
  constexpr size_t kPointEvery = 10;
  const auto vocabulary = test::ProjectVocabulary();
  std::mt19937 rng(5);
  const std::vector<test::Feature> world =
      test::RandomFeatures(kKeyFrames * kStride + kSeen, rng, &vocabulary->Vocabulary(), 8);

  test::TestMap map;
  KeyFrameDatabase database(vocabulary);
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  std::vector<std::shared_ptr<MapPoint>> points(world.size());
  std::vector<double> add_ms, keyframe_compute_ms;
  for (size_t k = 0; k < kKeyFrames; ++k) {
    const size_t first = k * kStride;
    const std::vector<test::Feature> seen =
        test::PerturbAll(std::vector<test::Feature>(world.begin() + static_cast<long>(first),
                                                    world.begin() + static_cast<long>(first + kSeen)),
                         4, 0.f, rng);
    const Frame frame = test::MakeFrame(k, seen);
    const auto keyframe = map.map().CreateKeyFrame(frame);
    for (size_t i = 0; i < kSeen; i += kPointEvery) {
      std::shared_ptr<MapPoint>& point = points[first + i];
      if (!point) point = map.map().CreateMapPoint(Vec3(0, 0, 5), keyframe);
      map.map().AddObservation(keyframe, i, point);
    }
    keyframe->UpdateConnections(15);
    keyframes.push_back(keyframe);
    Timer timer;
    BowFeatures bow = vocabulary->Compute(keyframe->Features());
    keyframe_compute_ms.push_back(timer.ElapsedMs());
    timer.Restart();
    database.Add(keyframe, std::move(bow));
    add_ms.push_back(timer.ElapsedMs());
  }

  // Query: a new view of keyframe 250's window.
  const size_t target = 250;
  const std::vector<test::Feature> query_features = test::PerturbAll(
      std::vector<test::Feature>(world.begin() + static_cast<long>(target * kStride),
                                 world.begin() + static_cast<long>(target * kStride + kSeen)),
      8, 0.f, rng);
  const Frame query = test::MakeFrame(10000, query_features);
  std::vector<double> compute_ms, query_ms;
  BowFeatures query_bow;
  std::vector<PlaceCandidate> candidates;
  for (int repeat = 0; repeat < 15; ++repeat) {
    Timer timer;
    query_bow = vocabulary->Compute(query.Features());
    compute_ms.push_back(timer.ElapsedMs());
    timer.Restart();
    candidates = database.DetectRelocalizationCandidates(query_bow.bow);
    query_ms.push_back(timer.ElapsedMs());
  }
  ASSERT_FALSE(candidates.empty());
  EXPECT_EQ(candidates[0].keyframe, keyframes[target]);
  for (const PlaceCandidate& c : candidates) {
    const uint64_t index = static_cast<uint64_t>(std::find(keyframes.begin(), keyframes.end(), c.keyframe) -
                                                 keyframes.begin());
    EXPECT_LE(std::max(index, uint64_t{target}) - std::min(index, uint64_t{target}), 2u);
  }

  // SearchByBoW with 2000 features on each side, all keyframe keypoints with points.
  const std::vector<test::Feature> big = test::RandomFeatures(2000, rng, &vocabulary->Vocabulary(), 8);
  const auto big_keyframe = map.AddKeyFrame(big);
  const Frame big_frame = test::MakeFrame(10001, test::PerturbAll(big, 8, 15.f, rng));
  const bow::FeatureVector kf_index = vocabulary->Compute(big_keyframe->Features()).features;
  const bow::FeatureVector frame_index = vocabulary->Compute(big_frame.Features()).features;
  const BowMatcher matcher;
  std::vector<double> match_ms;
  std::vector<BowMatch> matches;
  for (int repeat = 0; repeat < 15; ++repeat) {
    const Timer timer;
    matches = matcher.SearchByBoW(*big_keyframe, kf_index, big_frame, frame_index);
    match_ms.push_back(timer.ElapsedMs());
  }
  size_t correct = 0;
  for (const BowMatch& m : matches) correct += m.keyframe_index == m.frame_index;
  EXPECT_EQ(correct, matches.size());
  EXPECT_GT(matches.size(), 1700u);

  std::printf("database of %zu keyframes x %zu features: BoW %.3f ms + Add %.3f ms per keyframe (median), "
              "DetectRelocalizationCandidates median %.3f ms (%zu candidates)\n",
              kKeyFrames, kSeen, Median(keyframe_compute_ms), Median(add_ms), Median(query_ms),
              candidates.size());
  std::printf("OrbVocabulary::Compute (%zu features) median %.3f ms\n", kSeen, Median(compute_ms));
  std::printf("SearchByBoW(KeyFrame, Frame) 2000 x 2000 features: median %.3f ms, %zu matches\n",
              Median(match_ms), matches.size());
}

}  // namespace
}  // namespace fwslam
