#pragma once
// The essential graph of a map (ORB-SLAM's pose graph over Sim(3) keyframe
// poses: spanning tree, loop and merge edges, strong covisibility) and the
// write-back of its optimized poses, shared by the loop correction
// (loop_correction.cc) and the map merge (map_merging.cc). Private to the slam
// module.

#include <map>
#include <memory>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "fwslam/geometry/sim3.h"
#include "fwslam/map/map.h"
#include "fwslam/optimization/pose_graph.h"

namespace fwslam {

/// A keyframe pose a correction moved: before and after, as Sim(3) poses S_c_w.
struct CorrectedPose {
  Sim3 before;
  Sim3 after;
};
using CorrectedPoses = std::unordered_map<KeyFrameId, CorrectedPose>;
/// Per keyframe, the keyframes it became connected to by the correction.
using NewLinks = std::map<KeyFrameId, std::unordered_set<KeyFrameId>>;

struct EssentialGraph {
  std::vector<std::shared_ptr<KeyFrame>> keyframes;  ///< The map's live keyframes, by id; node k is keyframes[k].
  std::vector<PoseGraphNode> nodes;
  std::vector<PoseGraphEdge> edges;
  std::unordered_map<KeyFrameId, size_t> index;  ///< Node of each keyframe.
};

/// Nodes start from the corrected (after) poses, the map's own for the
/// keyframes not in `corrected`; the keyframes in `fixed` hold the gauge.
/// Edges (spanning tree, loop edges, covisibility of at least `min_weight`)
/// are measured on the poses before the correction, except `new_links`
/// (added first), measured on the corrected poses.
EssentialGraph BuildEssentialGraph(const Map& map, const std::unordered_set<KeyFrameId>& fixed,
                                   const CorrectedPoses& corrected, const NewLinks& new_links, int min_weight);

/// Writes the optimized poses (one per node) back under the map's
/// UpdateMutex: each keyframe takes its pose and the change of its map scale,
/// and every point moves with its anchor (`anchors`, else its reference
/// keyframe) as that keyframe moved from its node's start; then the points'
/// normals and depth ranges are refreshed.
void ApplyEssentialGraph(Map& map, const EssentialGraph& graph, const std::vector<Sim3>& optimized,
                         const std::unordered_map<MapPointId, KeyFrameId>& anchors);

}  // namespace fwslam
