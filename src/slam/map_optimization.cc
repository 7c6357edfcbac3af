#include "map_optimization.h"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

namespace fwslam {

MapBAStats BundleAdjustMap(Map& map, const std::vector<std::shared_ptr<KeyFrame>>& local,
                           const BundleAdjustmentOptions& options, const std::function<void()>& before_write) {
  MapBAStats stats;
  BundleAdjustmentProblem problem;
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  std::unordered_map<KeyFrameId, int> keyframe_index;
  const std::shared_ptr<KeyFrame> root = map.RootKeyFrame();
  auto add_keyframe = [&](const std::shared_ptr<KeyFrame>& keyframe, bool fixed) {
    const auto it = keyframe_index.find(keyframe->Id());
    if (it != keyframe_index.end()) return it->second;
    const int index = static_cast<int>(keyframes.size());
    keyframe_index.emplace(keyframe->Id(), index);
    keyframes.push_back(keyframe);
    problem.keyframes.push_back({keyframe->T_c_w(), fixed || keyframe == root});
    return index;
  };
  for (const std::shared_ptr<KeyFrame>& keyframe : local) {
    if (keyframe && !keyframe->IsBad()) add_keyframe(keyframe, false);
  }
  if (keyframes.empty()) return stats;
  problem.intrinsics = keyframes.front()->Intrinsics();

  std::vector<std::shared_ptr<MapPoint>> points;
  std::unordered_set<MapPointId> seen;
  for (size_t k = 0; k < local.size(); ++k) {
    if (!local[k] || local[k]->IsBad()) continue;
    for (const std::shared_ptr<MapPoint>& point : local[k]->GetMapPoints()) {
      if (seen.insert(point->Id()).second) points.push_back(point);
    }
  }

  // Observations in front of their camera; the others are dropped as outliers.
  struct Link {
    std::shared_ptr<KeyFrame> keyframe;
    size_t index;
  };
  std::vector<Link> links;
  std::vector<Link> behind;
  for (const std::shared_ptr<MapPoint>& point : points) {
    const Vec3 p_w = point->Position();
    const int point_index = static_cast<int>(problem.points.size());
    bool observed = false;
    for (const auto& [id, observation] : point->Observations()) {
      const std::shared_ptr<KeyFrame> keyframe = observation.keyframe.lock();
      if (!keyframe || keyframe->IsBad()) continue;
      const int k = add_keyframe(keyframe, true);
      const Vec3 p_c = problem.keyframes[static_cast<size_t>(k)].T_c_w * p_w;
      if (!(p_c.z() > options.min_depth)) {
        behind.push_back({keyframe, observation.index});
        continue;
      }
      const cv::KeyPoint& kp = keyframe->UndistortedKeypoint(observation.index);
      problem.observations.push_back(
          {k, point_index, Vec2(kp.pt.x, kp.pt.y), keyframe->Pyramid().InvSigma2(kp.octave)});
      links.push_back({keyframe, observation.index});
      observed = true;
    }
    // One entry per point keeps the indices aligned; an unobserved one stays fixed.
    problem.points.push_back({p_w, !observed});
    if (!observed) points[static_cast<size_t>(point_index)] = nullptr;
  }
  for (const BAKeyFrame& keyframe : problem.keyframes) {
    if (keyframe.fixed)
      ++stats.num_fixed;
    else
      ++stats.num_keyframes;
  }
  if (stats.num_fixed == 0) problem.keyframes.front().fixed = true;
  stats.num_points = static_cast<int>(problem.points.size());

  if (!problem.observations.empty()) {
    const BundleAdjustmentResult result = BundleAdjustment(problem, options);
    stats.aborted = result.summary.aborted;
    stats.iterations = result.summary.iterations;
    stats.solve_ms = result.summary.solve_ms;
    if (before_write) before_write();
    {
      std::lock_guard<std::mutex> lock(map.UpdateMutex());
      for (size_t k = 0; k < keyframes.size(); ++k) {
        if (!problem.keyframes[k].fixed) keyframes[k]->SetPose(result.T_c_w[k]);
      }
      for (size_t p = 0; p < points.size(); ++p) {
        if (points[p] && !problem.points[p].fixed) points[p]->SetPosition(result.p_w[p]);
      }
    }
    for (const int o : result.outlier_indices) {
      const Link& link = links[static_cast<size_t>(o)];
      map.EraseObservation(link.keyframe, link.index);
      ++stats.num_outliers;
    }
  }
  for (const Link& link : behind) {
    map.EraseObservation(link.keyframe, link.index);
    ++stats.num_outliers;
  }
  for (const std::shared_ptr<MapPoint>& point : points) {
    if (point && !point->IsBad()) point->UpdateNormalAndDepth();
  }
  return stats;
}

namespace {

/// Motion-only BA of `image` (a Frame or KeyFrame: keypoints, pyramid,
/// intrinsics) from *T_c_w on the points point_of(i) gives; clear(i) drops a
/// bad, behind-camera or outlier match. Returns the inliers (0: too few to try).
template <typename Image, typename PointOf, typename Clear>
int OptimizePoseOnMatches(const Image& image, SE3* T_c_w, PointOf point_of, Clear clear,
                          const PoseOptimizationOptions& options, const RotationPrior& prior) {
  PoseOptimizationProblem problem;
  problem.intrinsics = image.Intrinsics();
  problem.T_c_w = *T_c_w;
  problem.rotation_prior = prior;
  std::vector<size_t> indices;
  for (size_t i = 0; i < image.NumFeatures(); ++i) {
    const std::shared_ptr<MapPoint> point = point_of(i);
    if (!point) continue;
    if (point->IsBad()) {
      clear(i);
      continue;
    }
    const Vec3 p_w = point->Position();
    if (!((problem.T_c_w * p_w).z() > options.min_depth)) {
      clear(i);
      continue;
    }
    const cv::KeyPoint& kp = image.UndistortedKeypoint(i);
    problem.observations.push_back({Vec2(kp.pt.x, kp.pt.y), image.Pyramid().InvSigma2(kp.octave), p_w});
    indices.push_back(i);
  }
  if (static_cast<int>(indices.size()) < options.min_inliers) return 0;
  const PoseOptimizationResult result = PoseOptimization(problem, options);
  if (!result.success) return result.num_inliers;
  *T_c_w = result.T_c_w;
  for (size_t k = 0; k < indices.size(); ++k) {
    if (!result.inliers[k]) clear(indices[k]);
  }
  return result.num_inliers;
}

}  // namespace

int OptimizeFramePose(Frame& frame, const PoseOptimizationOptions& options, const RotationPrior& prior) {
  SE3 T_c_w = frame.T_c_w();
  const int inliers = OptimizePoseOnMatches(
      frame, &T_c_w, [&](size_t i) { return frame.GetMapPoint(i); }, [&](size_t i) { frame.ClearMapPoint(i); },
      options, prior);
  if (inliers >= options.min_inliers) frame.SetPose(T_c_w);
  return inliers;
}

int OptimizeKeyFramePose(const KeyFrame& keyframe, SE3* T_c_w, std::vector<std::shared_ptr<MapPoint>>* matches,
                         const PoseOptimizationOptions& options) {
  return OptimizePoseOnMatches(
      keyframe, T_c_w, [&](size_t i) { return (*matches)[i]; }, [&](size_t i) { (*matches)[i] = nullptr; }, options,
      RotationPrior{});
}

}  // namespace fwslam
