#pragma once
// Relocalizer (ORB-SLAM's Tracking::Relocalization, monocular): the frame's
// BoW finds candidate keyframes of the active map (KeyFrameDatabase,
// covisibility-group scoring) and their 2D-3D matches (SearchByBoW, ratio
// reloc_nn_ratio); per candidate, EPnP inside cv::solvePnPRansac gives a pose
// from the matches in the virtual pinhole camera, motion-only BA refines it on
// the PnP inliers, and a projection search of the candidate's local map (the
// candidate and its best covisibles) adds matches until the frame has
// reloc_min_inliers inliers or the candidate is dropped. Candidates are tried
// by decreasing group score; the first accepted one wins. Tracking thread only.

#include <functional>
#include <memory>
#include <vector>

#include "fwslam/core/timer.h"
#include "fwslam/map/frame.h"
#include "fwslam/map/map.h"
#include "fwslam/matching/orb_matcher.h"
#include "fwslam/optimization/pose_optimization.h"
#include "fwslam/place_recognition/bow_matcher.h"
#include "fwslam/place_recognition/key_frame_database.h"
#include "fwslam/slam/frame_bow_cache.h"
#include "fwslam/slam/slam_options.h"

namespace fwslam {

class Relocalizer {
 public:
  /// `database` must not be null.
  Relocalizer(const TrackingOptions& options, const ORBmatcherOptions& matcher,
              std::shared_ptr<KeyFrameDatabase> database);

  /// The keyframe of `map` the frame was relocalized against (the frame then
  /// holds its pose and matches), or null (the frame is left as it came).
  std::shared_ptr<KeyFrame> Relocalize(Frame& frame, const Map& map, const RotationPrior& prior, FrameBowCache& bow);
  /// The same over the keyframes of any of `maps` (after loading an atlas, the
  /// first frames may be in any loaded map).
  std::shared_ptr<KeyFrame> Relocalize(Frame& frame, const std::vector<std::shared_ptr<Map>>& maps,
                                       const RotationPrior& prior, FrameBowCache& bow);

  /// Times of every attempt on a frame with features (query = BoW +
  /// candidates + BoW matching, pnp, optimize = motion-only BA + projection
  /// searches, total), ms.
  const StageStatistics& AttemptStatistics() const { return attempt_stats_; }
  /// The same stages, successful relocalizations only.
  const StageStatistics& SuccessStatistics() const { return success_stats_; }

 private:
  /// Candidates for which `in_scope` holds are tried.
  std::shared_ptr<KeyFrame> RelocalizeIn(Frame& frame, const std::function<bool(KeyFrameId)>& in_scope,
                                         const RotationPrior& prior, FrameBowCache& bow);
  /// Pose and inliers of one candidate (PnP, motion-only BA, projection search).
  int RelocalizeAgainst(Frame& frame, const KeyFrame& candidate, const std::vector<BowMatch>& matches,
                        const RotationPrior& prior, double* pnp_ms, double* optimize_ms);

  const TrackingOptions options_;
  const std::shared_ptr<KeyFrameDatabase> database_;  ///< Guarded by its own mutex.
  ORBmatcher matcher_;
  StageStatistics attempt_stats_;
  StageStatistics success_stats_;
};

}  // namespace fwslam
