#pragma once
// TrajectoryRecorder: the per-frame trajectory of a run. Each frame that left
// the front-end gets one record: when tracked, its pose relative to a
// reference keyframe (KeyFrameOffset), so that later map optimization moves
// the frame with its keyframe, as ORB-SLAM3 does, and the stabilizer's
// R_virtual_real, so that the written pose is the REAL camera's:
//   T_real_w = T_real_virtual T_virtual_w,  T_real_virtual = [R_virtual_real^T | 0]
// (video_stabilizer.h). A record names its keyframe by id and the pose is
// resolved through the Map (Map::ResolveKeyFrame), which follows a culled
// keyframe through its erasure record: records hold no keyframe, so culled
// keyframes are freed. A record keeps the map it was tracked in; once that map
// is merged into another (Map::MergeInto), its records belong to the survivor
// (Map::Absorbed) and resolve there, where their keyframes went. Owned and
// written by Tracking (the caller's thread).

#include <memory>
#include <vector>

#include "fwslam/core/types.h"
#include "fwslam/io/trajectory_io.h"
#include "fwslam/map/ids.h"
#include "fwslam/map/key_frame.h"
#include "fwslam/map/map.h"

namespace fwslam {

/// One frame's record.
struct FrameRecord {
  double timestamp = 0.0;
  bool tracked = false;
  MapId map;
  KeyFrameId reference;   ///< A keyframe of `map`, live or erased since.
  KeyFrameOffset offset;  ///< Virtual camera from reference keyframe.
  Mat3 R_virtual_real = Mat3::Identity();
};

/// The real camera's T_c_w from the virtual camera's.
SE3 RealFromVirtual(const SE3& T_virtual_w, const Mat3& R_virtual_real);

class TrajectoryRecorder {
 public:
  /// Appends an untracked record; returns its index (the frame's, in push order).
  size_t Add(double timestamp, const Mat3& R_virtual_real);
  /// The record at `index` is tracked in `map` at `T_c_w` (virtual camera).
  void MarkTracked(size_t index, MapId map, const KeyFrame& reference, const SE3& T_c_w);
  /// Every record of `map` (and of the maps merged into it) becomes untracked (a discarded map).
  void ForgetMap(const Map& map);
  size_t Size() const { return records_.size(); }
  /// Tracked records of `map` and of the maps merged into it.
  size_t NumTracked(const Map& map) const;
  const FrameRecord& At(size_t index) const { return records_.at(index); }

  /// Every tracked frame of `map`, real camera, in push order.
  std::vector<StampedPose> CameraTrajectory(const Map& map) const;
  /// Every keyframe of `map`, real camera, by id.
  std::vector<StampedPose> KeyFrameTrajectory(const Map& map) const;

 private:
  /// Whether `record` was tracked in `map` or in a map merged into it.
  static bool BelongsTo(const FrameRecord& record, const Map& map);

  std::vector<FrameRecord> records_;
};

}  // namespace fwslam
