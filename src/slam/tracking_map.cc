// Tracking against the map: motion model, reference keyframe, local map,
// motion-only BA and the keyframe insertion policy.

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

#include "fwslam/slam/tracking.h"
#include "map_optimization.h"

namespace fwslam {

void Tracking::ClearAssociations(Frame& frame) {
  for (size_t i = 0; i < frame.NumFeatures(); ++i) {
    if (frame.GetMapPoint(i)) frame.ClearMapPoint(i);
  }
}

int Tracking::OptimizePose(Frame& frame) {
  PoseOptimizationOptions options;
  options.min_inliers = settings_.tracking.min_pose_inliers;
  options.num_threads = 1;  // Six unknowns: threads cost more than they save.
  RotationPrior prior;
  if (measured_R_cur_last_ && frame.Id() == prior_frame_id_ && last_frame_) {
    prior = RotationPrior::FromInterFrame(*measured_R_cur_last_, last_frame_->T_c_w().rotation(),
                                          settings_.tracking.pose_sigma_rotation_prior_rad);
  }
  return OptimizeFramePose(frame, options, prior);
}

SE3 Tracking::PredictedMotion() const {
  SE3 motion = *velocity_;
  if (!measured_R_cur_last_) return motion;
  // Keep the velocity's predicted centre (in the last frame's coordinates),
  // swap in the measured rotation: flapping reverses the pitch rate every
  // half wing beat, which a constant-velocity rotation cannot follow.
  const Vec3 centre_in_last = -motion.rotation().transpose() * motion.translation();
  motion.linear() = *measured_R_cur_last_;
  motion.translation() = -(*measured_R_cur_last_) * centre_in_last;
  return motion;
}

bool Tracking::TrackWithMotionModel(Frame& frame) {
  const TrackingOptions& options = settings_.tracking;
  frame.SetPose(PredictedMotion() * last_frame_->T_c_w());
  ClearAssociations(frame);
  int matches = matcher_.SearchByProjection(frame, *last_frame_, options.motion_model_radius_px);
  if (matches < options.motion_model_min_matches) {
    ClearAssociations(frame);
    matches = matcher_.SearchByProjection(frame, *last_frame_, 2 * options.motion_model_radius_px);
  }
  if (matches < options.motion_model_min_matches) return false;
  return OptimizePose(frame) >= options.min_pose_inliers;
}

bool Tracking::TrackReferenceKeyFrame(Frame& frame, double radius_factor) {
  const TrackingOptions& options = settings_.tracking;
  if (!reference_keyframe_ || reference_keyframe_->IsBad() || !last_frame_ || !last_frame_->HasPose()) {
    return false;
  }
  if (database_ && TrackReferenceKeyFrameByBoW(frame)) return true;
  frame.SetPose(last_frame_->T_c_w());
  ClearAssociations(frame);
  const LocalMapSearchResult search =
      matcher_.SearchByProjection(frame, reference_keyframe_->GetMapPoints(), radius_factor);
  if (search.matched < options.motion_model_min_matches) return false;
  return OptimizePose(frame) >= options.min_pose_inliers;
}

bool Tracking::TrackReferenceKeyFrameByBoW(Frame& frame) {
  const TrackingOptions& options = settings_.tracking;
  frame.SetPose(last_frame_->T_c_w());
  ClearAssociations(frame);
  if (frame.NumFeatures() == 0) return false;
  // The newest keyframe may still wait in LocalMapping's queue: its BoW is computed here then.
  const std::shared_ptr<const BowFeatures> reference_bow = database_->GetOrComputeBow(*reference_keyframe_);
  BowMatcherOptions matcher_options;
  matcher_options.nn_ratio = options.bow_reference_nn_ratio;
  const std::vector<BowMatch> matches = BowMatcher(matcher_options)
                                            .SearchByBoW(*reference_keyframe_, reference_bow->features, frame,
                                                         FrameBow(frame).features);
  if (static_cast<int>(matches.size()) < options.bow_reference_min_matches) return false;
  for (const BowMatch& match : matches) frame.SetMapPoint(match.frame_index, match.point);
  if (OptimizePose(frame) >= options.min_pose_inliers) return true;
  ClearAssociations(frame);
  return false;
}

bool Tracking::TrackLocalMap(Frame& frame, double radius_factor) {
  UpdateLocalMap(frame);
  for (const std::shared_ptr<MapPoint>& point : frame.MapPoints()) {
    if (point && !point->IsBad()) point->IncreaseVisible();
  }
  const LocalMapSearchResult search = matcher_.SearchByProjection(frame, local_points_, radius_factor);
  for (const size_t index : search.visible) local_points_[index]->IncreaseVisible();
  const int inliers = OptimizePose(frame);
  for (const std::shared_ptr<MapPoint>& point : frame.MapPoints()) {
    if (point && !point->IsBad()) point->IncreaseFound();
  }
  last_inliers_ = inliers;
  return inliers >= settings_.tracking.local_map_min_inliers;
}

void Tracking::UpdateLocalMap(const Frame& frame) {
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
  if (ranked.empty()) return;
  std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second > b.second : a.first->Id() < b.first->Id();
  });
  reference_keyframe_ = ranked.front().first;

  const TrackingOptions& options = settings_.tracking;
  local_keyframes_.clear();
  std::unordered_set<KeyFrameId> included;
  for (const auto& entry : ranked) {
    if (local_keyframes_.size() >= options.max_local_keyframes) break;
    local_keyframes_.push_back(entry.first);
    included.insert(entry.first->Id());
  }
  // Their best covisibles and spanning-tree neighbours widen the window.
  const size_t first_order = local_keyframes_.size();
  for (size_t k = 0; k < first_order && local_keyframes_.size() < options.max_local_keyframes; ++k) {
    std::vector<std::shared_ptr<KeyFrame>> neighbours =
        local_keyframes_[k]->GetBestCovisibles(options.local_neighbours_per_keyframe);
    if (std::shared_ptr<KeyFrame> parent = local_keyframes_[k]->GetParent()) neighbours.push_back(parent);
    for (const std::shared_ptr<KeyFrame>& child : local_keyframes_[k]->GetChildren())
      neighbours.push_back(child);
    for (const std::shared_ptr<KeyFrame>& neighbour : neighbours) {
      if (local_keyframes_.size() >= options.max_local_keyframes) break;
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
}

bool Tracking::NeedNewKeyFrame(const Frame& frame) const {
  const TrackingOptions& options = settings_.tracking;
  const std::shared_ptr<Map> map = atlas_->ActiveMap();
  const int min_observations = map->NumKeyFrames() <= 2 ? 2 : 3;
  const int reference_points = reference_keyframe_->TrackedMapPoints(min_observations);
  // A keyframe made during a loop correction would be mapped with its
  // pre-correction pose among corrected neighbours.
  if (local_mapping_.IsPaused()) return false;
  const bool idle = local_mapping_.IsIdle();
  const bool interval_elapsed = frame.Timestamp() - last_keyframe_time_ >= options.max_keyframe_interval_s;
  const double ratio = behind_camera_ ? options.behind_camera_ref_ratio : options.ref_ratio;
  const bool weak = last_inliers_ < ratio * reference_points && last_inliers_ > options.keyframe_min_inliers;
  if (!((interval_elapsed || idle) && weak)) return false;
  if (idle) return true;
  // Monocular: do not queue behind a busy mapper; make it finish sooner instead.
  local_mapping_.InterruptBA();
  return false;
}

void Tracking::CreateNewKeyFrame(Frame& frame) {
  const std::shared_ptr<Map> map = atlas_->ActiveMap();
  const std::shared_ptr<KeyFrame> keyframe = map->CreateKeyFrame(frame);
  for (size_t i = 0; i < frame.NumFeatures(); ++i) {
    const std::shared_ptr<MapPoint>& point = frame.GetMapPoint(i);
    if (point && !point->IsBad() && !frame.IsOutlier(i)) map->AddObservation(keyframe, i, point);
  }
  keyframe_corrections_[keyframe->Id()] = current_R_virtual_real_;
  reference_keyframe_ = keyframe;
  last_keyframe_ = keyframe;
  last_keyframe_time_ = frame.Timestamp();
  local_mapping_.InsertKeyFrame({map, keyframe});
}

}  // namespace fwslam
