// Tracking: the front-end chain, the state machine and the trajectory records.
// Initialization is in tracking_initialization.cc, tracking against the map in
// tracking_map.cc.

#include "fwslam/slam/tracking.h"

#include "fwslam/core/error.h"
#include "fwslam/slam/stabilizer_rotation.h"

namespace fwslam {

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

Tracking::Tracking(const SystemSettings& settings, std::shared_ptr<Atlas> atlas, LocalMapping& local_mapping,
                   std::shared_ptr<KeyFrameDatabase> database)
    : settings_(settings),
      atlas_(std::move(atlas)),
      local_mapping_(local_mapping),
      database_(std::move(database)),
      preprocessor_(settings.preprocess, *settings.camera, settings.fps, settings.system.pipeline_preprocessing),
      extractor_(settings.orb),
      extraction_([this](ExtractedFrame frame) { return Extract(std::move(frame)); },
                  settings.system.pipeline_extraction, "fw_extract") {
  settings_.Check();
  if (!atlas_) throw Error("Tracking: null Atlas");
}

std::vector<TrackedFrame> Tracking::GrabImageMonocular(const cv::Mat& image, double timestamp) {
  double preprocess_ms = 0.0;
  std::optional<PreprocessedFrame> ready = preprocessor_.Push(timestamp, image, &preprocess_ms);
  std::vector<PreprocessedFrame> released;
  if (ready) released.push_back(std::move(*ready));
  std::vector<TrackedFrame> out;
  ExtractAndTrack(std::move(released), preprocess_ms, &out);
  return out;
}

std::vector<TrackedFrame> Tracking::Flush() {
  std::vector<TrackedFrame> out;
  ExtractAndTrack(preprocessor_.Flush(), std::nullopt, &out);
  if (std::optional<ExtractedFrame> last = extraction_.Flush()) {
    out.push_back(Track(std::move(*last)));
    stats_.Add(out.back().times);
  }
  return out;
}

void Tracking::ExtractAndTrack(std::vector<PreprocessedFrame> ready, std::optional<double> preprocess_ms,
                               std::vector<TrackedFrame>* out) {
  for (PreprocessedFrame& frame : ready) {
    ExtractedFrame item;
    item.input = std::move(frame);
    // The push's cost is charged to the frame it released (a flush's to none).
    item.preprocess_ms = preprocess_ms;
    preprocess_ms.reset();
    if (std::optional<ExtractedFrame> extracted = extraction_.Push(std::move(item))) {
      out->push_back(Track(std::move(*extracted)));
      stats_.Add(out->back().times);
    }
  }
}

Tracking::ExtractedFrame Tracking::Extract(ExtractedFrame frame) {
  Timer timer;
  extractor_.Extract(frame.input.grey, frame.input.mask, &frame.features.keypoints, &frame.features.descriptors);
  frame.features.pyramid = ScalePyramid::Make(settings_.orb.num_levels, settings_.orb.scale_factor);
  frame.extract_ms = timer.ElapsedMs();
  return frame;
}

Frame Tracking::MakeFrame(const PreprocessedFrame& input, FrameFeatures features) {
  const FrameId id(next_frame_id_++);
  if (input.undistorted) {
    return Frame(id, input.timestamp, std::move(features), settings_.camera->Intrinsics(), input.grey.cols,
                 input.grey.rows);
  }
  return Frame(id, input.timestamp, std::move(features), *settings_.camera);
}

TrackedFrame Tracking::Track(ExtractedFrame extracted) {
  const PreprocessedFrame& input = extracted.input;
  if (observer_) observer_(input);
  TrackedFrame result;
  result.index = input.index;
  result.timestamp = input.timestamp;
  current_index_ = input.index;
  current_R_virtual_real_ = input.R_virtual_real;

  Timer timer;
  Frame frame = MakeFrame(input, std::move(extracted.features));
  // Extraction proper (in its stage's thread when pipelined) and the frame's
  // construction here (keypoint undistortion, grid).
  result.times.Add("extract", extracted.extract_ms + timer.ElapsedMs());
  measured_R_cur_last_ = MeasuredRotationFromLastFrame(input);
  prior_frame_id_ = frame.Id();
  result.rotation_prior_used = measured_R_cur_last_.has_value();
  result.num_features = static_cast<int>(frame.NumFeatures());
  if (input.diagnostics.flapping.flapping) result.flapping_hz = input.diagnostics.flapping.frequency_hz;
  timer.Restart();

  // Threaded: a loop correction or a BA write-back never lands in the middle
  // of a tracked frame, whose pose would then mix moved and unmoved points
  // (and whose offset to its reference keyframe would be wrong). Deterministic
  // mode maps inside CreateNewKeyFrame in this thread, and initialization
  // takes the lock itself: no lock there.
  std::unique_lock<std::mutex> snapshot;
  if (!settings_.system.deterministic && state_ != TrackingState::kNotInitialized && state_ != TrackingState::kLost)
    snapshot = std::unique_lock<std::mutex>(atlas_->ActiveMap()->UpdateMutex());
  if (last_frame_) FollowMapCorrection(*last_frame_, last_frame_reference_, last_frame_offset_);
  bool tracked = false;
  bool initialized_now = false;
  bool relocalized = false;
  if (state_ == TrackingState::kNotInitialized || state_ == TrackingState::kLost) {
    state_ = TrackingState::kNotInitialized;
    MonocularInitialization(frame);
    tracked = state_ == TrackingState::kOk;
    initialized_now = tracked;
  } else {
    const TrackingOptions& options = settings_.tracking;
    const bool recovering = state_ == TrackingState::kRecentlyLost;
    bool ok = false;
    if (!recovering && velocity_) ok = TrackWithMotionModel(frame);
    if (!ok && recovering && database_) ok = relocalized = Relocalization(frame);
    if (!ok) {
      ok = TrackReferenceKeyFrame(
          frame, recovering ? options.recovery_reference_radius_factor : options.reference_radius_factor);
    }
    if (ok) {
      ok = TrackLocalMap(frame,
                         recovering ? options.recovered_radius_factor : options.local_map_radius_factor);
    }
    relocalized = relocalized && ok;
    if (relocalized) ++num_relocalizations_;
    if (ok) {
      state_ = TrackingState::kOk;
      tracked = true;
    } else if (!recovering) {
      state_ = TrackingState::kRecentlyLost;
      lost_since_ = frame.Timestamp();
    } else if (frame.Timestamp() - lost_since_ > options.recently_lost_seconds) {
      HandleLost(frame.Timestamp());
    }
  }

  if (relocalized) {
    // The last frame is the coasting guess, not a measurement: the velocity
    // measured before the loss (kept while coasting) predicts the next frame.
  } else if (tracked && !initialized_now && last_frame_ && last_frame_->HasPose()) {
    velocity_ = frame.T_c_w() * last_frame_->T_w_c();
  }
  // A keyframe waits for a frame tracked from the relocalized one (ORB-SLAM
  // waits longer; the next frame's own checks suffice here).
  if (tracked && !initialized_now && !relocalized && reference_keyframe_) {
    // In deterministic mode a loop may be closed inside CreateNewKeyFrame.
    const std::shared_ptr<KeyFrame> reference = reference_keyframe_;
    const KeyFrameOffset offset = KeyFrameOffset::Measure(frame.T_c_w(), *reference);
    if (NeedNewKeyFrame(frame)) CreateNewKeyFrame(frame);
    FollowMapCorrection(frame, reference, offset);
  }

  FrameRecord record;
  record.timestamp = frame.Timestamp();
  record.R_virtual_real = input.R_virtual_real;
  record.tracked = tracked && reference_keyframe_ != nullptr;
  if (record.tracked) {
    record.map = atlas_->ActiveMap()->Id();
    record.reference = reference_keyframe_;
    record.offset = KeyFrameOffset::Measure(frame.T_c_w(), *reference_keyframe_);
    SE3 T_real_virtual = SE3::Identity();
    T_real_virtual.linear() = input.R_virtual_real.transpose();
    result.T_c_w = T_real_virtual * frame.T_c_w();
    if (first_tracked_index_ < 0) first_tracked_index_ = input.index;
  } else if (state_ == TrackingState::kRecentlyLost && last_frame_ && last_frame_->HasPose()) {
    // Keep coasting on the motion model so the next search starts near the truth.
    frame.SetPose(velocity_ ? *velocity_ * last_frame_->T_c_w() : last_frame_->T_c_w());
    for (size_t i = 0; i < frame.NumFeatures(); ++i) frame.ClearMapPoint(i);
  }
  records_.push_back(record);
  result.state = state_;
  result.relocalized = relocalized;
  if (record.tracked) result.num_map_matches = frame.NumTrackedPoints();
  const std::shared_ptr<Map> map = atlas_->ActiveMap();
  result.map_keyframes = map->NumKeyFrames();
  result.map_points = map->NumMapPoints();
  result.times.Add("track", timer.ElapsedMs());
  if (extracted.preprocess_ms) result.times.Add("preprocess", *extracted.preprocess_ms);

  if (state_ != TrackingState::kNotInitialized && state_ != TrackingState::kLost && frame.HasPose()) {
    last_frame_ = std::move(frame);
    last_frame_index_ = tracked ? input.index : -1;
    last_frame_reference_ = record.tracked ? record.reference : nullptr;
    last_frame_offset_ = record.offset;
    last_R_virtual_real_ = input.R_virtual_real;
  } else {
    last_frame_index_ = -1;
  }
  measured_R_cur_last_.reset();
  return result;
}

std::optional<Mat3> Tracking::MeasuredRotationFromLastFrame(const PreprocessedFrame& input) const {
  if (!settings_.system.use_stabilizer_rotation_prior || !input.diagnostics.rotation_valid) return std::nullopt;
  if (!last_frame_ || last_frame_index_ < 0 || last_frame_index_ != input.index - 1) return std::nullopt;
  return VirtualInterFrameRotation(input.R_virtual_real, input.diagnostics.R_cur_prev, last_R_virtual_real_);
}

void Tracking::FollowMapCorrection(Frame& frame, const std::shared_ptr<KeyFrame>& reference,
                                   const KeyFrameOffset& offset) {
  const std::shared_ptr<Map> map = atlas_->ActiveMap();
  const int changes = map->BigChangeCount();
  const bool moved = map->Id() == big_change_map_ && changes != big_changes_seen_;
  big_change_map_ = map->Id();
  big_changes_seen_ = changes;
  if (!moved || !reference || !frame.HasPose()) return;
  frame.SetPose(offset.Apply(*reference));
  // The velocity T_cur_last is relative: only its translation changes, with the map's scale there.
  if (velocity_) velocity_->translation() *= offset.ScaleChange(*reference);
}

void Tracking::HandleLost(double timestamp) {
  const std::shared_ptr<Map> map = atlas_->ActiveMap();
  if (static_cast<int>(map->NumKeyFrames()) < settings_.tracking.reset_max_keyframes) {
    // Too small to keep: its frames leave the trajectory with it.
    for (FrameRecord& record : records_) {
      if (record.map == map->Id()) record.tracked = false;
    }
    if (database_) {
      for (const std::shared_ptr<KeyFrame>& keyframe : map->GetAllKeyFrames()) database_->Erase(keyframe->Id());
    }
    map->Clear();
  } else {
    atlas_->CreateNewMap();
  }
  state_ = TrackingState::kLost;
  lost_since_ = timestamp;
  initial_frame_.reset();
  last_frame_.reset();
  last_frame_index_ = -1;
  last_frame_reference_.reset();
  velocity_.reset();
  reference_keyframe_.reset();
  last_keyframe_.reset();
  local_keyframes_.clear();
  local_points_.clear();
}

}  // namespace fwslam
