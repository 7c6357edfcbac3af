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

void TrajectoryRecorder::MarkTracked(size_t index, MapId map, const std::shared_ptr<KeyFrame>& reference,
                                     const SE3& T_c_w) {
  FrameRecord& record = records_.at(index);
  record.tracked = true;
  record.map = map;
  record.reference = reference;
  record.offset = KeyFrameOffset::Measure(T_c_w, *reference);
}

void TrajectoryRecorder::ForgetMap(MapId map) {
  for (FrameRecord& record : records_) {
    if (record.map == map) record.tracked = false;
  }
}

void TrajectoryRecorder::SetKeyFrameRotation(KeyFrameId keyframe, const Mat3& R_virtual_real) {
  keyframe_rotations_[keyframe] = R_virtual_real;
}

std::vector<StampedPose> TrajectoryRecorder::CameraTrajectory(const Map& map) const {
  std::vector<StampedPose> poses;
  for (const FrameRecord& record : records_) {
    if (!record.tracked || record.map != map.Id() || !record.reference) continue;
    const SE3 T_virtual_w = record.offset.Apply(*record.reference);
    poses.push_back({record.timestamp, RealFromVirtual(T_virtual_w, record.R_virtual_real).inverse()});
  }
  return poses;
}

std::vector<StampedPose> TrajectoryRecorder::KeyFrameTrajectory(const Map& map) const {
  std::vector<StampedPose> poses;
  for (const std::shared_ptr<KeyFrame>& keyframe : map.GetAllKeyFrames()) {
    const auto it = keyframe_rotations_.find(keyframe->Id());
    const Mat3 R_virtual_real = it == keyframe_rotations_.end() ? Mat3::Identity() : it->second;
    poses.push_back({keyframe->Timestamp(), RealFromVirtual(keyframe->T_c_w(), R_virtual_real).inverse()});
  }
  return poses;
}

}  // namespace fwslam
