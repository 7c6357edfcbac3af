#pragma once
// KeyFrame: a Frame promoted into the map. It shares the Frame's immutable
// FeatureSet and adds a mutable pose, the map point of each keypoint, its
// covisibility connections, its place in the spanning tree and loop edges.
//
// References (no cycles, so an erased keyframe is really freed):
//  - keypoint -> MapPoint: std::weak_ptr (the Map owns points);
//  - covisible keyframes, children, loop edges: std::weak_ptr;
//  - parent: std::shared_ptr. Parents never hold their children strongly, so
//    this cannot form a cycle; it keeps an erased keyframe's ancestors alive for
//    as long as someone (Tracking's per-frame reference) still holds it, which is
//    what lets T_c_w() of an erased keyframe follow its surviving ancestors.
//
// Locking: pose_mutex_ (pose, map scale), features_mutex_ (keypoint -> point associations),
// connections_mutex_ (covisibility, spanning tree, loop edges, protection).
// A KeyFrame holds at most one of its mutexes at a time and never holds one
// while calling into another entity, so these leaf locks cannot deadlock.

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "fwslam/core/types.h"
#include "fwslam/map/feature_set.h"
#include "fwslam/map/ids.h"

namespace fwslam {

class Frame;
class MapPoint;

class KeyFrame : public std::enable_shared_from_this<KeyFrame> {
 public:
  /// Use Map::CreateKeyFrame. The frame's pose must be set.
  KeyFrame(KeyFrameId id, const Frame& frame);

  KeyFrameId Id() const { return id_; }
  FrameId SourceFrameId() const { return frame_id_; }
  double Timestamp() const { return timestamp_; }

  // ---- Features (immutable, shared with the source Frame; no lock). ----
  const FeatureSet& Features() const { return *features_; }
  size_t NumFeatures() const { return features_->NumFeatures(); }
  const cv::KeyPoint& UndistortedKeypoint(size_t i) const { return features_->UndistortedKeypoint(i); }
  const uint8_t* Descriptor(size_t i) const { return features_->Descriptor(i); }
  const ScalePyramid& Pyramid() const { return features_->Pyramid(); }
  const PinholeIntrinsics& Intrinsics() const { return features_->Intrinsics(); }
  bool IsInImage(double x, double y) const { return features_->IsInImage(x, y); }
  std::vector<size_t> GetFeaturesInArea(double x, double y, double radius, int min_level = 0,
                                        int max_level = FeatureSet::kAnyLevel) const {
    return features_->GetFeaturesInArea(x, y, radius, min_level, max_level);
  }

  // ---- Pose (pose_mutex_). For an erased keyframe the pose follows its ----
  // ---- parent: T_c_w = T_c_parent (frozen at erasure) * parent's T_c_w. ----
  SE3 T_c_w() const;
  SE3 T_w_c() const { return T_c_w().inverse(); }
  Vec3 CameraCenter() const { return T_w_c().translation(); }
  void SetPose(const SE3& T_c_w);
  /// How much the map around this keyframe has been scaled since it was made:
  /// a loop correction's Sim(3) multiplies the depths it sees by a factor
  /// (RescaleMap). A monocular offset measured from it (KeyFrameOffset) is in
  /// the units of its time and scales the same way. Erased: follows the parent.
  double MapScale() const;
  void RescaleMap(double factor);

  // ---- Map points per keypoint (features_mutex_). Associate through the Map. ----
  /// Null if keypoint i has no point or its point was freed.
  std::shared_ptr<MapPoint> GetMapPoint(size_t i) const;
  /// One entry per keypoint (null where none).
  std::vector<std::shared_ptr<MapPoint>> GetMapPointMatches() const;
  /// The distinct points that are alive and not bad.
  std::vector<std::shared_ptr<MapPoint>> GetMapPoints() const;
  /// Points (not bad) seen by at least `min_observations` keyframes.
  int TrackedMapPoints(int min_observations) const;
  /// Depth (camera z, metres) of this keyframe's points at quantile q in [0, 1]
  /// (0.5: median); 0 if it has no points. Used to normalize the initial map's
  /// scale and to judge baselines before triangulation.
  double SceneDepthQuantile(double q) const;

  // ---- Covisibility graph (connections_mutex_). ----
  /// Recounts, from this keyframe's points, the points shared with every other
  /// keyframe. Keeps the connections with weight >= min_shared_points (or the
  /// single best one if none reaches it), updates both ends of each edge, drops
  /// edges that vanished, and on the first call attaches this keyframe to the
  /// spanning tree under its best covisible. Called by the mapping threads.
  void UpdateConnections(int min_shared_points);
  /// Shared points with `other` (0 if not connected).
  int GetWeight(KeyFrameId other) const;
  /// Connected keyframes that are not bad, by decreasing weight (ties by increasing id).
  std::vector<std::shared_ptr<KeyFrame>> GetCovisibles() const;
  std::vector<std::shared_ptr<KeyFrame>> GetBestCovisibles(size_t n) const;
  std::vector<std::shared_ptr<KeyFrame>> GetCovisiblesWithWeight(int min_weight) const;
  /// (id, weight) of every connection, by decreasing weight (ties by id).
  std::vector<std::pair<KeyFrameId, int>> GetConnectionWeights() const;

  // ---- Spanning tree and loop edges (connections_mutex_). ----
  /// Null for the root of the map's spanning tree.
  std::shared_ptr<KeyFrame> GetParent() const;
  /// Children alive, by increasing id.
  std::vector<std::shared_ptr<KeyFrame>> GetChildren() const;
  bool HasChild(KeyFrameId child) const;
  /// Moves this keyframe under `parent` (updates both keyframes' child sets).
  void ChangeParent(const std::shared_ptr<KeyFrame>& parent);
  void AddLoopEdge(const std::shared_ptr<KeyFrame>& other);
  std::vector<std::shared_ptr<KeyFrame>> GetLoopEdges() const;

  // ---- Life cycle. ----
  /// True once erased from the Map (Map::EraseKeyFrame).
  bool IsBad() const { return bad_.load(); }
  /// A protected keyframe (e.g. a loop candidate being processed) is not
  /// erased by Map::EraseKeyFrame.
  void SetProtected(bool is_protected);
  bool IsProtected() const;

  // A bag-of-words vector will be added here by the place-recognition module.

 private:
  friend class Map;
  struct Connection {
    std::weak_ptr<KeyFrame> keyframe;
    int weight = 0;
  };

  void SetMapPointAt(size_t i, const std::shared_ptr<MapPoint>& point);
  void ClearMapPointAt(size_t i);
  /// Clears all associations and returns the points that were associated.
  std::vector<std::shared_ptr<MapPoint>> TakeAllMapPoints();
  void AddConnection(const std::shared_ptr<KeyFrame>& other, int weight);
  void EraseConnection(KeyFrameId other);
  /// Requires connections_mutex_ held: rebuilds ordered_ from connections_.
  void SortConnectionsLocked();
  void AddChild(const std::shared_ptr<KeyFrame>& child);
  void EraseChild(KeyFrameId child);
  /// Marks bad, freezes T_c_parent and clears the covisibility; returns the
  /// connected keyframes to unlink.
  std::vector<std::shared_ptr<KeyFrame>> MarkBad();

  const KeyFrameId id_;
  const FrameId frame_id_;
  const double timestamp_;
  const std::shared_ptr<const FeatureSet> features_;

  mutable std::mutex pose_mutex_;
  SE3 T_c_w_;         ///< Guarded by pose_mutex_.
  SE3 T_c_parent_;    ///< Guarded by pose_mutex_; set when erased.
  double map_scale_ = 1.0;               ///< Guarded by pose_mutex_ (frozen when erased).
  double parent_map_scale_erased_ = 1.0; ///< Guarded by pose_mutex_: the parent's, when erased.

  mutable std::mutex features_mutex_;
  std::vector<std::weak_ptr<MapPoint>> map_points_;  ///< Guarded by features_mutex_.

  mutable std::mutex connections_mutex_;
  std::map<KeyFrameId, Connection> connections_;        ///< Guarded by connections_mutex_.
  std::vector<std::pair<KeyFrameId, int>> ordered_;     ///< Guarded by connections_mutex_.
  bool first_connection_ = true;                        ///< Guarded by connections_mutex_.
  std::shared_ptr<KeyFrame> parent_;                    ///< Guarded by connections_mutex_.
  std::map<KeyFrameId, std::weak_ptr<KeyFrame>> children_;    ///< Guarded by connections_mutex_.
  std::map<KeyFrameId, std::weak_ptr<KeyFrame>> loop_edges_;  ///< Guarded by connections_mutex_.
  bool protected_ = false;                              ///< Guarded by connections_mutex_.

  std::atomic<bool> bad_{false};
};

/// A camera pose held relative to a keyframe (a frame's offset to its
/// reference keyframe), so that it follows the keyframe's later corrections,
/// including a loop correction's change of scale there.
struct KeyFrameOffset {
  SE3 T_c_ref = SE3::Identity();  ///< Camera from keyframe, as measured.
  double map_scale = 1.0;         ///< The keyframe's MapScale() then.

  static KeyFrameOffset Measure(const SE3& T_c_w, const KeyFrame& reference);
  /// The camera's T_c_w on the keyframe's current pose and scale.
  SE3 Apply(const KeyFrame& reference) const;
  /// What the offset's translation has been multiplied by since measured.
  double ScaleChange(const KeyFrame& reference) const { return reference.MapScale() / map_scale; }
};

}  // namespace fwslam
