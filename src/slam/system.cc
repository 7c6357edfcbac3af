#include "fwslam/slam/system.h"

#include <exception>

#include "fwslam/core/error.h"

namespace fwslam {

System::System(const std::string& vocabulary_path, const SystemSettings& settings) : settings_(settings) {
  settings_.Check();
  if (!vocabulary_path.empty()) {
    vocabulary_ = OrbVocabulary::Load(vocabulary_path);
    database_ = std::make_shared<KeyFrameDatabase>(vocabulary_);
  }
  const bool threaded = !settings_.system.deterministic;
  atlas_ = std::make_shared<Atlas>();
  // The options arrive complete: the values derived from other sections
  // (thread nice, Ceres threads, LoopClosing's covisibility weight) are set by
  // the settings loader (config/system_settings.h, ApplyDerivedOptions).
  local_mapping_ = std::make_unique<LocalMapping>(
      settings_.mapping, settings_.matcher, threaded,
      [this](MappedKeyFrame keyframe) { loop_closing_->InsertKeyFrame(std::move(keyframe)); }, database_);
  loop_closing_ = std::make_unique<LoopClosing>(settings_.loop_closing, settings_.matcher, threaded, database_,
                                                local_mapping_.get());
  tracking_ = std::make_unique<Tracking>(settings_, atlas_, *local_mapping_, database_);
  front_end_ = std::make_unique<FrontEnd>(settings_.preprocess, *settings_.camera, settings_.fps, settings_.orb,
                                          settings_.system.pipeline_preprocessing,
                                          settings_.system.pipeline_extraction);
}

System::~System() {
  // A destructor must not throw; a caller who wants Flush's error calls Shutdown().
  try {
    Shutdown();
  } catch (...) {
  }
}

std::optional<SE3> System::TrackMonocular(const cv::Mat& image, double timestamp) {
  if (shut_down_) throw Error("System::TrackMonocular: called after Shutdown()");
  ++frames_pushed_;
  if (settings_.system.live_camera && !settings_.system.deterministic) {
    tracking_->SetBehindCamera(camera_lateness_.Update(timestamp, clock_.ElapsedMs()));
  }
  return TrackReleased(front_end_->Push(image, timestamp));
}

std::optional<SE3> System::TrackReleased(std::vector<ExtractedFrame> frames) {
  std::optional<SE3> pose;
  for (ExtractedFrame& frame : frames) {
    if (observer_) observer_(frame.input);
    tracked_frames_.push_back(tracking_->Track(std::move(frame)));
    pose = tracked_frames_.back().T_c_w;
  }
  return pose;
}

void System::Shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  // The threads stop even when tracking the last frames throws.
  std::exception_ptr flush_error;
  try {
    TrackReleased(front_end_->Flush());
  } catch (...) {
    flush_error = std::current_exception();
  }
  local_mapping_->Shutdown();
  loop_closing_->Shutdown();
  if (flush_error) std::rethrow_exception(flush_error);
}

std::vector<StampedPose> System::GetTrajectory() const {
  return tracking_->Trajectory().CameraTrajectory(*atlas_->ActiveMap());
}

std::vector<StampedPose> System::GetKeyFrameTrajectory() const {
  return tracking_->Trajectory().KeyFrameTrajectory(*atlas_->ActiveMap());
}

SystemSummary System::Summary() const {
  SystemSummary s;
  s.initializations = tracking_->NumInitializations();
  s.first_tracked_index = tracking_->FirstTrackedIndex();
  s.relocalizations = tracking_->NumRelocalizations();
  s.tracking = tracking_->Statistics();
  s.relocalization_attempts = tracking_->RelocalizationAttemptStatistics();
  s.relocalization_successes = tracking_->RelocalizationStatistics();
  s.mapping = local_mapping_->Statistics();
  s.keyframes_mapped = local_mapping_->NumProcessed();
  s.loop_closing = loop_closing_->Statistics();
  s.loop_corrections = loop_closing_->CorrectionStatistics();
  s.loops = loop_closing_->Loops();
  s.scale_collapses = tracking_->ScaleCollapses();
  s.maps = atlas_->NumMaps();
  const std::shared_ptr<Map> active = atlas_->ActiveMap();
  s.active_map = active->Id();
  s.active_keyframes = active->NumKeyFrames();
  return s;
}

MapSnapshot System::ActiveMapSnapshot() const {
  MapSnapshot snapshot;
  const std::shared_ptr<Map> active = atlas_->ActiveMap();
  snapshot.id = active->Id();
  snapshot.keyframes = tracking_->Trajectory().KeyFrameTrajectory(*active);
  for (const std::shared_ptr<MapPoint>& point : active->GetAllMapPoints()) {
    if (!point->IsBad()) snapshot.points.push_back(point->Position());
  }
  return snapshot;
}

void System::SaveTrajectoryTUM(const std::string& path) const { WriteTumTrajectory(path, GetTrajectory()); }

void System::SaveKeyFrameTrajectoryTUM(const std::string& path) const {
  WriteTumTrajectory(path, GetKeyFrameTrajectory());
}

}  // namespace fwslam
