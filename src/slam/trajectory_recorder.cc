#include "fwslam/slam/trajectory_recorder.h"

namespace fwslam {

SE3 RealFromVirtual(const SE3& T_virtual_w, const Mat3& R_virtual_real) {
  SE3 T_real_virtual = SE3::Identity();
  T_real_virtual.linear() = R_virtual_real.transpose();
  return T_real_virtual * T_virtual_w;
}

size_t TrajectoryRecorder::Add(double timestamp, const Mat3& R_virtual_real) {
  FrameRecord record;
  record.timestamp = timestamp;
  record.R_virtual_real = R_virtual_real;
  records_.push_back(record);
  return records_.size() - 1;
}

void TrajectoryRecorder::MarkTracked(size_t index, MapId map, const KeyFrame& reference, const SE3& T_c_w) {
  FrameRecord& record = records_.at(index);
  record.tracked = true;
  record.map = map;
  record.reference = reference.Id();
  record.offset = KeyFrameOffset::Measure(T_c_w, reference);
}

bool TrajectoryRecorder::BelongsTo(const FrameRecord& record, const Map& map) {
  return record.map == map.Id() || map.Absorbed(record.map);
}

void TrajectoryRecorder::ForgetMap(const Map& map) {
  for (FrameRecord& record : records_) {
    if (record.tracked && BelongsTo(record, map)) record.tracked = false;
  }
}

size_t TrajectoryRecorder::NumTracked(const Map& map) const {
  size_t count = 0;
  for (const FrameRecord& record : records_) count += record.tracked && BelongsTo(record, map) ? 1 : 0;
  return count;
}

std::vector<StampedPose> TrajectoryRecorder::CameraTrajectory(const Map& map) const {
  std::vector<StampedPose> poses;
  for (const FrameRecord& record : records_) {
    if (!record.tracked || !BelongsTo(record, map)) continue;
    const std::optional<KeyFramePoseAndScale> reference = map.ResolveKeyFrame(record.reference);
    if (!reference) continue;  // Only a map cleared since (its records are untracked by then).
    const SE3 T_virtual_w = record.offset.Apply(*reference);
    poses.push_back({record.timestamp, RealFromVirtual(T_virtual_w, record.R_virtual_real).inverse()});
  }
  return poses;
}

std::vector<StampedPose> TrajectoryRecorder::KeyFrameTrajectory(const Map& map) const {
  std::vector<StampedPose> poses;
  for (const std::shared_ptr<KeyFrame>& keyframe : map.GetAllKeyFrames()) {
    poses.push_back(
        {keyframe->Timestamp(), RealFromVirtual(keyframe->T_c_w(), keyframe->R_virtual_real()).inverse()});
  }
  return poses;
}

}  // namespace fwslam
