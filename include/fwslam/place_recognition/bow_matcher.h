#pragma once
// BowMatcher: descriptor matching without a pose prior, restricted by the
// vocabulary's direct index: a keyframe feature is compared only with the
// other image's features under the same vocabulary node (ForEachCommonNode),
// which turns an N x M search into many small ones. Used by Tracking
// (reference-keyframe tracking, relocalization) and, keyframe to keyframe, by
// loop closing. Accepted matches pass a Hamming threshold, a nearest /
// second-nearest ratio and the orientation-consistency check
// (RotationHistogram); each frame keypoint gets at most one match, the closest.
//
// The matcher keeps no state and writes nothing: it returns matches, and the
// caller sets them (Frame::SetMapPoint) where it wants them.

#include <cstddef>
#include <memory>
#include <vector>

#include "bow/bow_vector.h"
#include "fwslam/map/frame.h"
#include "fwslam/map/key_frame.h"
#include "fwslam/map/map_point.h"

namespace fwslam {

struct BowMatcherOptions {
  /// Largest accepted Hamming distance, bits of 256 (ORB-SLAM's TH_LOW, 50:
  /// without geometry only close descriptors are trusted; unrelated ORB
  /// descriptors are ~128 bits apart).
  int max_distance = 50;
  /// Best distance must be below nn_ratio x second best among the node's
  /// candidates (ORB-SLAM: 0.7 for reference-keyframe tracking, 0.75 for
  /// relocalization and loops).
  double nn_ratio = 0.75;
  /// Reject matches whose keypoint-angle change disagrees with the dominant ones.
  bool check_orientation = true;
  /// A secondary orientation bin survives if it holds this fraction of the top bin.
  float rotation_secondary_ratio = 0.1f;

  /// Throws Error naming the first out-of-range option.
  void Check() const;
};

/// Keyframe keypoint `keyframe_index` (holding map point `point`) matched to
/// frame keypoint `frame_index`.
struct BowMatch {
  size_t keyframe_index = 0;
  size_t frame_index = 0;
  std::shared_ptr<MapPoint> point;
  int distance = 0;  ///< Hamming, bits.
};

/// Keypoint `index1` of keyframe 1 (point1) matched to `index2` of keyframe 2 (point2).
struct KeyFrameBowMatch {
  size_t index1 = 0;
  size_t index2 = 0;
  std::shared_ptr<MapPoint> point1;
  std::shared_ptr<MapPoint> point2;
  int distance = 0;
};

class BowMatcher {
 public:
  explicit BowMatcher(const BowMatcherOptions& options = {});
  const BowMatcherOptions& Options() const { return options_; }

  /// The keyframe's map points (not bad) to the frame's keypoints. The
  /// direct indices are those of the keyframe (KeyFrameDatabase::GetBow) and
  /// of the frame (OrbVocabulary::Compute), from the same vocabulary and level.
  /// Keypoints the frame already associates are candidates too: the caller
  /// decides what to overwrite. Sorted by frame_index.
  std::vector<BowMatch> SearchByBoW(const KeyFrame& keyframe, const bow::FeatureVector& keyframe_features,
                                    const Frame& frame, const bow::FeatureVector& frame_features) const {
    return SearchByBoW(keyframe, keyframe_features, frame.Features(), frame_features);
  }
  /// The same against any image's features (every keypoint a candidate), e.g.
  /// another keyframe's in loop closing, where keypoints without a point count.
  std::vector<BowMatch> SearchByBoW(const KeyFrame& keyframe, const bow::FeatureVector& keyframe_features,
                                    const FeatureSet& features, const bow::FeatureVector& feature_index) const;

  /// Loop closing: map points of keyframe 1 to map points of keyframe 2
  /// (keypoints without a point, or a bad one, are skipped on both sides).
  /// One-to-one, sorted by index1.
  std::vector<KeyFrameBowMatch> SearchByBoW(const KeyFrame& keyframe1, const bow::FeatureVector& features1,
                                            const KeyFrame& keyframe2,
                                            const bow::FeatureVector& features2) const;

 private:
  struct RawMatch {
    size_t index1 = 0;
    size_t index2 = 0;
    int distance = 0;
  };
  /// The matching core: candidates1/2 say which keypoints may take part,
  /// descriptors and angles come from the two feature sets.
  std::vector<RawMatch> Match(const FeatureSet& set1, const bow::FeatureVector& features1,
                              const std::vector<uint8_t>& usable1, const FeatureSet& set2,
                              const bow::FeatureVector& features2, const std::vector<uint8_t>& usable2) const;

  BowMatcherOptions options_;
};

}  // namespace fwslam
