#include "fwslam/slam/system.h"

#include <exception>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {

/// T_real_w from the virtual camera's T_virtual_w: T_real_virtual = [R_virtual_real^T | 0].
SE3 RealFromVirtual(const SE3& T_virtual_w, const Mat3& R_virtual_real) {
  SE3 T_real_virtual = SE3::Identity();
  T_real_virtual.linear() = R_virtual_real.transpose();
  return T_real_virtual * T_virtual_w;
}

}  // namespace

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
  const LoopClosingOptions& loop = settings_.loop_closing;
  loop_closing_ = std::make_unique<LoopClosing>(threaded, loop.queue_capacity, loop, database_,
                                                loop.covisibility_min_weight);
  local_mapping_ = std::make_unique<LocalMapping>(settings_.mapping, threaded, *loop_closing_, database_);
  loop_closing_->SetLocalMapping(local_mapping_.get());
  tracking_ = std::make_unique<Tracking>(settings_, atlas_, *local_mapping_, database_);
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
  std::optional<SE3> pose;
  for (TrackedFrame& frame : tracking_->GrabImageMonocular(image, timestamp)) {
    pose = frame.T_c_w;
    tracked_frames_.push_back(std::move(frame));
  }
  return pose;
}

void System::Shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  // The threads stop even when tracking the last frames throws.
  std::exception_ptr flush_error;
  try {
    for (TrackedFrame& frame : tracking_->Flush()) tracked_frames_.push_back(std::move(frame));
  } catch (...) {
    flush_error = std::current_exception();
  }
  local_mapping_->Shutdown();
  loop_closing_->Shutdown();
  if (flush_error) std::rethrow_exception(flush_error);
}

std::vector<StampedPose> System::GetTrajectory() const {
  std::vector<StampedPose> poses;
  const MapId active = atlas_->ActiveMap()->Id();
  for (const FrameRecord& record : tracking_->Records()) {
    if (!record.tracked || record.map != active || !record.reference) continue;
    const SE3 T_virtual_w = record.offset.Apply(*record.reference);
    poses.push_back({record.timestamp, RealFromVirtual(T_virtual_w, record.R_virtual_real).inverse()});
  }
  return poses;
}

std::vector<StampedPose> System::GetKeyFrameTrajectory() const {
  std::vector<StampedPose> poses;
  const auto& corrections = tracking_->KeyFrameCorrections();
  for (const std::shared_ptr<KeyFrame>& keyframe : atlas_->ActiveMap()->GetAllKeyFrames()) {
    const auto it = corrections.find(keyframe->Id());
    const Mat3 R_virtual_real = it == corrections.end() ? Mat3::Identity() : it->second;
    poses.push_back({keyframe->Timestamp(), RealFromVirtual(keyframe->T_c_w(), R_virtual_real).inverse()});
  }
  return poses;
}

void System::SaveTrajectoryTUM(const std::string& path) const { WriteTumTrajectory(path, GetTrajectory()); }

void System::SaveKeyFrameTrajectoryTUM(const std::string& path) const {
  WriteTumTrajectory(path, GetKeyFrameTrajectory());
}

}  // namespace fwslam
