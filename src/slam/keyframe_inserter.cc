#include "fwslam/slam/keyframe_inserter.h"

namespace fwslam {

KeyFrameInserter::KeyFrameInserter(const TrackingOptions& options, KeyFrameMapper& mapper)
    : options_(options), mapper_(mapper) {}

bool KeyFrameInserter::NeedNewKeyFrame(const Frame& frame, const Map& map, const KeyFrame& reference,
                                       int inliers) {
  const int min_observations = map.NumKeyFrames() <= 2 ? 2 : 3;
  const int reference_points = reference.TrackedMapPoints(min_observations);
  // A keyframe made during a loop correction would be mapped with its
  // pre-correction pose among corrected neighbours.
  if (mapper_.IsPaused()) return false;
  const bool idle = mapper_.IsIdle();
  const bool interval_elapsed = frame.Timestamp() - last_keyframe_time_ >= options_.max_keyframe_interval_s;
  const double ratio = behind_camera_ ? options_.behind_camera_ref_ratio : options_.ref_ratio;
  const bool weak = inliers < ratio * reference_points && inliers > options_.keyframe_min_inliers;
  if (!((interval_elapsed || idle) && weak)) return false;
  if (idle) return true;
  // Monocular: do not queue behind a busy mapper; make it finish sooner instead.
  mapper_.InterruptBA();
  return false;
}

std::shared_ptr<KeyFrame> KeyFrameInserter::CreateNewKeyFrame(const Frame& frame, const std::shared_ptr<Map>& map) {
  const std::shared_ptr<KeyFrame> keyframe = map->CreateKeyFrame(frame);
  for (size_t i = 0; i < frame.NumFeatures(); ++i) {
    const std::shared_ptr<MapPoint>& point = frame.GetMapPoint(i);
    if (point && !point->IsBad() && !frame.IsOutlier(i)) map->AddObservation(keyframe, i, point);
  }
  last_keyframe_time_ = frame.Timestamp();
  mapper_.InsertKeyFrame({map, keyframe});
  return keyframe;
}

void KeyFrameInserter::InsertInitialKeyFrames(const std::shared_ptr<Map>& map, const std::shared_ptr<KeyFrame>& first,
                                              const std::shared_ptr<KeyFrame>& second) {
  mapper_.InsertKeyFrame({map, first});
  mapper_.InsertKeyFrame({map, second});
  last_keyframe_time_ = second->Timestamp();
}

}  // namespace fwslam
