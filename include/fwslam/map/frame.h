#pragma once
// Frame: one image as Tracking sees it — its features (an immutable, shared
// FeatureSet), the map point matched to each keypoint, outlier flags and the
// pose once estimated. A Frame is a value owned by Tracking (the caller's
// thread); it is never shared between threads, so it has no mutex.

#include <memory>
#include <optional>
#include <vector>

#include "fwslam/core/types.h"
#include "fwslam/map/feature_set.h"
#include "fwslam/map/ids.h"

namespace fwslam {

class MapPoint;

class Frame {
 public:
  static constexpr int kAnyLevel = FeatureSet::kAnyLevel;

  /// Stabilized path: keypoints already in the undistorted pinhole image.
  Frame(FrameId id, double timestamp, FrameFeatures features, const PinholeIntrinsics& intrinsics,
        int width, int height, const FrameOptions& options = {});
  /// Raw path: keypoints undistorted through `lens`.
  Frame(FrameId id, double timestamp, FrameFeatures features, const CameraModel& lens,
        const FrameOptions& options = {});
  /// From features built elsewhere (shared, not copied).
  Frame(FrameId id, double timestamp, std::shared_ptr<const FeatureSet> features);

  FrameId Id() const { return id_; }
  double Timestamp() const { return timestamp_; }

  // ---- Features (immutable; shared with the KeyFrame made from this Frame). ----
  const FeatureSet& Features() const { return *features_; }
  const std::shared_ptr<const FeatureSet>& SharedFeatures() const { return features_; }
  size_t NumFeatures() const { return features_->NumFeatures(); }
  const cv::KeyPoint& UndistortedKeypoint(size_t i) const { return features_->UndistortedKeypoint(i); }
  const uint8_t* Descriptor(size_t i) const { return features_->Descriptor(i); }
  const ScalePyramid& Pyramid() const { return features_->Pyramid(); }
  const PinholeIntrinsics& Intrinsics() const { return features_->Intrinsics(); }
  bool IsInImage(double x, double y) const { return features_->IsInImage(x, y); }
  std::vector<size_t> GetFeaturesInArea(double x, double y, double radius, int min_level = 0,
                                        int max_level = kAnyLevel) const {
    return features_->GetFeaturesInArea(x, y, radius, min_level, max_level);
  }

  // ---- Map-point associations (set by Tracking's matching). ----
  /// Null when keypoint i has no map point. Strong references: a point erased
  /// from the Map stays alive (and reports IsBad()) until this Frame drops it.
  const std::shared_ptr<MapPoint>& GetMapPoint(size_t i) const { return map_points_.at(i); }
  const std::vector<std::shared_ptr<MapPoint>>& MapPoints() const { return map_points_; }
  /// Also clears the outlier flag of keypoint i.
  void SetMapPoint(size_t i, std::shared_ptr<MapPoint> point);
  void ClearMapPoint(size_t i);
  bool IsOutlier(size_t i) const { return outliers_.at(i) != 0; }
  void SetOutlier(size_t i, bool outlier) { outliers_.at(i) = outlier ? 1 : 0; }
  /// Number of keypoints with a map point that is not flagged outlier.
  int NumTrackedPoints() const;

  // ---- Pose (camera-from-world), unset until Tracking estimates it. ----
  bool HasPose() const { return T_c_w_.has_value(); }
  /// Throws Error when the pose is not set.
  const SE3& T_c_w() const;
  SE3 T_w_c() const { return T_c_w().inverse(); }
  Vec3 CameraCenter() const { return T_w_c().translation(); }
  void SetPose(const SE3& T_c_w) { T_c_w_ = T_c_w; }

  // ---- The stabilizer's rotation of this image (video_stabilizer.h). ----
  /// p_virtual = R_virtual_real * p_real: the features and the pose are the
  /// virtual (stabilized) camera's; the real camera is T_real_w =
  /// [R_virtual_real^T | 0] * T_c_w. Identity without stabilizer. A KeyFrame
  /// made from this frame keeps a copy.
  const Mat3& R_virtual_real() const { return R_virtual_real_; }
  void SetR_virtual_real(const Mat3& R_virtual_real) { R_virtual_real_ = R_virtual_real; }

  // No bag-of-words vector here: the map module knows no vocabulary. Tracking
  // computes a frame's BoW when it needs one, and the keyframes' live in
  // place recognition's KeyFrameDatabase (place_recognition/key_frame_database.h).

 private:
  FrameId id_;
  double timestamp_ = 0;
  std::shared_ptr<const FeatureSet> features_;
  std::vector<std::shared_ptr<MapPoint>> map_points_;
  std::vector<uint8_t> outliers_;
  std::optional<SE3> T_c_w_;
  Mat3 R_virtual_real_ = Mat3::Identity();
};

}  // namespace fwslam
