#pragma once
// Map: owns the keyframes and map points of one connected reconstruction.
//
// Ownership: the only owning references to KeyFrames and MapPoints are the
// std::shared_ptrs in this Map's id-keyed containers (plus short-lived ones held
// by callers and Tracking's Frames). Everything else refers weakly, so Erase*
// really frees an entity once callers let go.
//
// Locking, outermost first (take them only in this order):
//  1. update_mutex_ (UpdateMutex()): held by bundle adjustment while it writes
//     poses and positions, and by whoever needs a consistent snapshot of them;
//  2. graph_mutex_: serializes structural edits (observations, replacement,
//     erasure), so two threads never re-parent the same spanning tree at once;
//  3. map_mutex_: guards the containers;
//  4. the entities' own mutexes (leaf locks, one at a time).
// No method here calls back into user code while holding a lock.
//
// Erased keyframes: EraseKeyFrame keeps a record of each (ErasedKeyFrame: its
// parent's id, its pose relative to the parent and the map scales, frozen at
// erasure; ~160 bytes, no features), so that ResolveKeyFrame gives the current
// pose of any keyframe this map ever held, live or erased, and a pose kept
// relative to it (KeyFrameOffset) follows later corrections, while the erased
// KeyFrame itself is freed once callers let go.
//
// Typical use (as src/slam does it):
//   Tracking:     Frame frame(id, t, features, intrinsics, w, h);  // a value, its own
//                 matcher.SearchByProjection(frame, last_frame, radius); ... frame.SetPose(T);
//                 initial map: CreateKeyFrame(first), CreateKeyFrame(frame),
//                 CreateMapPoint + AddObservation per triangulated match (Clear if
//                 it is rejected); new keyframe: CreateKeyFrame(frame), then
//                 AddObservation for each inlier, non-bad point of the frame
//                 (what AddObservations does in one call); then LocalMapping::InsertKeyFrame.
//   LocalMapping: points: UpdateNormalAndDepth(), ComputeDistinctiveDescriptor();
//                 kf->UpdateConnections(min_shared); new points: CreateMapPoint +
//                 AddObservation; culling: EraseMapPoint / EraseKeyFrame; duplicates:
//                 ORBmatcher::Fuse (which calls ReplaceMapPoint / AddObservation).
//   BA / loops:   hold UpdateMutex() while writing SetPose / SetPosition / RescaleMap;
//                 InformBigChange() after a loop correction.
//   Save / load:  MapBuilder::Snapshot(map) -> MapData -> MapBuilder::Build (map_builder.h).
//   Map merging:  the slam module moves this map's poses and points into the
//                 other map's frame, then MergeInto(other) hands over every
//                 entity; this map stays empty, MergedInto() names the survivor.

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "fwslam/core/types.h"
#include "fwslam/map/frame.h"
#include "fwslam/map/ids.h"
#include "fwslam/map/key_frame.h"
#include "fwslam/map/map_point.h"

namespace fwslam {

struct MapOptions {
  /// A point left with fewer observations than this after losing one (an
  /// erased keyframe or a rejected match) is erased: monocular points need two
  /// views to be constrained.
  int min_point_observations = 2;
  void Check() const;
};

class Map {
 public:
  /// Use MapBuilder::Build for a map from stored data.
  Map(MapId id, std::shared_ptr<IdSource> ids, const MapOptions& options = {});
  Map(const Map&) = delete;
  Map& operator=(const Map&) = delete;

  MapId Id() const { return id_; }
  const MapOptions& Options() const { return options_; }

  // ---- Creation (ids from the shared IdSource). ----
  /// New keyframe sharing the frame's features; its pose is the frame's (which
  /// must be set). Associations are not copied: add them with AddObservation.
  std::shared_ptr<KeyFrame> CreateKeyFrame(const Frame& frame);
  std::shared_ptr<MapPoint> CreateMapPoint(const Vec3& position_w,
                                           const std::shared_ptr<KeyFrame>& reference);
  /// Adds an entity made elsewhere (tests; MergeInto moves whole maps itself).
  /// Throws on a duplicate id, an erased keyframe's included.
  void AddKeyFrame(const std::shared_ptr<KeyFrame>& keyframe);
  void AddMapPoint(const std::shared_ptr<MapPoint>& point);

  // ---- Access (throw Error for an unknown id). ----
  std::shared_ptr<KeyFrame> GetKeyFrame(KeyFrameId id) const;
  std::shared_ptr<MapPoint> GetMapPoint(MapPointId id) const;
  bool HasKeyFrame(KeyFrameId id) const;
  bool HasMapPoint(MapPointId id) const;
  /// By increasing id.
  std::vector<std::shared_ptr<KeyFrame>> GetAllKeyFrames() const;
  std::vector<std::shared_ptr<MapPoint>> GetAllMapPoints() const;
  size_t NumKeyFrames() const;
  size_t NumMapPoints() const;
  /// The first keyframe added (the spanning-tree root); null for an empty map.
  std::shared_ptr<KeyFrame> RootKeyFrame() const;
  KeyFrameId MaxKeyFrameId() const;

  // ---- Poses of live and erased keyframes (map_mutex_, then the keyframes'). ----
  /// The current pose and map scale of keyframe `id` of this map: a live
  /// keyframe's own, an erased one's followed through the erasure records up
  /// to a live ancestor (ErasedKeyFrame::Follow), bit-identical to what the
  /// erased KeyFrame's T_c_w() / MapScale() give. None for an id this map
  /// never held (or dropped with Clear()).
  std::optional<KeyFramePoseAndScale> ResolveKeyFrame(KeyFrameId id) const;
  bool HasErasedKeyFrame(KeyFrameId id) const;
  size_t NumErasedKeyFrames() const;

  // ---- Structural edits (graph_mutex_). ----
  /// Links keypoint `index` of `keyframe` and `point` on both sides. A point
  /// already seen elsewhere in that keyframe moves to `index`; a point
  /// previously at `index` loses that observation.
  void AddObservation(const std::shared_ptr<KeyFrame>& keyframe, size_t index,
                      const std::shared_ptr<MapPoint>& point);
  /// Tracking's keyframe insertion: links every inlier, non-bad map point of
  /// `frame` to the same keypoint of `keyframe` (made from that frame, so the
  /// indices agree). Returns the number linked.
  int AddObservations(const std::shared_ptr<KeyFrame>& keyframe, const Frame& frame);
  /// Unlinks keypoint `index` of `keyframe` from its point; the point is erased
  /// if fewer than min_point_observations remain. Returns true if it was erased.
  bool EraseObservation(const std::shared_ptr<KeyFrame>& keyframe, size_t index);
  /// ORB-SLAM's MapPoint::SetBadFlag: marks the point bad, unlinks it from all
  /// its keyframes and removes it from the map. No-op for an unknown id.
  void EraseMapPoint(MapPointId id);
  /// ORB-SLAM's MapPoint::Replace: `by` takes over every observation of `old`
  /// (where a keyframe sees both, it keeps `by` and drops `old`), inherits
  /// old's visible/found counts and recomputes its descriptor; `old` becomes
  /// bad, ReplacedBy() returns `by`, and it is removed from the map.
  void ReplaceMapPoint(const std::shared_ptr<MapPoint>& old, const std::shared_ptr<MapPoint>& by);
  /// ORB-SLAM's KeyFrame::SetBadFlag: drops its covisibility edges and point
  /// observations (erasing points left with too few), re-parents its children
  /// in the spanning tree (each to its most covisible keyframe among the
  /// parent and the already re-parented siblings, else to the parent), marks
  /// it bad and removes it from the map. Returns false, changing nothing, for
  /// the root, a protected keyframe, one not yet in the spanning tree (no
  /// parent: UpdateConnections() found no older covisible) or an unknown id.
  /// Keeps the keyframe's ErasedKeyFrame record (see ResolveKeyFrame).
  bool EraseKeyFrame(KeyFrameId id);
  /// Drops every entity and every erased-keyframe record.
  void Clear();

  // ---- Map merging (graph_mutex_ and map_mutex_ of both maps, this one first). ----
  /// Moves every keyframe, map point and erased-keyframe record of this map
  /// into `survivor` (ids are unique across an Atlas, so none collides; the
  /// survivor keeps its root), which records this map and the maps it had
  /// absorbed (Absorbed()). Poses and positions are not touched: they must
  /// already be in the survivor's frame. This map is left empty and
  /// MergedInto() returns `survivor` from then on. Throws Error for a null or
  /// the same map, a survivor merged itself, or a map merged already.
  void MergeInto(const std::shared_ptr<Map>& survivor);
  /// The map this one was merged into (null if none): the map of keyframes
  /// handed over with this map's id before the merge.
  std::shared_ptr<Map> MergedInto() const;
  /// Whether map `id` was merged into this one (directly or through a map merged into it).
  bool Absorbed(MapId id) const;
  /// Every map merged into this one, by increasing id.
  std::vector<MapId> AbsorbedMaps() const;

  /// See the lock order above.
  std::mutex& UpdateMutex() { return update_mutex_; }

  /// Counter of large changes (loop correction, global BA, map merge): Tracking
  /// compares it with the value it last saw to know its velocity/last-frame
  /// poses are stale.
  void InformBigChange() { big_changes_++; }
  int BigChangeCount() const { return big_changes_.load(); }

 private:
  friend class MapBuilder;
  /// Requires graph_mutex_ held.
  void EraseMapPointLocked(const std::shared_ptr<MapPoint>& point,
                           const std::shared_ptr<MapPoint>& replaced_by);
  /// Requires graph_mutex_ held: unlinks one side of an observation and erases
  /// the point if it becomes under-observed.
  bool DropObservationLocked(const std::shared_ptr<MapPoint>& point, KeyFrameId keyframe);
  void ReparentChildrenLocked(const std::shared_ptr<KeyFrame>& keyframe);

  const MapId id_;
  const std::shared_ptr<IdSource> ids_;
  const MapOptions options_;

  std::atomic<int> big_changes_{0};
  std::mutex update_mutex_;
  std::mutex graph_mutex_;
  mutable std::mutex map_mutex_;
  std::map<KeyFrameId, std::shared_ptr<KeyFrame>> keyframes_;   ///< Guarded by map_mutex_.
  std::map<MapPointId, std::shared_ptr<MapPoint>> map_points_;  ///< Guarded by map_mutex_.
  std::shared_ptr<KeyFrame> root_;                              ///< Guarded by map_mutex_.
  /// Guarded by map_mutex_. Written once per keyframe by EraseKeyFrame (in the
  /// same critical section that removes it from keyframes_, so an id is always
  /// in exactly one of the two), never changed afterwards.
  std::map<KeyFrameId, ErasedKeyFrame> erased_keyframes_;
  std::shared_ptr<Map> merged_into_;  ///< Guarded by map_mutex_. Survivors never merge back: no cycle.
  std::vector<MapId> absorbed_;       ///< Guarded by map_mutex_, sorted.
};

/// The map a keyframe queued with `map` belongs to now: `map` itself, or the
/// map it was merged into (followed through later merges).
std::shared_ptr<Map> SurvivingMap(std::shared_ptr<Map> map);

}  // namespace fwslam
