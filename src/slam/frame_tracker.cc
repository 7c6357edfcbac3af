#include "fwslam/slam/frame_tracker.h"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

#include "fwslam/place_recognition/bow_matcher.h"
#include "map_optimization.h"

namespace fwslam {

FrameTracker::FrameTracker(const TrackingOptions& options, const ORBmatcherOptions& matcher,
                           std::shared_ptr<KeyFrameDatabase> database)
    : options_(options), database_(std::move(database)), matcher_(matcher) {}

void FrameTracker::ClearAssociations(Frame& frame) {
  for (size_t i = 0; i < frame.NumFeatures(); ++i) {
    if (frame.GetMapPoint(i)) frame.ClearMapPoint(i);
  }
}

int FrameTracker::OptimizePose(Frame& frame, int min_inliers, const RotationPrior& prior) {
  PoseOptimizationOptions options;
  options.min_inliers = min_inliers;
  options.num_threads = 1;  // Six unknowns: threads cost more than they save.
  return OptimizeFramePose(frame, options, prior);
}

bool FrameTracker::TrackWithMotionModel(Frame& frame, const Frame& last_frame, const SE3& predicted_motion,
                                        const RotationPrior& prior) {
  frame.SetPose(predicted_motion * last_frame.T_c_w());
  ClearAssociations(frame);
  int matches = matcher_.SearchByProjection(frame, last_frame, options_.motion_model_radius_px);
  if (matches < options_.motion_model_min_matches) {
    ClearAssociations(frame);
    matches = matcher_.SearchByProjection(frame, last_frame, 2 * options_.motion_model_radius_px);
  }
  if (matches < options_.motion_model_min_matches) return false;
  return OptimizePose(frame, options_.min_pose_inliers, prior) >= options_.min_pose_inliers;
}

bool FrameTracker::TrackReferenceKeyFrame(Frame& frame, const KeyFrame& reference, const Frame& last_frame,
                                          double radius_factor, const RotationPrior& prior, FrameBowCache* bow) {
  if (database_ && bow && TrackReferenceKeyFrameByBoW(frame, reference, last_frame, prior, *bow)) return true;
  frame.SetPose(last_frame.T_c_w());
  ClearAssociations(frame);
  const LocalMapSearchResult search = matcher_.SearchByProjection(frame, reference.GetMapPoints(), radius_factor);
  if (search.matched < options_.motion_model_min_matches) return false;
  return OptimizePose(frame, options_.min_pose_inliers, prior) >= options_.min_pose_inliers;
}

bool FrameTracker::TrackReferenceKeyFrameByBoW(Frame& frame, const KeyFrame& reference, const Frame& last_frame,
                                               const RotationPrior& prior, FrameBowCache& bow) {
  frame.SetPose(last_frame.T_c_w());
  ClearAssociations(frame);
  if (frame.NumFeatures() == 0) return false;
  // The newest keyframe may still wait in LocalMapping's queue: its BoW is computed here then.
  const std::shared_ptr<const BowFeatures> reference_bow = database_->GetOrComputeBow(reference);
  BowMatcherOptions matcher_options;
  matcher_options.nn_ratio = options_.bow_reference_nn_ratio;
  const std::vector<BowMatch> matches =
      BowMatcher(matcher_options).SearchByBoW(reference, reference_bow->features, frame, bow.Of(frame).features);
  if (static_cast<int>(matches.size()) < options_.bow_reference_min_matches) return false;
  for (const BowMatch& match : matches) frame.SetMapPoint(match.frame_index, match.point);
  if (OptimizePose(frame, options_.min_pose_inliers, prior) >= options_.min_pose_inliers) return true;
  ClearAssociations(frame);
  return false;
}

bool FrameTracker::TrackLocalMap(Frame& frame, double radius_factor, const RotationPrior& prior,
                                 std::shared_ptr<KeyFrame>* reference) {
  if (std::shared_ptr<KeyFrame> best = UpdateLocalMap(frame)) *reference = std::move(best);
  if (!read_only_) {
    for (const std::shared_ptr<MapPoint>& point : frame.MapPoints()) {
      if (point && !point->IsBad()) point->IncreaseVisible();
    }
  }
  const LocalMapSearchResult search = matcher_.SearchByProjection(frame, local_points_, radius_factor);
  if (!read_only_) {
    for (const size_t index : search.visible) local_points_[index]->IncreaseVisible();
  }
  const int inliers = OptimizePose(frame, options_.min_pose_inliers, prior);
  if (!read_only_) {
    for (const std::shared_ptr<MapPoint>& point : frame.MapPoints()) {
      if (point && !point->IsBad()) point->IncreaseFound();
    }
  }
  last_inliers_ = inliers;
  return inliers >= options_.local_map_min_inliers;
}

void FrameTracker::SetLocalMap(std::vector<std::shared_ptr<KeyFrame>> keyframes,
                               std::vector<std::shared_ptr<MapPoint>> points) {
  local_keyframes_ = std::move(keyframes);
  local_points_ = std::move(points);
}

void FrameTracker::ClearLocalMap() {
  local_keyframes_.clear();
  local_points_.clear();
}

std::shared_ptr<KeyFrame> FrameTracker::UpdateLocalMap(const Frame& frame) {
  // Keyframes that see the frame's points, by how many they see. Each
  // keyframe's weak reference is locked once, not once per observation (a
  // frame has ~1000 observations of a few dozen keyframes at 1080p).
  struct Seen {
    std::shared_ptr<KeyFrame> keyframe;  ///< Null when expired or bad.
    int count = 0;
  };
  std::unordered_map<KeyFrameId, Seen> counts;
  for (const std::shared_ptr<MapPoint>& point : frame.MapPoints()) {
    if (!point || point->IsBad()) continue;
    for (const auto& [id, observation] : point->Observations()) {
      const auto [it, inserted] = counts.try_emplace(id);
      if (inserted) {
        it->second.keyframe = observation.keyframe.lock();
        if (it->second.keyframe && it->second.keyframe->IsBad()) it->second.keyframe.reset();
      }
      ++it->second.count;
    }
  }
  std::vector<std::pair<std::shared_ptr<KeyFrame>, int>> ranked;
  ranked.reserve(counts.size());
  for (auto& [id, seen] : counts) {
    if (seen.keyframe) ranked.emplace_back(std::move(seen.keyframe), seen.count);
  }
  if (ranked.empty()) return nullptr;
  std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second > b.second : a.first->Id() < b.first->Id();
  });

  local_keyframes_.clear();
  std::unordered_set<KeyFrameId> included;
  for (const auto& entry : ranked) {
    if (local_keyframes_.size() >= options_.max_local_keyframes) break;
    local_keyframes_.push_back(entry.first);
    included.insert(entry.first->Id());
  }
  // Their best covisibles and spanning-tree neighbours widen the window.
  const size_t first_order = local_keyframes_.size();
  for (size_t k = 0; k < first_order && local_keyframes_.size() < options_.max_local_keyframes; ++k) {
    std::vector<std::shared_ptr<KeyFrame>> neighbours =
        local_keyframes_[k]->GetBestCovisibles(options_.local_neighbours_per_keyframe);
    if (std::shared_ptr<KeyFrame> parent = local_keyframes_[k]->GetParent()) neighbours.push_back(parent);
    for (const std::shared_ptr<KeyFrame>& child : local_keyframes_[k]->GetChildren()) neighbours.push_back(child);
    for (const std::shared_ptr<KeyFrame>& neighbour : neighbours) {
      if (local_keyframes_.size() >= options_.max_local_keyframes) break;
      if (!neighbour || neighbour->IsBad() || !included.insert(neighbour->Id()).second) continue;
      local_keyframes_.push_back(neighbour);
    }
  }

  // Membership only (the order comes from the keyframes): a hash set, not a
  // tree of a few thousand nodes per frame, sized by the last local map.
  std::unordered_set<MapPointId> seen;
  seen.reserve(local_points_.size());
  local_points_.clear();
  for (const std::shared_ptr<KeyFrame>& keyframe : local_keyframes_) {
    for (const std::shared_ptr<MapPoint>& point : keyframe->GetMapPoints()) {
      if (seen.insert(point->Id()).second) local_points_.push_back(point);
    }
  }
  return ranked.front().first;
}

}  // namespace fwslam
