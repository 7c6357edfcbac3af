#pragma once
// MapMerging (ORB-SLAM3's "welding"): owned by LoopClosing and run by its
// thread (or, deterministic, its synchronous step), so a merge and a loop
// correction never run at once. LoopClosing finds the place: a keyframe of the
// active map verified against a keyframe of another map of the Atlas with the
// loop's verification (consistency or confirmation by covisibles, pose first,
// guided matching), without the drift bound; the alignment is a Sim(3), the
// scale of a monocular map being free. Merge() then, with LocalMapping paused:
//  1. under both maps' UpdateMutex (Tracking tracks under the active one's),
//     moves the whole active map into the other map's frame by that Sim(3)
//     (every keyframe, those Tracking made that the mapper has not started
//     included, with its map scale, and every point; erased keyframes and
//     the frames' trajectory records follow their keyframes), hands every
//     entity to the other map (Map::MergeInto) and makes it the active map
//     (Atlas::RemoveMergedMap); Tracking re-poses its last frame at its next
//     frame (BigChangeCount, Map::Absorbed) and goes on without a reset;
//  2. the seam: the keyframe takes the other map's points it matched; the two
//     windows (the keyframe and the matched keyframe, each with its best
//     windowKeyFrames covisibles) fuse each other's points; the active map's
//     spanning tree is re-rooted at the keyframe and hung under the matched
//     one, a merge edge (a loop edge) joins the two, and the windows'
//     connections are refreshed (covisibility across the seam);
//  3. welding BA: the active map's window keyframes and their points free,
//     every other keyframe that sees those points fixed (the other map stays
//     where it was);
//  4. the merged map's essential graph, the other map's keyframes and the
//     welded window fixed: the rest of the former active map follows the
//     weld; every point follows its reference keyframe.
// The KeyFrameDatabase needs nothing: it holds keyframes, not maps.

#include <map>
#include <memory>
#include <optional>
#include <unordered_set>
#include <vector>

#include "fwslam/core/timer.h"
#include "fwslam/geometry/sim3.h"
#include "fwslam/map/atlas.h"
#include "fwslam/matching/orb_matcher.h"
#include "fwslam/slam/mapper_interfaces.h"
#include "fwslam/slam/slam_options.h"

namespace fwslam {

/// What LoopClosing's verification found between the active map and another.
struct MergeMatch {
  std::shared_ptr<KeyFrame> keyframe;  ///< Of the active map.
  std::shared_ptr<KeyFrame> other;     ///< Of the other map: the place `keyframe` re-observed.
  /// `keyframe`'s pose in the other map's world, in active-map units
  /// (x_keyframe = s (R x_other + t)).
  Sim3 S_c_w;
  /// Per keypoint of `keyframe`: the other map's point it matched (or null).
  std::vector<std::shared_ptr<MapPoint>> matches;
};

/// One merge done.
struct MergeRecord {
  KeyFrameId current;  ///< The active map's keyframe that found the other map.
  KeyFrameId other;    ///< The keyframe of the other map it matched.
  MapId merged;        ///< The active map, merged away.
  MapId into;          ///< The map that absorbed it (active from then on).
  double scale = 1.0;  ///< Of the Sim(3): active-map units per unit of the other map.
  int matches = 0;     ///< Verified matches of the keyframe's window.
  size_t keyframes_moved = 0;  ///< Keyframes handed over.
  double ms = 0.0;     ///< The whole merge (and a global BA after it, if on), ms.
};

class MapMerging {
 public:
  /// `mapper` (null: none) is paused during a merge and must outlive this.
  MapMerging(const MapMergingOptions& options, const LoopClosingOptions& loop, const ORBmatcherOptions& matcher,
             std::shared_ptr<Atlas> atlas, MapperControl* mapper);

  const MapMergingOptions& Options() const { return options_; }

  /// Merges the active map `current` into `other` at `match` (steps 1-4).
  /// Returns the times of its stages (move, fuse, weld_ba, pose_graph, total,
  /// ms), or nothing, changing nothing, when the match went stale before the
  /// maps were locked (`current` no longer active, a keyframe erased).
  std::optional<StageTimes> Merge(const std::shared_ptr<Map>& current, const std::shared_ptr<Map>& other,
                                  const MergeMatch& match, size_t* keyframes_moved = nullptr);

 private:
  /// Step 1; false if stale. Returns the keyframes moved in *moved.
  bool MoveIntoOther(const std::shared_ptr<Map>& current, const std::shared_ptr<Map>& other, const MergeMatch& match,
                     size_t* moved);
  /// Step 2: fusion, spanning tree, connections; the new cross-seam links.
  void SewSeam(Map& map, const MergeMatch& match, const std::vector<std::shared_ptr<KeyFrame>>& current_window,
               const std::vector<std::shared_ptr<KeyFrame>>& other_window,
               std::map<KeyFrameId, std::unordered_set<KeyFrameId>>* new_links) const;

  const MapMergingOptions options_;
  const LoopClosingOptions loop_;
  ORBmatcher matcher_;
  const std::shared_ptr<Atlas> atlas_;
  MapperControl* const mapper_;  ///< Not owned; null without a mapper.
};

}  // namespace fwslam
