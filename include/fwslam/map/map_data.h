#pragma once
// MapData: one Map as plain data, everything needed to rebuild it exactly —
// the keyframes' and points' own fields (KeyFrameData, MapPointData), every
// edge of its graph and the records of its erased keyframes. No file format:
// a map file is written from and read into this. MapBuilder::Snapshot makes it
// from a Map, MapBuilder::Build makes a Map from it, and
// Snapshot(Build(Snapshot(map))) == Snapshot(map).
//
// Every list is in increasing order of its first id (then of the second), as
// Snapshot writes it; Build accepts any order.

#include <cstddef>
#include <optional>
#include <vector>

#include "fwslam/map/ids.h"
#include "fwslam/map/key_frame.h"
#include "fwslam/map/map_point.h"

namespace fwslam {

/// Keypoint `index` of `keyframe` sees `point` (both sides of the link).
struct ObservationData {
  KeyFrameId keyframe;
  size_t index = 0;
  MapPointId point;
};

/// `keyframe`'s covisibility connection to `other`: the points they share
/// when it was last counted. One entry per direction, as each keyframe holds
/// its own list (the map keeps both ends equal; a loader takes them as they are).
struct CovisibilityData {
  KeyFrameId keyframe;
  KeyFrameId other;
  int weight = 0;
};

/// `child`'s spanning-tree parent (the children lists follow from these).
struct SpanningTreeData {
  KeyFrameId child;
  KeyFrameId parent;
};

/// `keyframe`'s loop edge to `other` (one entry per direction, as added).
struct LoopEdgeData {
  KeyFrameId keyframe;
  KeyFrameId other;
};

struct MapData {
  MapId id;
  /// The spanning tree's root (the map's first keyframe); none for an empty map.
  std::optional<KeyFrameId> root;
  std::vector<KeyFrameData> keyframes;
  std::vector<MapPointData> points;
  std::vector<ObservationData> observations;
  std::vector<CovisibilityData> covisibility;
  std::vector<SpanningTreeData> spanning_tree;
  std::vector<LoopEdgeData> loop_edges;
  /// Keyframes erased from this map, whose poses Map::ResolveKeyFrame still follows.
  std::vector<ErasedKeyFrame> erased_keyframes;
};

}  // namespace fwslam
