#pragma once
// The place-recognition half of relocalization in one call: BoW candidates
// from the KeyFrameDatabase, then SearchByBoW against each, keeping the
// candidates with enough matches. Tracking does the geometric half (PnP
// RANSAC, motion-only BA, projection search, acceptance) on what this returns.
//
// Typical use (Tracking; `vocabulary` and `database` shared with LocalMapping):
//   const BowFeatures frame_bow = vocabulary->Compute(frame.Features());
//   for (const RelocalizationCandidate& c : QueryRelocalization(*database, frame, frame_bow)) {
//     // c.matches[i]: c.place.keyframe's keypoint keyframe_index (map point
//     // `point`) <-> frame keypoint frame_index: 2D-3D pairs for PnP RANSAC.
//   }
// Reference-keyframe tracking uses the matcher directly, with ratio 0.7:
//   BowMatcher(ref_options).SearchByBoW(*ref, database->GetOrComputeBow(*ref)->features,
//                                        frame, frame_bow.features);
// LocalMapping: database->Add(keyframe, frame_bow) (or Add(keyframe) to
// compute it), and database->Erase(id) next to Map::EraseKeyFrame(id).

#include <vector>

#include "fwslam/map/frame.h"
#include "fwslam/place_recognition/bow_matcher.h"
#include "fwslam/place_recognition/key_frame_database.h"
#include "fwslam/place_recognition/orb_vocabulary.h"

namespace fwslam {

struct RelocalizationQueryOptions {
  /// Candidates with fewer BoW matches are dropped before PnP (ORB-SLAM: 15;
  /// a 6-dof PnP RANSAC needs a margin of inliers over its 4-point samples).
  int min_matches = 15;
  /// Matcher settings for this search (ORB-SLAM: ratio 0.75, orientation check).
  BowMatcherOptions matcher;

  /// Throws Error naming the first out-of-range option.
  void Check() const;
};

struct RelocalizationCandidate {
  PlaceCandidate place;          ///< Keyframe and BoW scores.
  std::vector<BowMatch> matches; ///< Keyframe map points -> frame keypoints.
};

/// Candidates for `frame` (BoW `frame_bow`, from database.Vocabulary()) by
/// decreasing group score, each with >= options.min_matches matches.
std::vector<RelocalizationCandidate> QueryRelocalization(const KeyFrameDatabase& database, const Frame& frame,
                                                         const BowFeatures& frame_bow,
                                                         const RelocalizationQueryOptions& options = {});

}  // namespace fwslam
