// Tracking: the state machine over its parts (see tracking.h).

#include "fwslam/slam/tracking.h"

#include <limits>

#include <vector>

#include "fwslam/core/error.h"
#include "fwslam/slam/stabilizer_rotation.h"

namespace fwslam {
namespace {

ScaleMonitorOptions ScaleCheckOptions(const TrackingOptions& tracking) {
  ScaleMonitorOptions options;
  options.window_s = tracking.scale_check_window_s;
  options.max_change = tracking.scale_check_max_change;
  return options;
}

MonocularInitializer::Options InitializerOptions(const SystemSettings& settings) {
  MonocularInitializer::Options options;
  options.tracking = settings.tracking;
  options.matcher = settings.matcher;
  options.seed = settings.system.seed;
  options.covisibility_min_weight = settings.mapping.covisibility_min_weight;
  options.ba_threads = settings.system.deterministic ? 1 : settings.mapping.ceres_threads;
  return options;
}

}  // namespace

const char* ToString(TrackingState state) {
  switch (state) {
    case TrackingState::kNotInitialized:
      return "NOT_INITIALIZED";
    case TrackingState::kOk:
      return "OK";
    case TrackingState::kRecentlyLost:
      return "RECENTLY_LOST";
    case TrackingState::kLost:
      return "LOST";
  }
  return "UNKNOWN";
}

Tracking::Tracking(const SystemSettings& settings, std::shared_ptr<Atlas> atlas, KeyFrameMapper& mapper,
                   std::shared_ptr<KeyFrameDatabase> database)
    : options_(settings.tracking),
      camera_(settings.camera),
      deterministic_(settings.system.deterministic),
      use_stabilizer_rotation_prior_(settings.system.use_stabilizer_rotation_prior),
      atlas_(std::move(atlas)),
      database_(std::move(database)),
      initializer_(InitializerOptions(settings), atlas_, recorder_),
      frame_tracker_(settings.tracking, settings.matcher, database_),
      keyframe_inserter_(settings.tracking, mapper),
      odometry_(VisualOdometryOptions{}, settings.matcher),
      scale_monitor_(ScaleCheckOptions(settings.tracking)) {
  settings.Check();
  if (!atlas_) throw Error("Tracking: null Atlas");
  if (database_) {
    relocalizer_.emplace(options_, settings.matcher, database_);
    frame_bow_.emplace(database_->Vocabulary());
  }
  SetLocalizationOnly(settings.system.localization_only);
}

void Tracking::SetLocalizationOnly(bool on) {
  localization_only_ = on;
  frame_tracker_.SetReadOnly(on);
}

StageStatistics Tracking::RelocalizationAttemptStatistics() const {
  return relocalizer_ ? relocalizer_->AttemptStatistics() : StageStatistics{};
}

StageStatistics Tracking::RelocalizationStatistics() const {
  return relocalizer_ ? relocalizer_->SuccessStatistics() : StageStatistics{};
}

Frame Tracking::MakeFrame(const PreprocessedFrame& input, FrameFeatures features) {
  const FrameId id(next_frame_id_++);
  Frame frame = input.undistorted ? Frame(id, input.timestamp, std::move(features), camera_->Intrinsics(),
                                          input.grey.cols, input.grey.rows)
                                  : Frame(id, input.timestamp, std::move(features), *camera_);
  frame.SetR_virtual_real(input.R_virtual_real);
  return frame;
}

TrackedFrame Tracking::Track(ExtractedFrame extracted) {
  const PreprocessedFrame& input = extracted.input;
  TrackedFrame result;
  result.index = input.index;
  result.timestamp = input.timestamp;
  Timer timer;
  Frame frame = MakeFrame(input, std::move(extracted.features));
  // Extraction proper (in its stage's thread when pipelined) and the frame's
  // construction here (keypoint undistortion, grid).
  result.times.Add("extract", extracted.extract_ms + timer.ElapsedMs());
  motion_model_.SetMeasuredRotation(MeasuredRotationFromLastFrame(input));
  result.rotation_prior_used = motion_model_.MeasuredRotation().has_value();
  result.num_features = static_cast<int>(frame.NumFeatures());
  if (input.diagnostics.flapping.flapping) result.flapping_hz = input.diagnostics.flapping.frequency_hz;
  timer.Restart();
  const size_t record = recorder_.Add(frame.Timestamp(), input.R_virtual_real);

  // Threaded: a loop correction or a BA write-back never lands in the middle
  // of a tracked frame, whose pose would then mix moved and unmoved points
  // (and whose offset to its reference keyframe would be wrong). Deterministic
  // mode maps inside the keyframe insertion in this thread, and initialization
  // takes the lock itself: no lock there.
  std::unique_lock<std::mutex> snapshot;
  if (!deterministic_ && state_ != TrackingState::kNotInitialized && state_ != TrackingState::kLost)
    snapshot = LockActiveMap();
  if (last_frame_) FollowMapCorrection(*last_frame_, last_frame_reference_, last_frame_offset_);

  Step step = state_ == TrackingState::kNotInitialized || state_ == TrackingState::kLost
                        ? Initialize(frame, record)
                        : TrackAgainstMap(frame, CurrentRotationPrior());
  if (step.relocalized) {
    // The last frame is the coasting guess, not a measurement: the velocity
    // measured before the loss (kept while coasting) predicts the next frame.
  } else if (step.tracked && !step.initialized_now && last_frame_ && last_frame_->HasPose()) {
    motion_model_.Update(frame.T_c_w(), last_frame_->T_w_c(), frame.Timestamp() - last_frame_->Timestamp());
  }
  // A keyframe waits for a frame tracked from the relocalized one (ORB-SLAM
  // waits longer; the next frame's own checks suffice here).
  if (step.tracked && !step.initialized_now && !step.relocalized && reference_keyframe_ && !localization_only_) {
    if (const std::shared_ptr<KeyFrame> keyframe = InsertKeyFrameIfNeeded(frame)) {
      if (CheckScale(*keyframe, input.index, &result)) step.tracked = false;
    }
  }
  if (localization_only_ && step.tracked && !step.odometry) odometry_.Observe(frame.Timestamp(), frame.T_c_w());
  RecordFrame(frame, record, step.tracked, &result);
  result.relocalized = step.relocalized;
  result.from_odometry = step.odometry;
  result.times.Add("track", timer.ElapsedMs());
  if (extracted.preprocess_ms) result.times.Add("preprocess", *extracted.preprocess_ms);
  KeepAsLastFrame(std::move(frame), record, input.index, step.tracked);
  motion_model_.SetMeasuredRotation(std::nullopt);
  stats_.Add(result.times);
  return result;
}

std::unique_lock<std::mutex> Tracking::LockActiveMap() const {
  for (;;) {
    const std::shared_ptr<Map> map = atlas_->ActiveMap();
    std::unique_lock<std::mutex> lock(map->UpdateMutex());
    // A merge switches the active map under the old one's lock: if it did
    // while we waited, the merged map is the one to hold.
    if (atlas_->ActiveMap() == map) return lock;
  }
}

RotationPrior Tracking::CurrentRotationPrior() const {
  const std::optional<Mat3>& measured = motion_model_.MeasuredRotation();
  if (!measured || !last_frame_) return {};
  return RotationPrior::FromInterFrame(*measured, last_frame_->T_c_w().rotation(),
                                       options_.pose_sigma_rotation_prior_rad);
}

Tracking::Step Tracking::Initialize(Frame& frame, size_t record) {
  state_ = TrackingState::kNotInitialized;
  if (localization_only_) {
    // Nothing new: only the maps there are.
    if (!relocalizer_) return {};
    return RelocalizeIntoLoadedMaps(frame).value_or(Step{});
  }
  if (relocalize_into_loaded_maps_) {
    if (atlas_->ActiveMap()->NumKeyFrames() != 0) {
      relocalize_into_loaded_maps_ = false;  // A map of this flight exists: joining is merging's job.
    } else if (std::optional<Step> step = RelocalizeIntoLoadedMaps(frame)) {
      return *step;
    }
  }
  const std::optional<InitialMap> initial = initializer_.Initialize(frame, record);
  if (!initial) return {};
  keyframe_inserter_.InsertInitialKeyFrames(initial->map, initial->first, initial->second);
  reference_keyframe_ = initial->second;
  // After the insertion: deterministic mode has mapped both keyframes by now.
  frame_tracker_.SetLocalMap({initial->first, initial->second}, initial->map->GetAllMapPoints());
  motion_model_.Reset();
  scale_monitor_.Reset();
  map_initialized_at_ = frame.Timestamp();
  state_ = TrackingState::kOk;
  ++num_initializations_;
  Step step;
  step.tracked = true;
  step.initialized_now = true;
  return step;
}

std::optional<Tracking::Step> Tracking::RelocalizeIntoLoadedMaps(Frame& frame) {
  const std::shared_ptr<Map> empty = atlas_->ActiveMap();
  std::vector<std::shared_ptr<Map>> loaded;
  for (const std::shared_ptr<Map>& map : atlas_->GetAllMaps()) {
    if (map->NumKeyFrames() > 0) loaded.push_back(map);
  }
  if (loaded.empty()) return std::nullopt;
  std::shared_ptr<KeyFrame> found = relocalizer_->Relocalize(frame, loaded, {}, *frame_bow_);
  if (!found) return std::nullopt;
  std::shared_ptr<Map> map;
  for (const std::shared_ptr<Map>& candidate : loaded) {
    if (candidate->HasKeyFrame(found->Id())) map = candidate;
  }
  atlas_->SetActiveMap(map->Id());
  if (map != empty && empty->NumKeyFrames() == 0) atlas_->EraseMap(empty->Id());
  relocalize_into_loaded_maps_ = false;
  // A loaded map is not young: the scale check's young-map drop must not
  // apply to it, and nothing observed before belongs to it.
  scale_monitor_.Reset();
  map_initialized_at_ = -std::numeric_limits<double>::infinity();
  odometry_.Reset();
  reference_keyframe_ = std::move(found);
  if (!frame_tracker_.TrackLocalMap(frame, options_.recovered_radius_factor, {}, &reference_keyframe_)) {
    // Not confirmed by the local map: stay in the loaded map, lost for now.
    state_ = TrackingState::kRecentlyLost;
    lost_since_ = frame.Timestamp();
    return Step{};
  }
  motion_model_.Reset();
  state_ = TrackingState::kOk;
  ++num_relocalizations_;
  Step step;
  step.tracked = true;
  step.relocalized = true;
  return step;
}

Tracking::Step Tracking::TrackAgainstMap(Frame& frame, const RotationPrior& prior) {
  const bool recovering = state_ == TrackingState::kRecentlyLost;
  bool ok = false;
  bool relocalized = false;
  if (!recovering && motion_model_.HasVelocity() && last_frame_) {
    ok = frame_tracker_.TrackWithMotionModel(
        frame, *last_frame_, motion_model_.PredictedMotion(frame.Timestamp() - last_frame_->Timestamp()), prior);
  }
  if (!ok && recovering && relocalizer_) {
    if (std::shared_ptr<KeyFrame> found = relocalizer_->Relocalize(frame, *atlas_->ActiveMap(), prior, *frame_bow_)) {
      reference_keyframe_ = std::move(found);
      ok = relocalized = true;
    }
  }
  if (!ok && reference_keyframe_ && !reference_keyframe_->IsBad() && last_frame_ && last_frame_->HasPose()) {
    ok = frame_tracker_.TrackReferenceKeyFrame(
        frame, *reference_keyframe_, *last_frame_,
        recovering ? options_.recovery_reference_radius_factor : options_.reference_radius_factor, prior,
        frame_bow_ ? &*frame_bow_ : nullptr);
  }
  if (ok) {
    ok = frame_tracker_.TrackLocalMap(
        frame, recovering ? options_.recovered_radius_factor : options_.local_map_radius_factor, prior,
        &reference_keyframe_);
  }
  if (!ok && localization_only_ && last_frame_ && last_frame_->HasPose() && reference_keyframe_) {
    if (!recovering) {
      state_ = TrackingState::kRecentlyLost;
      lost_since_ = frame.Timestamp();
    }
    return TrackByOdometry(frame);
  }
  Step step;
  step.relocalized = relocalized && ok;
  if (step.relocalized) ++num_relocalizations_;
  if (ok) {
    state_ = TrackingState::kOk;
    step.tracked = true;
  } else if (!recovering) {
    state_ = TrackingState::kRecentlyLost;
    lost_since_ = frame.Timestamp();
  } else if (frame.Timestamp() - lost_since_ > options_.recently_lost_seconds && !localization_only_) {
    HandleLost(frame.Timestamp());
  }
  return step;
}

Tracking::Step Tracking::TrackByOdometry(Frame& frame) {
  FrameTracker::ClearAssociations(frame);
  const std::optional<Mat3> predicted =
      motion_model_.HasVelocity()
          ? std::optional<Mat3>(motion_model_.VelocityOver(frame.Timestamp() - last_frame_->Timestamp()).linear())
          : std::nullopt;
  frame.SetPose(odometry_.Estimate(*last_frame_, frame, motion_model_.MeasuredRotation(), predicted));
  Step step;
  step.tracked = true;
  step.odometry = true;
  return step;
}

std::shared_ptr<KeyFrame> Tracking::InsertKeyFrameIfNeeded(Frame& frame) {
  // In deterministic mode a loop may be closed inside the insertion.
  const std::shared_ptr<KeyFrame> reference = reference_keyframe_;
  const KeyFrameOffset offset = KeyFrameOffset::Measure(frame.T_c_w(), *reference);
  const std::shared_ptr<Map> map = atlas_->ActiveMap();
  std::shared_ptr<KeyFrame> made;
  if (keyframe_inserter_.NeedNewKeyFrame(frame, *map, *reference, frame_tracker_.LastInliers())) {
    made = keyframe_inserter_.CreateNewKeyFrame(frame, map);
    reference_keyframe_ = made;
  }
  FollowMapCorrection(frame, reference, offset);
  return made;
}

void Tracking::FinishFlight() {
  if (localization_only_ || state_ != TrackingState::kOk || !last_frame_ || last_frame_index_ < 0) return;
  if (!reference_keyframe_ || reference_keyframe_->IsBad() ||
      reference_keyframe_->Timestamp() == last_frame_->Timestamp())
    return;
  if (frame_tracker_.LastInliers() <= options_.keyframe_min_inliers) return;
  // As in Track: deterministic mode maps inside the insertion, in this thread.
  std::unique_lock<std::mutex> snapshot;
  if (!deterministic_) snapshot = LockActiveMap();
  FollowMapCorrection(*last_frame_, last_frame_reference_, last_frame_offset_);
  reference_keyframe_ = keyframe_inserter_.CreateNewKeyFrame(*last_frame_, atlas_->ActiveMap());
}

bool Tracking::CheckScale(const KeyFrame& keyframe, int frame_index, TrackedFrame* result) {
  std::vector<double> depths;
  const SE3 T_c_w = keyframe.T_c_w();
  for (const std::shared_ptr<MapPoint>& point : keyframe.GetMapPoints()) {
    if (!point->IsBad()) depths.push_back((T_c_w * point->Position()).z());
  }
  const std::shared_ptr<Map> map = atlas_->ActiveMap();
  result->scale_check =
      scale_monitor_.AddKeyFrame(map->Id(), keyframe.Timestamp(), keyframe.CameraCenter(), Median(depths));
  if (!result->scale_check || !result->scale_check->collapse) return false;
  ScaleCollapse collapse;
  collapse.frame_index = frame_index;
  collapse.check = *result->scale_check;
  // Only a shrinking young map is dropped: a growing one may be a launch
  // (speeding up while climbing) and is only reported.
  collapse.map_dropped = collapse.check.speed_ratio < 1.0 &&
                         keyframe.Timestamp() - map_initialized_at_ <= options_.scale_check_reset_within_s;
  scale_collapses_.push_back(collapse);
  if (!collapse.map_dropped) return false;
  // A silent failure is worse than a lost track: its geometry was wrong from
  // the start, so none of its frames is kept.
  HandleLost(keyframe.Timestamp(), true);
  return true;
}

void Tracking::RecordFrame(Frame& frame, size_t record, bool tracked, TrackedFrame* result) {
  if (tracked && reference_keyframe_) {
    recorder_.MarkTracked(record, atlas_->ActiveMap()->Id(), *reference_keyframe_, frame.T_c_w());
    result->T_c_w = RealFromVirtual(frame.T_c_w(), frame.R_virtual_real());
    result->map = atlas_->ActiveMap()->Id();
    if (first_tracked_index_ < 0) first_tracked_index_ = result->index;
    result->num_map_matches = frame.NumTrackedPoints();
  } else if (state_ == TrackingState::kRecentlyLost && last_frame_ && last_frame_->HasPose()) {
    // Keep coasting on the motion model so the next search starts near the truth.
    frame.SetPose(motion_model_.HasVelocity()
                      ? motion_model_.VelocityOver(frame.Timestamp() - last_frame_->Timestamp()) * last_frame_->T_c_w()
                      : last_frame_->T_c_w());
    for (size_t i = 0; i < frame.NumFeatures(); ++i) frame.ClearMapPoint(i);
  }
  result->state = state_;
  const std::shared_ptr<Map> map = atlas_->ActiveMap();
  result->map_keyframes = map->NumKeyFrames();
  result->map_points = map->NumMapPoints();
}

void Tracking::KeepAsLastFrame(Frame frame, size_t record, int index, bool tracked) {
  if (state_ == TrackingState::kNotInitialized || state_ == TrackingState::kLost || !frame.HasPose()) {
    last_frame_index_ = -1;
    return;
  }
  const FrameRecord& recorded = recorder_.At(record);
  last_frame_ = std::move(frame);
  last_frame_index_ = tracked ? index : -1;
  last_frame_reference_ = recorded.tracked ? reference_keyframe_ : nullptr;
  last_frame_offset_ = recorded.offset;
}

std::optional<Mat3> Tracking::MeasuredRotationFromLastFrame(const PreprocessedFrame& input) const {
  if (!use_stabilizer_rotation_prior_ || !input.diagnostics.rotation_valid) return std::nullopt;
  if (!last_frame_ || last_frame_index_ < 0 || last_frame_index_ != input.index - 1) return std::nullopt;
  return VirtualInterFrameRotation(input.R_virtual_real, input.diagnostics.R_cur_prev, last_frame_->R_virtual_real());
}

void Tracking::FollowMapCorrection(Frame& frame, const std::shared_ptr<KeyFrame>& reference,
                                   const KeyFrameOffset& offset) {
  const std::shared_ptr<Map> map = atlas_->ActiveMap();
  const int changes = map->BigChangeCount();
  // The map tracked so far was merged into the active one: moved into its frame.
  const bool merged = map->Id() != big_change_map_ && map->Absorbed(big_change_map_);
  const bool moved = (map->Id() == big_change_map_ && changes != big_changes_seen_) || merged;
  big_change_map_ = map->Id();
  big_changes_seen_ = changes;
  // A map that absorbed another is no young map (CheckScale's drop).
  if (merged) map_initialized_at_ = -std::numeric_limits<double>::infinity();
  if (!moved || !reference || !frame.HasPose()) return;
  frame.SetPose(offset.Apply(*reference));
  motion_model_.ScaleTranslation(offset.ScaleChange(*reference));
}

void Tracking::HandleLost(double timestamp, bool drop) {
  const std::shared_ptr<Map> map = atlas_->ActiveMap();
  if (drop || static_cast<int>(map->NumKeyFrames()) < options_.reset_max_keyframes) {
    // Too small to keep: its frames leave the trajectory with it.
    recorder_.ForgetMap(*map);
    if (database_) {
      for (const std::shared_ptr<KeyFrame>& keyframe : map->GetAllKeyFrames()) database_->Erase(keyframe->Id());
    }
    map->Clear();
  } else {
    atlas_->CreateNewMap();
  }
  state_ = TrackingState::kLost;
  lost_since_ = timestamp;
  initializer_.Reset();
  last_frame_.reset();
  last_frame_index_ = -1;
  last_frame_reference_.reset();
  motion_model_.Reset();
  scale_monitor_.Reset();
  reference_keyframe_.reset();
  frame_tracker_.ClearLocalMap();
}

}  // namespace fwslam
