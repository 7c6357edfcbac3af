#pragma once
// MapPoint: a 3D landmark, its observations in keyframes and what matching
// needs to find it again (representative descriptor, mean viewing direction,
// scale-invariance distance range).
//
// Ownership: the Map owns every MapPoint (std::shared_ptr). A point refers to
// its observing keyframes weakly (std::weak_ptr), and keyframes refer to their
// points weakly too, so there are no reference cycles and erasing a point from
// the Map frees it once no Frame holds it.
//
// Changes that touch both a point and keyframes (adding / erasing an
// observation, replacing a point, erasing it) are done by the Map
// (Map::AddObservation, Map::EraseObservation, Map::ReplaceMapPoint,
// Map::EraseMapPoint), which keeps both sides consistent. A point never calls
// into the Map and never holds its own mutex while calling into a keyframe.
// A loaded map builds points from their stored fields (MapPointData,
// MapBuilder), the observations being MapData's.

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/types.h"
#include "fwslam/features/descriptor.h"
#include "fwslam/map/feature_set.h"
#include "fwslam/map/ids.h"

namespace fwslam {

class KeyFrame;

/// The fields of a MapPoint that are its own (its observations are MapData's).
/// MapPoint::Data() gives them back.
struct MapPointData {
  MapPointId id;
  KeyFrameId first_keyframe_id;  ///< MapPoint::FirstKeyFrameId() (that keyframe may be gone).
  Vec3 position_w = Vec3::Zero();
  Vec3 normal = Vec3::Zero();
  double min_distance = 0;
  double max_distance = 0;
  /// None before the first ComputeDistinctiveDescriptor().
  std::optional<std::array<uint8_t, kDescriptorBytes>> descriptor;
  /// MapPoint::ReferenceKeyFrame() while live; none once every candidate is gone.
  std::optional<KeyFrameId> reference_keyframe;
  int visible = 1;  ///< MapPoint::Visible().
  int found = 1;    ///< MapPoint::Found().
};

class MapPoint {
 public:
  /// One observation: keypoint `index` of `keyframe`.
  struct Observation {
    std::weak_ptr<KeyFrame> keyframe;
    size_t index = 0;
  };

  /// Use Map::CreateMapPoint. `reference` is the keyframe that created the point.
  MapPoint(MapPointId id, const Vec3& position_w, const std::shared_ptr<KeyFrame>& reference);
  /// Use MapBuilder. `reference` is the keyframe data.reference_keyframe names
  /// (null when none). Throws Error naming the point and the bad field.
  MapPoint(const MapPointData& data, const std::shared_ptr<KeyFrame>& reference);
  /// Its own fields, as they are now; the reference only while it is live.
  MapPointData Data() const;

  MapPointId Id() const { return id_; }
  /// The keyframe that created the point (LocalMapping's culling counts from it).
  KeyFrameId FirstKeyFrameId() const { return first_keyframe_id_; }

  // ---- Geometry (position_mutex_). ----
  Vec3 Position() const;
  void SetPosition(const Vec3& position_w);
  /// Mean unit viewing direction (point minus camera centre) over the observations.
  Vec3 Normal() const;
  /// Distance range in which the point's descriptor stays valid: the range of
  /// camera distances that keep it within the pyramid (scale invariance).
  double MinDistance() const;
  double MaxDistance() const;
  /// Position, normal and distance range read under one lock (projection
  /// searches test thousands of points per frame; four locks each showed).
  struct Geometry {
    Vec3 position;
    Vec3 normal;
    double min_distance;
    double max_distance;
  };
  Geometry GetGeometry() const;
  /// Recomputes normal and distance range from the observations and position.
  void UpdateNormalAndDepth();
  /// Pyramid level at which a camera `distance` metres away should detect the
  /// point: ceil(log(max_distance / distance) / log(scale factor)), clamped.
  int PredictScale(double distance, const ScalePyramid& pyramid) const;

  // ---- Observations and descriptor (features_mutex_). ----
  /// A snapshot of the observations in keyframe-id order. A vector, not a
  /// copy of the map: one allocation instead of one per observation (local
  /// BA, covisibility updates and descriptor choice take thousands of these
  /// snapshots per keyframe).
  std::vector<std::pair<KeyFrameId, Observation>> Observations() const;
  size_t NumObservations() const;
  bool IsObservedBy(KeyFrameId keyframe) const;
  /// Keypoint index of this point in `keyframe`, if observed there.
  std::optional<size_t> IndexIn(KeyFrameId keyframe) const;
  /// Null once every keyframe that could serve as reference is gone.
  std::shared_ptr<KeyFrame> ReferenceKeyFrame() const;
  /// Copy of the representative descriptor (1 x 32 CV_8U; empty before the
  /// first ComputeDistinctiveDescriptor()).
  cv::Mat Descriptor() const;
  /// The representative descriptor without allocating (what matchers use);
  /// false, leaving `out` untouched, before the first ComputeDistinctiveDescriptor().
  bool GetDescriptor(std::array<uint8_t, kDescriptorBytes>* out) const;
  /// Picks, among the observations' descriptors, the one with the least median
  /// Hamming distance to the others.
  void ComputeDistinctiveDescriptor();

  // ---- Tracking statistics (features_mutex_). ----
  /// In the view frustum of a tracked frame (counted by Tracking).
  void IncreaseVisible(int n = 1);
  /// Matched in a tracked frame (counted by Tracking).
  void IncreaseFound(int n = 1);
  int Visible() const;
  int Found() const;
  /// Found / visible (1 before the point was ever visible).
  double FoundRatio() const;

  // ---- Life cycle. ----
  /// True once erased from the Map or replaced.
  bool IsBad() const { return bad_.load(); }
  /// The point that replaced this one (follow the chain while IsBad()); null if none.
  std::shared_ptr<MapPoint> ReplacedBy() const;

 private:
  friend class Map;
  friend class MapBuilder;
  void AddObservation(const std::shared_ptr<KeyFrame>& keyframe, size_t index);
  /// Removes the observation; picks a new reference keyframe if it was the reference.
  void EraseObservation(KeyFrameId keyframe);
  /// Marks bad and returns (and clears) the observations to unlink.
  std::map<KeyFrameId, Observation> MarkBad(const std::shared_ptr<MapPoint>& replaced_by);

  const MapPointId id_;
  const KeyFrameId first_keyframe_id_;

  mutable std::mutex position_mutex_;
  Vec3 position_w_;                       ///< Guarded by position_mutex_.
  Vec3 normal_ = Vec3::Zero();            ///< Guarded by position_mutex_.
  double min_distance_ = 0;               ///< Guarded by position_mutex_.
  double max_distance_ = 0;               ///< Guarded by position_mutex_.

  mutable std::mutex features_mutex_;
  std::map<KeyFrameId, Observation> observations_;  ///< Guarded by features_mutex_.
  std::weak_ptr<KeyFrame> reference_;               ///< Guarded by features_mutex_.
  std::array<uint8_t, kDescriptorBytes> descriptor_{};  ///< Guarded by features_mutex_.
  bool has_descriptor_ = false;                         ///< Guarded by features_mutex_.
  int visible_ = 1;                                 ///< Guarded by features_mutex_.
  int found_ = 1;                                   ///< Guarded by features_mutex_.
  std::shared_ptr<MapPoint> replaced_by_;           ///< Guarded by features_mutex_.

  std::atomic<bool> bad_{false};
};

}  // namespace fwslam
