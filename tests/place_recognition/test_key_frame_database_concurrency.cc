// KeyFrameDatabase under concurrent use: one thread adds and erases keyframes
// (LocalMapping), two threads query (Tracking, LoopClosing). Run once under
// -DFWSLAM_SANITIZE=thread. In any build it checks that the keyframes nobody
// touches are always found while others come and go, and that the database
// ends in the state the writer left.

#include <atomic>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "fwslam/place_recognition/key_frame_database.h"
#include "place_test_helpers.h"

namespace fwslam {
namespace {

TEST(KeyFrameDatabaseConcurrency, AddEraseAndQueryFromThreeThreads) {
  constexpr int kPlaces = 40;
  constexpr int kRounds = 3;
  const auto vocabulary = test::ProjectVocabulary();
  std::mt19937 rng(3);
  test::TestMap map;
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  std::vector<bow::BowVector> queries;
  for (int p = 0; p < kPlaces; ++p) {
    const std::vector<test::Feature> place = test::RandomFeatures(300, rng, &vocabulary->Vocabulary(), 8);
    keyframes.push_back(map.AddKeyFrame(place));
    queries.push_back(
        vocabulary->Compute(test::MakeFrame(1000, test::PerturbAll(place, 8, 0.f, rng)).Features()).bow);
  }
  const auto at = [](int p) { return static_cast<size_t>(p); };
  KeyFrameDatabase database(vocabulary);
  // Even places stay all along; odd ones are added and erased over and over.
  for (int p = 0; p < kPlaces; p += 2) database.Add(keyframes[at(p)]);

  std::atomic<bool> done{false};
  std::atomic<int> even_misses{0};
  std::atomic<int> queries_run{0};
  std::thread writer([&] {
    for (int round = 0; round < kRounds; ++round) {
      for (int p = 1; p < kPlaces; p += 2) database.Add(keyframes[at(p)]);
      for (int p = 1; p < kPlaces; p += 2) database.Erase(keyframes[at(p)]->Id());
    }
    done = true;
  });
  const auto reader = [&](int first) {
    for (int p = first; !done.load(); p = (p + 1) % kPlaces) {
      const std::vector<PlaceCandidate> candidates = database.DetectRelocalizationCandidates(queries[at(p)]);
      if (p % 2 == 0 && (candidates.empty() || candidates[0].keyframe != keyframes[at(p)])) ++even_misses;
      ++queries_run;
    }
  };
  std::thread tracking(reader, 0);
  std::thread loop_closing(reader, 1);
  writer.join();
  tracking.join();
  loop_closing.join();

  EXPECT_GT(queries_run.load(), 0);
  EXPECT_EQ(even_misses.load(), 0);
  EXPECT_EQ(database.Size(), at(kPlaces / 2));
  for (int p = 1; p < kPlaces; p += 2) {
    for (const PlaceCandidate& c : database.DetectRelocalizationCandidates(queries[at(p)])) {
      EXPECT_NE(c.keyframe, keyframes[at(p)]);
    }
  }
}

}  // namespace
}  // namespace fwslam
