#pragma once
// FrameTracker: Tracking's frame-to-map steps once a map exists (ORB-SLAM3's
// TrackWithMotionModel, TrackReferenceKeyFrame, TrackLocalMap), each ending in
// a motion-only BA of the frame:
//  - motion model: project the last frame's points from the predicted pose
//    (search radius doubled once when too few match);
//  - reference keyframe: BoW matching against it when a vocabulary exists,
//    else (or if that fails) a projection search of its points from the last pose;
//  - local map: the keyframes that see the frame's points plus their best
//    covisibles and spanning-tree neighbours (the local window), and every
//    point they see projected into the frame.
// The local window is kept between frames. Tracking thread only.

#include <memory>
#include <vector>

#include "fwslam/map/frame.h"
#include "fwslam/map/key_frame.h"
#include "fwslam/map/map_point.h"
#include "fwslam/matching/orb_matcher.h"
#include "fwslam/optimization/pose_optimization.h"
#include "fwslam/place_recognition/key_frame_database.h"
#include "fwslam/slam/frame_bow_cache.h"
#include "fwslam/slam/slam_options.h"

namespace fwslam {

class FrameTracker {
 public:
  /// `database` null: no BoW reference tracking.
  FrameTracker(const TrackingOptions& options, const ORBmatcherOptions& matcher,
               std::shared_ptr<KeyFrameDatabase> database);

  /// From the pose predicted_motion * last_frame.T_c_w().
  bool TrackWithMotionModel(Frame& frame, const Frame& last_frame, const SE3& predicted_motion,
                            const RotationPrior& prior);
  /// From the last frame's pose against `reference` (BoW first when there is
  /// a database and `bow`), projection search with radius_factor.
  bool TrackReferenceKeyFrame(Frame& frame, const KeyFrame& reference, const Frame& last_frame,
                              double radius_factor, const RotationPrior& prior, FrameBowCache* bow);
  /// Refreshes the local window around the frame's matches (*reference
  /// becomes the keyframe seeing most of them, if any) and tracks it.
  bool TrackLocalMap(Frame& frame, double radius_factor, const RotationPrior& prior,
                     std::shared_ptr<KeyFrame>* reference);
  /// Localization-only mode: tracking leaves the map points' visible/found
  /// counters alone (nothing of the map may change).
  void SetReadOnly(bool read_only) { read_only_ = read_only; }
  /// Inliers of the last local-map tracking (the keyframe policy reads it).
  int LastInliers() const { return last_inliers_; }

  /// The window after initialization: the two keyframes and all points.
  void SetLocalMap(std::vector<std::shared_ptr<KeyFrame>> keyframes, std::vector<std::shared_ptr<MapPoint>> points);
  void ClearLocalMap();

  /// Motion-only BA of the frame on its matches, outliers dropped; returns inliers.
  static int OptimizePose(Frame& frame, int min_inliers, const RotationPrior& prior);
  static void ClearAssociations(Frame& frame);

 private:
  bool TrackReferenceKeyFrameByBoW(Frame& frame, const KeyFrame& reference, const Frame& last_frame,
                                   const RotationPrior& prior, FrameBowCache& bow);
  /// Returns the keyframe seeing most of the frame's points (null: none).
  std::shared_ptr<KeyFrame> UpdateLocalMap(const Frame& frame);

  const TrackingOptions options_;
  const std::shared_ptr<KeyFrameDatabase> database_;  ///< Guarded by its own mutex.
  ORBmatcher matcher_;
  std::vector<std::shared_ptr<KeyFrame>> local_keyframes_;
  std::vector<std::shared_ptr<MapPoint>> local_points_;
  bool read_only_ = false;
  int last_inliers_ = 0;
};

}  // namespace fwslam
