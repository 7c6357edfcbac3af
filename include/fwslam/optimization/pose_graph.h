#pragma once
// Pose-graph ("essential graph") optimization over keyframe Sim(3) poses,
// the loop correction's global step. Nodes are keyframe poses S_c_w (a rigid
// pose enters as scale 1); an edge (i, j) holds a measured relative pose
// S_i_j = S_i_w S_j_w^-1 (camera j into camera i), taken from the map before
// the correction for the old edges (spanning tree, strong covisibility,
// earlier loops) and from the corrected poses for the new loop links. The
// residual of an edge is the error E = S_i_j_measured^-1 S_i_w S_j_w^-1 in
// 7 coordinates,
//   r = sqrt(weight) [2 vec(q_E) (w >= 0); t_E; log s_E],
// zero at E = identity and locally the Sim(3) tangent: rotation (rad),
// translation (map units at camera i) and log scale weigh alike, as in
// ORB-SLAM's identity information. At least one node must be fixed (the
// gauge: the loop keyframe, which keeps the old part of the map in place).

#include <atomic>
#include <vector>

#include "fwslam/geometry/sim3.h"

namespace fwslam {

struct PoseGraphNode {
  Sim3 S_c_w;          ///< Initial estimate.
  bool fixed = false;
};

struct PoseGraphEdge {
  int i = -1;          ///< Node indices.
  int j = -1;
  Sim3 S_i_j;          ///< Measured relative pose (camera j into camera i).
  double weight = 1.0; ///< Multiplies the squared residual.
};

struct PoseGraphOptions {
  int max_iterations = 20;  ///< LM iterations (ORB-SLAM: 20).
  int num_threads = 1;      ///< 1 gives bit-identical results.
  /// Checked after every iteration; stops the solve, keeping the progress. May be null.
  const std::atomic<bool>* abort = nullptr;
  void Check() const;
};

struct PoseGraphResult {
  std::vector<Sim3> S_c_w;  ///< Per node (fixed ones unchanged).
  double initial_cost = 0.0;
  double final_cost = 0.0;
  int iterations = 0;
  double solve_ms = 0.0;
};

/// Throws Error on bad options or input (edge index out of range or a
/// self-edge, non-positive weight or scale, no fixed node).
PoseGraphResult OptimizePoseGraph(const std::vector<PoseGraphNode>& nodes, const std::vector<PoseGraphEdge>& edges,
                                  const PoseGraphOptions& options = {});

}  // namespace fwslam
