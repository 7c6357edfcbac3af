#pragma once
// MapBuilder: a Map from plain data and back (map_data.h). The only code
// besides Map itself that sets the graph's private links (observations,
// covisibility, spanning tree, loop edges, erasure records) directly, which is
// why it is a friend of Map, KeyFrame and MapPoint: a loader must restore the
// graph as it was, not re-derive it through the editing API (which would
// recount covisibility, pick other parents and reference keyframes).

#include <memory>

#include "fwslam/map/ids.h"
#include "fwslam/map/map.h"
#include "fwslam/map/map_data.h"

namespace fwslam {

class MapBuilder {
 public:
  /// A new Map with `data`'s entities and graph, drawing later ids from
  /// `ids`, whose counters are raised past every id in `data` (live and
  /// erased keyframes, points, the map) so that no id is handed out twice.
  /// Validates everything first-hand: each id unique, each referenced id
  /// present, keypoint indices in range, one point per keypoint, no self
  /// edges, positive weights, a spanning tree without cycles whose root has no
  /// parent, erased chains that end at a live keyframe. Throws Error
  /// "MapData of map <id>: <what is wrong>".
  static std::shared_ptr<Map> Build(const MapData& data, std::shared_ptr<IdSource> ids,
                                    const MapOptions& options = {});

  /// The map's complete plain data. Holds the map's structural lock
  /// (graph_mutex_) while reading, so observations and erasures are
  /// consistent; a caller that needs the poses and positions consistent with
  /// each other too holds map.UpdateMutex() around it (the lock order allows
  /// it). Edges to anything not in the map (a keyframe erased meanwhile) are
  /// left out. Exact when no other thread edits the map.
  static MapData Snapshot(Map& map);

 private:
  /// Build's steps (map_builder.cc); a member, so it shares the friendship.
  class Assembler;
};

}  // namespace fwslam
