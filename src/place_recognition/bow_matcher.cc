#include "fwslam/place_recognition/bow_matcher.h"

#include <algorithm>

#include "fwslam/core/error.h"
#include "fwslam/core/nearest_two.h"
#include "fwslam/features/descriptor.h"

namespace fwslam {

void BowMatcherOptions::Check() const {
  if (max_distance < 0 || max_distance > 8 * kDescriptorBytes) {
    throw Error("BowMatcherOptions.max_distance: must be in [0, 256] bits, got " + std::to_string(max_distance));
  }
  if (!(nn_ratio > 0.0 && nn_ratio <= 1.0)) {
    throw Error("BowMatcherOptions.nn_ratio: must be in (0, 1], got " + std::to_string(nn_ratio));
  }
  if (!(rotation_secondary_ratio >= 0.f && rotation_secondary_ratio <= 1.f)) {
    throw Error("BowMatcherOptions.rotation_secondary_ratio: must be in [0, 1], got " +
                std::to_string(rotation_secondary_ratio));
  }
}

BowMatcher::BowMatcher(const BowMatcherOptions& options) : options_(options) { options_.Check(); }

namespace {

void CheckIndexSize(const bow::FeatureVector& features, size_t keypoints, const char* what) {
  if (features.feature_count() != keypoints) {
    throw Error(std::string("BowMatcher::SearchByBoW: direct index of the ") + what + " has " +
                std::to_string(features.feature_count()) + " features, the " + what + " " +
                std::to_string(keypoints) + " keypoints");
  }
}

}  // namespace

std::vector<BowMatcher::RawMatch> BowMatcher::Match(const FeatureSet& set1, const bow::FeatureVector& features1,
                                                    const std::vector<uint8_t>& usable1, const FeatureSet& set2,
                                                    const bow::FeatureVector& features2,
                                                    const std::vector<uint8_t>& usable2) const {
  constexpr int kNone = NearestTwo::kNone;
  // Best match found so far for each keypoint of image 2 (index into image 1).
  std::vector<int> best_distance2(set2.NumFeatures(), kNone);
  std::vector<size_t> best_index1(set2.NumFeatures(), 0);

  bow::ForEachCommonNode(features1, features2,
                         [&](bow::NodeId, bow::FeatureVector::Range range1, bow::FeatureVector::Range range2) {
    for (const uint32_t i1 : range1) {
      if (!usable1[i1]) continue;
      const uint8_t* descriptor1 = set1.Descriptor(i1);
      NearestTwo nearest;
      for (const uint32_t i2 : range2) {
        if (usable2[i2]) nearest.Offer(DescriptorDistance(descriptor1, set2.Descriptor(i2)), i2);
      }
      if (nearest.best > options_.max_distance) continue;
      if (nearest.HasSecond() && !(nearest.best < options_.nn_ratio * nearest.second)) continue;
      // One match per keypoint of image 2: the closest wins.
      if (nearest.best < best_distance2[nearest.best_index]) {
        best_distance2[nearest.best_index] = nearest.best;
        best_index1[nearest.best_index] = i1;
      }
    }
  });

  std::vector<RawMatch> matches;
  for (size_t i2 = 0; i2 < best_distance2.size(); ++i2) {
    if (best_distance2[i2] != kNone) matches.push_back({best_index1[i2], i2, best_distance2[i2]});
  }
  if (!options_.check_orientation || matches.empty()) return matches;

  RotationHistogram histogram;
  for (size_t m = 0; m < matches.size(); ++m) {
    const float angle1 = set1.Keypoints()[matches[m].index1].angle;
    const float angle2 = set2.Keypoints()[matches[m].index2].angle;
    histogram.Add(angle2 - angle1, static_cast<int>(m));
  }
  std::vector<uint8_t> rejected(matches.size(), 0);
  for (const int m : histogram.Rejected(options_.rotation_secondary_ratio)) rejected[static_cast<size_t>(m)] = 1;
  std::vector<RawMatch> kept;
  kept.reserve(matches.size());
  for (size_t m = 0; m < matches.size(); ++m) {
    if (!rejected[m]) kept.push_back(matches[m]);
  }
  return kept;
}

std::vector<BowMatch> BowMatcher::SearchByBoW(const KeyFrame& keyframe, const bow::FeatureVector& keyframe_features,
                                              const FeatureSet& features, const bow::FeatureVector& feature_index) const {
  CheckIndexSize(keyframe_features, keyframe.NumFeatures(), "keyframe");
  CheckIndexSize(feature_index, features.NumFeatures(), "image");
  const std::vector<std::shared_ptr<MapPoint>> points = keyframe.GetMapPointMatches();
  std::vector<uint8_t> usable1(points.size(), 0);
  for (size_t i = 0; i < points.size(); ++i) usable1[i] = points[i] && !points[i]->IsBad();
  const std::vector<uint8_t> usable2(features.NumFeatures(), 1);

  std::vector<BowMatch> out;
  for (const RawMatch& m : Match(keyframe.Features(), keyframe_features, usable1, features, feature_index, usable2)) {
    out.push_back({m.index1, m.index2, points[m.index1], m.distance});
  }
  return out;
}

std::vector<KeyFrameBowMatch> BowMatcher::SearchByBoW(const KeyFrame& keyframe1, const bow::FeatureVector& features1,
                                                      const KeyFrame& keyframe2,
                                                      const bow::FeatureVector& features2) const {
  CheckIndexSize(features1, keyframe1.NumFeatures(), "keyframe");
  CheckIndexSize(features2, keyframe2.NumFeatures(), "keyframe");
  const std::vector<std::shared_ptr<MapPoint>> points1 = keyframe1.GetMapPointMatches();
  const std::vector<std::shared_ptr<MapPoint>> points2 = keyframe2.GetMapPointMatches();
  std::vector<uint8_t> usable1(points1.size(), 0);
  std::vector<uint8_t> usable2(points2.size(), 0);
  for (size_t i = 0; i < points1.size(); ++i) usable1[i] = points1[i] && !points1[i]->IsBad();
  for (size_t i = 0; i < points2.size(); ++i) usable2[i] = points2[i] && !points2[i]->IsBad();

  std::vector<KeyFrameBowMatch> out;
  for (const RawMatch& m :
       Match(keyframe1.Features(), features1, usable1, keyframe2.Features(), features2, usable2)) {
    out.push_back({m.index1, m.index2, points1[m.index1], points2[m.index2], m.distance});
  }
  std::sort(out.begin(), out.end(),
            [](const KeyFrameBowMatch& a, const KeyFrameBowMatch& b) { return a.index1 < b.index1; });
  return out;
}

}  // namespace fwslam
