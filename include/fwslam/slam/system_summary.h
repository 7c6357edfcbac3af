#pragma once
// Read-only views of a running or finished System for reporting (stats.json,
// the end-of-run summary, benchmarks, a viewer): copies taken under the
// owners' locks, so a caller may keep them while the System runs on, and
// never reaches into Tracking, LocalMapping, LoopClosing or the Atlas.

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "fwslam/core/timer.h"
#include "fwslam/core/types.h"
#include "fwslam/io/trajectory_io.h"
#include "fwslam/map/ids.h"
#include "fwslam/slam/loop_closing.h"
#include "fwslam/slam/scale_monitor.h"

namespace fwslam {

/// The figures of a run so far.
struct SystemSummary {
  int initializations = 0;       ///< Maps initialized (1 when tracking was never lost).
  int first_tracked_index = -1;  ///< Push index of the first frame tracked (-1 if none).
  int relocalizations = 0;       ///< Successful relocalizations.
  StageStatistics tracking;                  ///< Per frame: preprocess, extract, track, ms.
  StageStatistics relocalization_attempts;   ///< Per attempt: query, pnp, optimize, total, ms.
  StageStatistics relocalization_successes;  ///< The same, successful ones only.
  StageStatistics mapping;                   ///< Per keyframe, each local-mapping stage, ms.
  size_t keyframes_mapped = 0;               ///< Keyframes LocalMapping processed.
  StageStatistics loop_closing;              ///< Per keyframe: detect, verify, correct, total, ms.
  StageStatistics loop_corrections;          ///< Per correction: fuse, pose_graph, global_ba, total, ms.
  std::vector<LoopRecord> loops;             ///< Loops closed, in order.
  StageStatistics map_merging;               ///< Per merge: move, fuse, weld_ba, pose_graph, global_ba, total, ms.
  std::vector<MergeRecord> merges;           ///< Maps merged, in order.
  std::vector<ScaleCollapse> scale_collapses;  ///< The scale self-check's findings, in order.
  size_t maps = 0;                           ///< Maps in the Atlas.
  MapId active_map;
  size_t active_keyframes = 0;
  /// Frames TrackMonocular refused: their timestamp was not after the previous frame's.
  size_t frames_out_of_order = 0;
};

/// The active map's geometry at one moment.
struct MapSnapshot {
  MapId id;
  std::vector<StampedPose> keyframes;  ///< Real camera poses, by keyframe id.
  std::vector<Vec3> points;            ///< World positions of the valid (not bad) points.
};

/// One keyframe of a map and its edges, for a viewer (System::MapGraph).
struct KeyFrameNode {
  KeyFrameId id;
  double timestamp = 0.0;
  SE3 T_w_c = SE3::Identity();     ///< The real camera's pose.
  std::optional<KeyFrameId> parent;  ///< Spanning-tree parent (none for the root).
  /// Covisible keyframes sharing at least the asked number of points, with that number.
  std::vector<std::pair<KeyFrameId, int>> covisibles;
  std::vector<KeyFrameId> loops;   ///< Loop edges (KeyFrame::GetLoopEdges).
};

/// A map's keyframes, the graph between them and its valid points.
struct MapGraphSnapshot {
  MapId id;
  std::vector<KeyFrameNode> keyframes;  ///< By increasing id.
  std::vector<Vec3> points;             ///< World positions of the valid (not bad) points.
};

}  // namespace fwslam
