#include "fwslam/place_recognition/bow_matcher.h"

#include <cstdio>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "fwslam/core/error.h"
#include "fwslam/place_recognition/key_frame_database.h"
#include "fwslam/place_recognition/relocalization_query.h"
#include "place_test_helpers.h"

namespace fwslam {
namespace {

constexpr int kSpreadBits = 8;
constexpr int kViewBits = 8;
constexpr float kRotationDeg = 30.f;  // in-plane rotation between keyframe and frame

/// A frame seeing `seen` of the keyframe features (perturbed, rotated, in
/// shuffled order) plus `clutter` unrelated ones; truth[frame index] is the
/// keyframe index or -1.
struct View {
  std::vector<test::Feature> features;
  std::vector<int> truth;
};

View MakeView(const std::vector<test::Feature>& keyframe_features, size_t seen, size_t clutter,
              const bow::Vocabulary& vocabulary, std::mt19937& rng) {
  std::vector<int> order(keyframe_features.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  order.resize(seen);
  for (size_t i = 0; i < clutter; ++i) order.push_back(-1);
  std::shuffle(order.begin(), order.end(), rng);
  View view;
  const std::vector<test::Feature> others = test::RandomFeatures(clutter, rng, &vocabulary, kSpreadBits);
  size_t next_other = 0;
  for (const int k : order) {
    view.features.push_back(k < 0 ? others[next_other++]
                                  : test::Perturb(keyframe_features[static_cast<size_t>(k)], kViewBits,
                                                  kRotationDeg, rng));
    view.truth.push_back(k);
  }
  return view;
}

struct PrecisionRecall {
  double precision = 0;
  double recall = 0;
};

PrecisionRecall Evaluate(const std::vector<BowMatch>& matches, const View& view, size_t seen) {
  size_t correct = 0;
  for (const BowMatch& m : matches) correct += view.truth[m.frame_index] == static_cast<int>(m.keyframe_index);
  return {matches.empty() ? 0.0 : static_cast<double>(correct) / static_cast<double>(matches.size()),
          static_cast<double>(correct) / static_cast<double>(seen)};
}

class BowMatcherTest : public ::testing::Test {
 protected:
  BowMatcherTest() : vocabulary_(test::ProjectVocabulary()), rng_(99) {}
  const bow::Vocabulary& Voc() const { return vocabulary_->Vocabulary(); }
  std::vector<test::Feature> Place(size_t n) { return test::RandomFeatures(n, rng_, &Voc(), kSpreadBits); }
  bow::FeatureVector IndexOf(const FeatureSet& features) const { return vocabulary_->Compute(features).features; }

  std::shared_ptr<const OrbVocabulary> vocabulary_;
  test::TestMap map_;
  std::mt19937 rng_;
};

TEST_F(BowMatcherTest, KeyFrameToFramePrecisionAndRecall) {
  const std::vector<test::Feature> place = Place(1000);
  const auto keyframe = map_.AddKeyFrame(place);
  const View view = MakeView(place, 800, 400, Voc(), rng_);
  const Frame frame = test::MakeFrame(1, view.features);
  const BowMatcher matcher;
  const std::vector<BowMatch> matches =
      matcher.SearchByBoW(*keyframe, IndexOf(keyframe->Features()), frame, IndexOf(frame.Features()));
  const PrecisionRecall pr = Evaluate(matches, view, 800);
  std::printf("SearchByBoW(KeyFrame, Frame): %zu matches, precision %.4f, recall %.4f\n", matches.size(),
              pr.precision, pr.recall);
  EXPECT_GE(pr.precision, 0.995);
  EXPECT_GE(pr.recall, 0.80);  // bounded by the ~90 % that keep their level-2 node
  std::set<size_t> frame_indices;
  for (const BowMatch& m : matches) {
    EXPECT_TRUE(frame_indices.insert(m.frame_index).second) << "frame keypoint matched twice";
    EXPECT_EQ(m.point, keyframe->GetMapPoint(m.keyframe_index));
    EXPECT_LE(m.distance, matcher.Options().max_distance);
    EXPECT_EQ(m.distance, DescriptorDistance(keyframe->Descriptor(m.keyframe_index), frame.Descriptor(m.frame_index)));
  }
  for (size_t i = 1; i < matches.size(); ++i) EXPECT_LT(matches[i - 1].frame_index, matches[i].frame_index);
}

TEST_F(BowMatcherTest, OrientationCheckRejectsInconsistentRotations) {
  const std::vector<test::Feature> place = Place(1000);
  const auto keyframe = map_.AddKeyFrame(place);
  View view = MakeView(place, 800, 0, Voc(), rng_);
  // A quarter of the true correspondences get a random extra rotation.
  std::uniform_real_distribution<float> angle(0.f, 360.f);
  std::set<size_t> scrambled;
  for (size_t i = 0; i < view.features.size(); i += 4) {
    view.features[i].keypoint.angle = angle(rng_);
    scrambled.insert(i);
  }
  const Frame frame = test::MakeFrame(1, view.features);
  const bow::FeatureVector kf_index = IndexOf(keyframe->Features());
  const bow::FeatureVector frame_index = IndexOf(frame.Features());
  const auto scrambled_fraction = [&](bool check) {
    BowMatcherOptions options;
    options.check_orientation = check;
    size_t kept = 0;
    size_t total = 0;
    for (const BowMatch& m : BowMatcher(options).SearchByBoW(*keyframe, kf_index, frame, frame_index)) {
      total += 1;
      kept += scrambled.count(m.frame_index);
    }
    EXPECT_GT(total, 500u);
    return static_cast<double>(kept) / static_cast<double>(total);
  };
  const double without = scrambled_fraction(false);
  const double with = scrambled_fraction(true);
  std::printf("matches with a scrambled angle: %.3f without the check, %.3f with it\n", without, with);
  EXPECT_GT(without, 0.2);
  // Only those landing by chance in the dominant bin survive: ~1/30 of them.
  EXPECT_LT(with, 0.1 * without);
}

TEST_F(BowMatcherTest, OnlyKeypointsWithGoodPointsAreMatched) {
  const std::vector<test::Feature> place = Place(600);
  // Keyframe with points on even keypoints only; then one point is erased.
  const Frame source = test::MakeFrame(0, place);
  const auto keyframe = map_.map().CreateKeyFrame(source);
  for (size_t i = 0; i < place.size(); i += 2) {
    map_.map().AddObservation(keyframe, i, map_.map().CreateMapPoint(Vec3(0, 0, 5), keyframe));
  }
  const auto erased = keyframe->GetMapPoint(10);
  map_.map().EraseMapPoint(erased->Id());
  ASSERT_TRUE(erased->IsBad());

  const View view = MakeView(place, 600, 0, Voc(), rng_);
  const Frame frame = test::MakeFrame(1, view.features);
  const std::vector<BowMatch> matches =
      BowMatcher().SearchByBoW(*keyframe, IndexOf(keyframe->Features()), frame, IndexOf(frame.Features()));
  EXPECT_GT(matches.size(), 220u);
  for (const BowMatch& m : matches) {
    EXPECT_EQ(m.keyframe_index % 2, 0u);
    EXPECT_NE(m.keyframe_index, 10u);
    ASSERT_TRUE(m.point);
    EXPECT_FALSE(m.point->IsBad());
  }
}

TEST_F(BowMatcherTest, AmbiguousMatchesFailTheRatioTest) {
  const std::vector<test::Feature> place = Place(200);
  const auto keyframe = map_.AddKeyFrame(place);
  // The frame sees every feature twice, two near-identical copies (1 bit apart).
  std::vector<test::Feature> doubled;
  for (const test::Feature& f : place) {
    const test::Feature copy = test::Perturb(f, 4, 0.f, rng_);
    doubled.push_back(copy);
    doubled.push_back(test::Perturb(copy, 1, 0.f, rng_));
  }
  const Frame frame = test::MakeFrame(1, doubled);
  const bow::FeatureVector kf_index = IndexOf(keyframe->Features());
  const bow::FeatureVector frame_index = IndexOf(frame.Features());
  std::vector<bow::NodeId> node_of(frame.NumFeatures());
  for (size_t n = 0; n < frame_index.size(); ++n) {
    for (const uint32_t i : frame_index.features(n)) node_of[i] = frame_index.node(n);
  }
  // A match survives only where the twin fell under another node, so that the
  // node held one candidate (the direct index never compared the two).
  const std::vector<BowMatch> matches = BowMatcher().SearchByBoW(*keyframe, kf_index, frame, frame_index);
  EXPECT_LT(matches.size(), 20u);
  for (const BowMatch& m : matches) EXPECT_NE(node_of[m.frame_index], node_of[m.frame_index ^ 1u]);
  BowMatcherOptions no_ratio;
  no_ratio.nn_ratio = 1.0;  // best must still be strictly below the second
  const size_t unambiguous = BowMatcher(no_ratio).SearchByBoW(*keyframe, kf_index, frame, frame_index).size();
  EXPECT_GT(unambiguous, 100u);
  EXPECT_LT(unambiguous, 200u);
}

TEST_F(BowMatcherTest, KeyFrameToKeyFrameMatchesPoints) {
  const std::vector<test::Feature> place = Place(800);
  const auto kf1 = map_.AddKeyFrame(place);
  const View view = MakeView(place, 600, 300, Voc(), rng_);
  const auto kf2 = map_.AddKeyFrame(view.features);
  // Keypoint 0 of kf2 loses its point: never matched.
  map_.map().EraseMapPoint(kf2->GetMapPoint(0)->Id());
  const std::vector<KeyFrameBowMatch> matches =
      BowMatcher().SearchByBoW(*kf1, IndexOf(kf1->Features()), *kf2, IndexOf(kf2->Features()));
  size_t correct = 0;
  std::set<size_t> used1, used2;
  for (const KeyFrameBowMatch& m : matches) {
    correct += view.truth[m.index2] == static_cast<int>(m.index1);
    EXPECT_NE(m.index2, 0u);
    EXPECT_EQ(m.point1, kf1->GetMapPoint(m.index1));
    EXPECT_EQ(m.point2, kf2->GetMapPoint(m.index2));
    EXPECT_TRUE(used1.insert(m.index1).second);
    EXPECT_TRUE(used2.insert(m.index2).second);
  }
  const double precision = static_cast<double>(correct) / static_cast<double>(matches.size());
  const double recall = static_cast<double>(correct) / 600.0;
  std::printf("SearchByBoW(KeyFrame, KeyFrame): %zu matches, precision %.4f, recall %.4f\n", matches.size(),
              precision, recall);
  EXPECT_GE(precision, 0.995);
  EXPECT_GE(recall, 0.80);
  for (size_t i = 1; i < matches.size(); ++i) EXPECT_LT(matches[i - 1].index1, matches[i].index1);
}

TEST_F(BowMatcherTest, DirectIndexOfTheWrongImageIsRejected) {
  const auto keyframe = map_.AddKeyFrame(Place(100));
  const Frame frame = test::MakeFrame(1, Place(50));
  try {
    BowMatcher().SearchByBoW(*keyframe, IndexOf(frame.Features()), frame, IndexOf(frame.Features()));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "BowMatcher::SearchByBoW: direct index of the keyframe has 50 features, the keyframe 100 keypoints");
  }
  BowMatcherOptions options;
  options.nn_ratio = 0;
  try {
    BowMatcher{options};
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "BowMatcherOptions.nn_ratio: must be in (0, 1], got 0.000000");
  }
}

TEST_F(BowMatcherTest, RelocalizationQueryReturnsThePlaceWithItsMatches) {
  KeyFrameDatabase database(vocabulary_);
  std::vector<std::vector<test::Feature>> places;
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  for (int p = 0; p < 10; ++p) {
    places.push_back(Place(700));
    keyframes.push_back(map_.AddKeyFrame(places.back()));
    database.Add(keyframes.back());
  }
  const View view = MakeView(places[3], 500, 300, Voc(), rng_);
  const Frame frame = test::MakeFrame(50, view.features);
  const BowFeatures frame_bow = vocabulary_->Compute(frame.Features());
  const std::vector<RelocalizationCandidate> candidates = QueryRelocalization(database, frame, frame_bow);
  ASSERT_EQ(candidates.size(), 1u);
  EXPECT_EQ(candidates[0].place.keyframe, keyframes[3]);
  const PrecisionRecall pr = Evaluate(candidates[0].matches, view, 500);
  EXPECT_GE(pr.precision, 0.995);
  EXPECT_GE(pr.recall, 0.8);
  // Demanding more matches than exist drops the candidate.
  RelocalizationQueryOptions strict;
  strict.min_matches = static_cast<int>(candidates[0].matches.size()) + 1;
  EXPECT_TRUE(QueryRelocalization(database, frame, frame_bow, strict).empty());
}

}  // namespace
}  // namespace fwslam
