#pragma once
// KeyFrame: a Frame promoted into the map. It shares the Frame's immutable
// FeatureSet and adds a mutable pose, the map point of each keypoint, its
// covisibility connections, its place in the spanning tree and loop edges.
// A loaded map builds keyframes from their stored fields (KeyFrameData,
// MapBuilder). No bag-of-words vector here: the map module knows no
// vocabulary; place recognition's KeyFrameDatabase keeps each keyframe's.
//
// References (no cycles, so an erased keyframe is really freed):
//  - keypoint -> MapPoint: std::weak_ptr (the Map owns points);
//  - covisible keyframes, children, loop edges: std::weak_ptr;
//  - parent: std::shared_ptr. Parents never hold their children strongly, so
//    this cannot form a cycle; it keeps an erased keyframe's ancestors alive for
//    as long as someone still holds it, which is what lets T_c_w() of an erased
//    keyframe follow its surviving ancestors. Holding erased keyframes is not
//    needed for that: the Map keeps a small ErasedKeyFrame record of each one
//    and Map::ResolveKeyFrame follows those with the same arithmetic.
//
// Locking: pose_mutex_ (pose, map scale, frozen erasure record),
// features_mutex_ (keypoint -> point associations), connections_mutex_
// (covisibility, spanning tree, loop edges, protection). A KeyFrame holds at
// most one of its mutexes at a time and never holds one while calling into
// another entity, so these leaf locks cannot deadlock.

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

/// A keyframe's pose and map scale read together (KeyFrame::PoseAndScale,
/// Map::ResolveKeyFrame).
struct KeyFramePoseAndScale {
  SE3 T_c_w = SE3::Identity();
  double map_scale = 1.0;  ///< KeyFrame::MapScale().
};

/// What is left of an erased keyframe: its pose relative to its spanning-tree
/// parent and the two map scales, frozen when it was erased (~160 bytes, no
/// features). Never re-parented afterwards (KeyFrame::ChangeParent refuses an
/// erased keyframe), so a record is immutable once written.
struct ErasedKeyFrame {
  KeyFrameId id;
  KeyFrameId parent;               ///< Spanning-tree parent at erasure (live or erased since).
  SE3 T_c_parent = SE3::Identity();  ///< Camera from parent, at erasure.
  double map_scale = 1.0;          ///< The keyframe's own MapScale() at erasure.
  double parent_map_scale = 1.0;   ///< The parent's MapScale() at erasure.

  /// The erased keyframe's pose and scale on its parent's current ones: the
  /// offset's translation scales as the parent's map did since the erasure.
  /// The one place this arithmetic lives (KeyFrame and Map both call it), so
  /// both give bit-identical results.
  KeyFramePoseAndScale Follow(const KeyFramePoseAndScale& parent_now) const {
    SE3 T = T_c_parent;
    T.translation() *= parent_now.map_scale / parent_map_scale;
    return {T * parent_now.T_c_w, map_scale * parent_now.map_scale / parent_map_scale};
  }
};

/// The fields of a KeyFrame that are its own (the graph around it, its point
/// associations included, is MapData's). KeyFrame::Data() gives them back.
struct KeyFrameData {
  KeyFrameId id;
  FrameId source_frame_id;
  double timestamp = 0;
  std::shared_ptr<const FeatureSet> features;  ///< Shared, not copied.
  SE3 T_c_w = SE3::Identity();
  double map_scale = 1.0;                  ///< KeyFrame::MapScale().
  Mat3 R_virtual_real = Mat3::Identity();  ///< Frame::R_virtual_real() of the source frame.
  bool is_protected = false;               ///< KeyFrame::IsProtected().
};

class KeyFrame : public std::enable_shared_from_this<KeyFrame> {
 public:
  /// Use Map::CreateKeyFrame. The frame's pose must be set.
  KeyFrame(KeyFrameId id, const Frame& frame);
  /// Use MapBuilder. Throws Error naming the keyframe and the bad field (no
  /// features, a non-finite pose or timestamp, a non-rotation, a scale <= 0).
  explicit KeyFrame(const KeyFrameData& data);
  /// Its own fields, as a live keyframe holds them.
  KeyFrameData Data() const;

  KeyFrameId Id() const { return id_; }
  FrameId SourceFrameId() const { return frame_id_; }
  double Timestamp() const { return timestamp_; }
  /// The stabilizer's rotation of the source frame (Frame::R_virtual_real),
  /// copied when the keyframe was made: the real camera is
  /// [R_virtual_real^T | 0] * T_c_w().
  const Mat3& R_virtual_real() const { return R_virtual_real_; }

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
  // ---- parent: ErasedKeyFrame::Follow of the record frozen at erasure. ----
  /// Pose and map scale together (one walk up an erased keyframe's parents).
  KeyFramePoseAndScale PoseAndScale() const;
  SE3 T_c_w() const { return PoseAndScale().T_c_w; }
  SE3 T_w_c() const { return T_c_w().inverse(); }
  Vec3 CameraCenter() const { return T_w_c().translation(); }
  void SetPose(const SE3& T_c_w);
  /// How much the map around this keyframe has been scaled since it was made:
  /// a loop correction's Sim(3) multiplies the depths it sees by a factor
  /// (RescaleMap). A monocular offset measured from it (KeyFrameOffset) is in
  /// the units of its time and scales the same way. Erased: follows the parent.
  double MapScale() const { return PoseAndScale().map_scale; }
  /// No-op once erased (the scale is frozen in the erasure record).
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
  /// Throws Error for an erased keyframe: its parent is frozen with its record.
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

 private:
  friend class Map;
  friend class MapBuilder;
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
  struct Erasure {
    ErasedKeyFrame record;                           ///< What MarkBad froze.
    std::vector<std::shared_ptr<KeyFrame>> connected;  ///< Covisible keyframes to unlink.
  };
  /// Marks bad, freezes the pose relative to the parent and the map scales,
  /// and clears the covisibility.
  Erasure MarkBad();

  const KeyFrameId id_;
  const FrameId frame_id_;
  const double timestamp_;
  const std::shared_ptr<const FeatureSet> features_;
  const Mat3 R_virtual_real_;

  mutable std::mutex pose_mutex_;
  SE3 T_c_w_;                ///< Guarded by pose_mutex_.
  double map_scale_ = 1.0;   ///< Guarded by pose_mutex_.
  /// Guarded by pose_mutex_: written once by MarkBad, before bad_ is set.
  ErasedKeyFrame erased_;
  bool frozen_ = false;      ///< Guarded by pose_mutex_: erased_ written; map_scale_ no longer changes.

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

  static KeyFrameOffset Measure(const SE3& T_c_w, const KeyFrame& reference) {
    return Measure(T_c_w, reference.PoseAndScale());
  }
  /// From the keyframe's pose and scale (e.g. Map::ResolveKeyFrame's).
  static KeyFrameOffset Measure(const SE3& T_c_w, const KeyFramePoseAndScale& reference);
  /// The camera's T_c_w on the keyframe's current pose and scale.
  SE3 Apply(const KeyFrame& reference) const { return Apply(reference.PoseAndScale()); }
  /// The same from a resolved pose and scale (bit-identical to the above for
  /// the same keyframe, live or erased).
  SE3 Apply(const KeyFramePoseAndScale& reference) const;
  /// What the offset's translation has been multiplied by since measured.
  double ScaleChange(const KeyFrame& reference) const { return reference.MapScale() / map_scale; }
  double ScaleChange(const KeyFramePoseAndScale& reference) const { return reference.map_scale / map_scale; }
};

}  // namespace fwslam
