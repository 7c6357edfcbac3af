#pragma once
// KeyFrameInserter: ORB-SLAM3's monocular keyframe policy and the hand-over
// of new keyframes to local mapping. A keyframe is made when the frame tracks
// fewer than ref_ratio of its reference keyframe's points (behind_camera_ref_ratio
// while a live camera's frames fall behind) but still keyframe_min_inliers,
// and either the mapper is idle or max_keyframe_interval_s has passed; a busy
// mapper is asked to finish sooner instead of queueing (monocular), and no
// keyframe is made while a loop correction holds the mapper. Tracking thread only.

#include <memory>

#include "fwslam/map/frame.h"
#include "fwslam/map/key_frame.h"
#include "fwslam/map/map.h"
#include "fwslam/slam/mapper_interfaces.h"
#include "fwslam/slam/slam_options.h"

namespace fwslam {

class KeyFrameInserter {
 public:
  /// `mapper` must outlive this.
  KeyFrameInserter(const TrackingOptions& options, KeyFrameMapper& mapper);

  /// Whether `frame` (tracked with `inliers` local-map inliers against
  /// `reference` of `map`) should become a keyframe.
  bool NeedNewKeyFrame(const Frame& frame, const Map& map, const KeyFrame& reference, int inliers);
  /// Makes the keyframe in `map` with the frame's inlier observations and
  /// hands it to the mapper (deterministic mode: mapped before returning).
  std::shared_ptr<KeyFrame> CreateNewKeyFrame(const Frame& frame, const std::shared_ptr<Map>& map);
  /// Hands the two keyframes of a new map to the mapper.
  void InsertInitialKeyFrames(const std::shared_ptr<Map>& map, const std::shared_ptr<KeyFrame>& first,
                              const std::shared_ptr<KeyFrame>& second);
  /// A live camera's frames are falling behind (System sets it before each frame).
  void SetBehindCamera(bool behind) { behind_camera_ = behind; }

 private:
  const TrackingOptions options_;
  KeyFrameMapper& mapper_;
  double last_keyframe_time_ = 0.0;  ///< Of the last keyframe made (any map), s.
  bool behind_camera_ = false;
};

}  // namespace fwslam
