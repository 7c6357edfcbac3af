#pragma once
// Adapters between the Map and the optimization module's plain-data problems:
// bundle adjustment of a set of keyframes and the points they see, and the
// motion-only pose optimization of a Frame. Private to the slam module.

#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "fwslam/map/frame.h"
#include "fwslam/map/map.h"
#include "fwslam/optimization/bundle_adjustment.h"
#include "fwslam/optimization/pose_optimization.h"

namespace fwslam {

struct MapBAStats {
  int num_keyframes = 0;  ///< Free keyframes.
  int num_fixed = 0;      ///< Fixed keyframes (gauge and window border).
  int num_points = 0;
  int num_outliers = 0;  ///< Observations erased.
  bool aborted = false;
  int iterations = 0;  ///< LM iterations over both stages.
  double solve_ms = 0.0;
};

/// Bundle adjustment of `local` keyframes and every point they see. Other
/// keyframes seeing those points are fixed, as is the map's root (the gauge).
/// Writes poses and points back under the map's UpdateMutex, erases outlier
/// observations, and refreshes the points' normals and depth ranges.
/// `before_write`, if set, runs after the solve and before anything is
/// written (global BA pauses local mapping there, so that no local BA begun
/// on the old map writes over the result).
MapBAStats BundleAdjustMap(Map& map, const std::vector<std::shared_ptr<KeyFrame>>& local,
                           const BundleAdjustmentOptions& options,
                           const std::function<void()>& before_write = nullptr);

/// Motion-only BA of `frame` on its matched map points, starting from its
/// current pose. Outlier and behind-camera matches are cleared from the frame;
/// on success the pose is updated. Returns the number of inliers (0 when too
/// few matches to try).
int OptimizeFramePose(Frame& frame, const PoseOptimizationOptions& options, const RotationPrior& prior = {});

/// The same for a keyframe seen from *T_c_w (e.g. placed in a loop's old
/// world), on `matches` (one entry per keypoint, null = none) instead of its
/// own points: outliers are set to null and *T_c_w is updated on success.
int OptimizeKeyFramePose(const KeyFrame& keyframe, SE3* T_c_w, std::vector<std::shared_ptr<MapPoint>>* matches,
                         const PoseOptimizationOptions& options);

}  // namespace fwslam
