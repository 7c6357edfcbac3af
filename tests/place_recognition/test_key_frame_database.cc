#include "fwslam/place_recognition/key_frame_database.h"

#include <functional>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "fwslam/core/error.h"
#include "place_test_helpers.h"

namespace fwslam {
namespace {

constexpr size_t kPlaceFeatures = 600;
constexpr int kSpreadBits = 8;  // word-centred descriptors, see test_orb_vocabulary
constexpr int kViewBits = 8;    // bits flipped between two views of a place

class KeyFrameDatabaseTest : public ::testing::Test {
 protected:
  KeyFrameDatabaseTest() : vocabulary_(test::ProjectVocabulary()), database_(vocabulary_), rng_(2026) {}

  std::vector<test::Feature> Place(size_t n = kPlaceFeatures) {
    return test::RandomFeatures(n, rng_, &vocabulary_->Vocabulary(), kSpreadBits);
  }
  std::vector<test::Feature> View(const std::vector<test::Feature>& place) {
    return test::PerturbAll(place, kViewBits, 0.f, rng_);
  }
  /// `fraction` of `place`'s features (perturbed) followed by new random ones, n in all.
  std::vector<test::Feature> PartialView(const std::vector<test::Feature>& place, double fraction) {
    const size_t kept = static_cast<size_t>(fraction * static_cast<double>(place.size()));
    std::vector<test::Feature> features = View(std::vector<test::Feature>(place.begin(), place.begin() + kept));
    const std::vector<test::Feature> other = Place(place.size() - kept);
    features.insert(features.end(), other.begin(), other.end());
    return features;
  }
  bow::BowVector BowOf(const std::vector<test::Feature>& features) {
    return vocabulary_->Compute(test::MakeFrame(999, features).Features()).bow;
  }
  /// n new places, each added to the database as one keyframe seeing a view of it.
  void AddPlaces(int n, std::vector<std::vector<test::Feature>>* places,
                 std::vector<std::shared_ptr<KeyFrame>>* keyframes) {
    for (int p = 0; p < n; ++p) {
      places->push_back(Place());
      keyframes->push_back(map_.AddKeyFrame(View(places->back())));
      database_.Add(keyframes->back());
    }
  }
  /// Makes keyframes a and b covisible through `n` shared map points (their
  /// last n keypoints), then updates both connections.
  void Connect(const std::vector<std::shared_ptr<KeyFrame>>& keyframes, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      const size_t index = kPlaceFeatures - 1 - i;
      const std::shared_ptr<MapPoint> point = keyframes[0]->GetMapPoint(index);
      for (size_t k = 1; k < keyframes.size(); ++k) map_.map().AddObservation(keyframes[k], index, point);
    }
    for (const auto& keyframe : keyframes) keyframe->UpdateConnections(static_cast<int>(n) / 2);
  }

  std::shared_ptr<const OrbVocabulary> vocabulary_;
  KeyFrameDatabase database_;
  test::TestMap map_;
  std::mt19937 rng_;
};

TEST_F(KeyFrameDatabaseTest, TopRelocalizationCandidateIsTheSamePlace) {
  std::vector<std::vector<test::Feature>> places;
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  AddPlaces(20, &places, &keyframes);
  EXPECT_EQ(database_.Size(), 20u);
  for (const int p : {0, 7, 19}) {
    const std::vector<PlaceCandidate> candidates = database_.DetectRelocalizationCandidates(BowOf(View(places[p])));
    ASSERT_FALSE(candidates.empty());
    EXPECT_EQ(candidates[0].keyframe, keyframes[static_cast<size_t>(p)]);
    // Unrelated places share few words: none passes the 80 % shared-word filter.
    EXPECT_EQ(candidates.size(), 1u);
    EXPECT_GT(candidates[0].score, 0.3);
    EXPECT_DOUBLE_EQ(candidates[0].group_score, candidates[0].score);
  }
  // A query of an unseen place may return something, but never with a high score.
  for (const PlaceCandidate& c : database_.DetectRelocalizationCandidates(BowOf(Place()))) {
    EXPECT_LT(c.score, 0.05);
  }
}

// One keyframe A sees 60 % of the query's features; three connected
// keyframes B1..B3 each see 50 %. A alone scores best, but B's group wins.
TEST_F(KeyFrameDatabaseTest, CovisibilityGroupBeatsASingleBetterKeyFrame) {
  const std::vector<test::Feature> query = Place();
  const auto a = map_.AddKeyFrame(PartialView(query, 0.6));
  std::vector<std::shared_ptr<KeyFrame>> group;
  for (int k = 0; k < 3; ++k) group.push_back(map_.AddKeyFrame(PartialView(query, 0.5)));
  for (int p = 0; p < 10; ++p) database_.Add(map_.AddKeyFrame(View(Place())));
  database_.Add(a);
  for (const auto& keyframe : group) database_.Add(keyframe);
  const bow::BowVector query_bow = BowOf(View(query));

  // Before the group is connected: A is the top candidate.
  std::vector<PlaceCandidate> candidates = database_.DetectRelocalizationCandidates(query_bow);
  ASSERT_FALSE(candidates.empty());
  EXPECT_EQ(candidates[0].keyframe, a);
  const double score_a = candidates[0].score;

  Connect(group, 40);
  ASSERT_EQ(group[0]->GetCovisibles().size(), 2u);
  candidates = database_.DetectRelocalizationCandidates(query_bow);
  ASSERT_EQ(candidates.size(), 1u);  // A's lone score is < 75 % of the group's
  const auto winner = candidates[0].keyframe;
  EXPECT_TRUE(winner == group[0] || winner == group[1] || winner == group[2]);
  double group_sum = 0;
  double best_in_group = 0;
  for (const auto& keyframe : group) {
    const double s = bow::Score(query_bow, database_.GetBow(keyframe->Id())->bow);
    group_sum += s;
    best_in_group = std::max(best_in_group, s);
  }
  EXPECT_NEAR(candidates[0].group_score, group_sum, 1e-9);
  EXPECT_NEAR(candidates[0].score, best_in_group, 1e-9);
  EXPECT_LT(best_in_group, score_a);
  EXPECT_LT(score_a, 0.75 * group_sum);
}

// A query showing half of place A and half of place B: both places come
// back, best group first; the unrelated ones do not.
TEST_F(KeyFrameDatabaseTest, TwoEquallyGoodPlacesAreBothReturnedByGroupScore) {
  const std::vector<test::Feature> a = Place();
  const std::vector<test::Feature> b = Place();
  const auto kf_a = map_.AddKeyFrame(View(a));
  const auto kf_b = map_.AddKeyFrame(View(b));
  database_.Add(kf_a);
  database_.Add(kf_b);
  for (int p = 0; p < 10; ++p) database_.Add(map_.AddKeyFrame(View(Place())));
  std::vector<test::Feature> query(a.begin(), a.begin() + kPlaceFeatures / 2);
  query.insert(query.end(), b.begin() + kPlaceFeatures / 2, b.end());
  const std::vector<PlaceCandidate> candidates = database_.DetectRelocalizationCandidates(BowOf(View(query)));
  ASSERT_EQ(candidates.size(), 2u);
  EXPECT_TRUE((candidates[0].keyframe == kf_a && candidates[1].keyframe == kf_b) ||
              (candidates[0].keyframe == kf_b && candidates[1].keyframe == kf_a));
  EXPECT_GE(candidates[0].group_score, candidates[1].group_score);
  EXPECT_GE(candidates[1].group_score, 0.75 * candidates[0].group_score);
}

TEST_F(KeyFrameDatabaseTest, ErasedKeyFramesNeverComeBack) {
  std::vector<std::vector<test::Feature>> places;
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  AddPlaces(6, &places, &keyframes);
  const auto contains = [](const std::vector<PlaceCandidate>& candidates, const std::shared_ptr<KeyFrame>& kf) {
    for (const PlaceCandidate& c : candidates) {
      if (c.keyframe == kf) return true;
    }
    return false;
  };
  // 1. Erased from the database.
  database_.Erase(keyframes[2]->Id());
  EXPECT_FALSE(database_.Contains(keyframes[2]->Id()));
  EXPECT_EQ(database_.GetBow(keyframes[2]->Id()), nullptr);
  EXPECT_EQ(database_.Size(), 5u);
  for (int repeat = 0; repeat < 3; ++repeat) {
    EXPECT_FALSE(contains(database_.DetectRelocalizationCandidates(BowOf(View(places[2]))), keyframes[2]));
  }
  database_.Erase(keyframes[2]->Id());  // twice: no-op
  // 2. Erased from the Map (bad) but still in the database.
  map_.map().AddObservation(keyframes[3], 0, keyframes[4]->GetMapPoint(0));
  keyframes[3]->UpdateConnections(1);
  keyframes[4]->UpdateConnections(1);
  ASSERT_TRUE(map_.map().EraseKeyFrame(keyframes[3]->Id()) || map_.map().EraseKeyFrame(keyframes[4]->Id()));
  const size_t bad = keyframes[3]->IsBad() ? 3 : 4;
  EXPECT_FALSE(contains(database_.DetectRelocalizationCandidates(BowOf(View(places[bad]))), keyframes[bad]));
  // 3. Freed altogether: the database held it weakly.
  const KeyFrameId freed_id = keyframes[5]->Id();
  std::weak_ptr<KeyFrame> weak = keyframes[5];
  // Erasable only once in the spanning tree: connect it to an older keyframe.
  map_.map().AddObservation(keyframes[5], 0, keyframes[1]->GetMapPoint(0));
  keyframes[5]->UpdateConnections(1);
  ASSERT_TRUE(map_.map().EraseKeyFrame(freed_id));
  keyframes[5].reset();
  EXPECT_TRUE(weak.expired());
  EXPECT_TRUE(database_.DetectRelocalizationCandidates(BowOf(View(places[5]))).empty());
  // The others are still found; re-adding brings an erased one back on purpose.
  EXPECT_EQ(database_.DetectRelocalizationCandidates(BowOf(View(places[1])))[0].keyframe, keyframes[1]);
  database_.Add(keyframes[2]);
  EXPECT_EQ(database_.DetectRelocalizationCandidates(BowOf(View(places[2])))[0].keyframe, keyframes[2]);
  database_.Clear();
  EXPECT_EQ(database_.Size(), 0u);
  EXPECT_TRUE(database_.DetectRelocalizationCandidates(BowOf(View(places[1]))).empty());
}

TEST_F(KeyFrameDatabaseTest, LoopCandidatesExcludeConnectedKeyFrames) {
  const std::vector<test::Feature> place = Place();
  const auto current = map_.AddKeyFrame(View(place));
  const auto neighbour = map_.AddKeyFrame(View(place));  // connected: same place, seen just before
  const auto revisit = map_.AddKeyFrame(PartialView(place, 0.7));  // not connected: a loop
  for (int p = 0; p < 8; ++p) database_.Add(map_.AddKeyFrame(View(Place())));
  for (const auto& keyframe : {current, neighbour, revisit}) database_.Add(keyframe);
  Connect({current, neighbour}, 40);

  std::vector<PlaceCandidate> loops = database_.DetectLoopCandidates(*current, 0.0);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].keyframe, revisit);
  // The relocalization query excludes nothing: the keyframe finds itself.
  EXPECT_EQ(database_.DetectRelocalizationCandidates(database_.GetBow(current->Id())->bow)[0].keyframe, current);
  // min_score filters.
  EXPECT_TRUE(database_.DetectLoopCandidates(*current, loops[0].score + 1e-6).empty());
  EXPECT_EQ(database_.DetectLoopCandidates(*current, loops[0].score - 1e-6).size(), 1u);

  const auto absent = map_.AddKeyFrame(View(place));
  try {
    database_.DetectLoopCandidates(*absent, 0.0);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "KeyFrameDatabase::DetectLoopCandidates: keyframe " +
                                         std::to_string(absent->Id().value()) + " is not in the database");
  }
}

// Map merging looks only into the other maps: a revisit of the keyframe's
// own map that looks more alike is left out, and the thresholds are relative
// to the other maps' best place, so a weaker view there is still returned.
TEST_F(KeyFrameDatabaseTest, MergeCandidatesComeFromTheOtherMapsOnly) {
  const std::vector<test::Feature> place = Place();
  const auto current = map_.AddKeyFrame(View(place));
  const auto own_revisit = map_.AddKeyFrame(PartialView(place, 0.9));
  const auto other_map = map_.AddKeyFrame(PartialView(place, 0.5));
  for (int p = 0; p < 8; ++p) database_.Add(map_.AddKeyFrame(View(Place())));
  for (const auto& keyframe : {current, own_revisit, other_map}) database_.Add(keyframe);

  const std::vector<PlaceCandidate> loops = database_.DetectLoopCandidates(*current, 0.0);
  ASSERT_FALSE(loops.empty());
  EXPECT_EQ(loops[0].keyframe, own_revisit);
  const std::vector<PlaceCandidate> merges =
      database_.DetectMergeCandidates(*current, 0.0, {current->Id(), own_revisit->Id()});
  ASSERT_EQ(merges.size(), 1u);
  EXPECT_EQ(merges[0].keyframe, other_map);
  EXPECT_TRUE(database_.DetectMergeCandidates(*current, merges[0].score + 1e-6, {own_revisit->Id()}).empty());

  const auto absent = map_.AddKeyFrame(View(place));
  try {
    database_.DetectMergeCandidates(*absent, 0.0, {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "KeyFrameDatabase::DetectMergeCandidates: keyframe " +
                                         std::to_string(absent->Id().value()) + " is not in the database");
  }
}

TEST_F(KeyFrameDatabaseTest, StoredBowIsTheFramesAndIsComputedForKeyFramesNotAdded) {
  const std::vector<test::Feature> place = Place();
  const auto keyframe = map_.AddKeyFrame(place);
  const BowFeatures computed = vocabulary_->Compute(keyframe->Features());
  // Not added: computed on demand, not stored.
  const auto on_demand = database_.GetOrComputeBow(*keyframe);
  EXPECT_TRUE(on_demand->bow == computed.bow);
  EXPECT_TRUE(on_demand->features == computed.features);
  EXPECT_FALSE(database_.Contains(keyframe->Id()));
  // Added with the BoW its frame already had: that one is stored and served.
  const auto stored = database_.Add(keyframe, computed);
  EXPECT_EQ(database_.GetBow(keyframe->Id()), stored);
  EXPECT_EQ(database_.GetOrComputeBow(*keyframe), stored);
  // A BoW of another image is refused, and the entry is left as it was.
  const BowFeatures other = vocabulary_->Compute(test::MakeFrame(5, Place(100)).Features());
  try {
    database_.Add(keyframe, other);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "KeyFrameDatabase::Add: keyframe " + std::to_string(keyframe->Id().value()) +
                                         " has 600 keypoints but its direct index has 100");
  }
  EXPECT_EQ(database_.GetBow(keyframe->Id()), stored);
}

TEST(KeyFrameDatabaseOptions, CheckNamesTheOption) {
  const auto message = [](const KeyFrameDatabaseOptions& o) {
    try {
      o.Check();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("ok");
  };
  KeyFrameDatabaseOptions o;
  EXPECT_EQ(message(o), "ok");
  o.min_common_words_ratio = 1.5;
  EXPECT_EQ(message(o), "KeyFrameDatabaseOptions.min_common_words_ratio: must be in (0, 1], got 1.500000");
  o = {};
  o.min_group_score_ratio = 0;
  EXPECT_EQ(message(o), "KeyFrameDatabaseOptions.min_group_score_ratio: must be in (0, 1], got 0.000000");
  o = {};
  o.group_size = -1;
  EXPECT_EQ(message(o), "KeyFrameDatabaseOptions.group_size: must be >= 0, got -1");
}

}  // namespace
}  // namespace fwslam
