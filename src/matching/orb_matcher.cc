#include "fwslam/matching/orb_matcher.h"

#include <cmath>
#include <limits>
#include <string>
#include <unordered_set>

#include "fwslam/core/error.h"
#include "fwslam/features/descriptor.h"

namespace fwslam {

namespace {


/// Best and second-best descriptor distances among candidates.
struct BestTwo {
  int best = std::numeric_limits<int>::max();
  int second = std::numeric_limits<int>::max();
  int best_level = -1;
  int second_level = -1;
  size_t best_index = 0;

  void Offer(int distance, int level, size_t index) {
    if (distance < best) {
      second = best;
      second_level = best_level;
      best = distance;
      best_level = level;
      best_index = index;
    } else if (distance < second) {
      second = distance;
      second_level = level;
    }
  }
};

/// Points already associated with a frame (raw pointers only as set keys).
std::unordered_set<const MapPoint*> AssociatedPoints(const Frame& frame) {
  std::unordered_set<const MapPoint*> points;
  for (const std::shared_ptr<MapPoint>& point : frame.MapPoints()) {
    if (point) points.insert(point.get());
  }
  return points;
}

/// A keypoint is free for a new match unless it holds a live point.
bool IsTaken(const Frame& frame, size_t i) {
  const std::shared_ptr<MapPoint>& point = frame.GetMapPoint(i);
  return point && !point->IsBad();
}

}  // namespace

OptionProblems ORBmatcherOptions::Problems() const {
  OptionChecker c;
  c.RequireIn(low_threshold, 0, 256, "ORBmatcher.lowThreshold");  // Bits of a 256-bit descriptor.
  c.RequireIn(high_threshold, 0, 256, "ORBmatcher.highThreshold");
  c.Require(high_threshold >= low_threshold, "ORBmatcher.highThreshold",
            "must be >= ORBmatcher.lowThreshold (" + std::to_string(low_threshold) + ")");
  c.RequireRatio(nn_ratio, "ORBmatcher.nnRatio");
  c.RequireRatio(pair_nn_ratio, "ORBmatcher.pairNnRatio");
  c.RequireIn(rotation_secondary_ratio, 0, 1, "ORBmatcher.rotationSecondaryRatio");
  c.Require(max_viewing_angle_deg > 0 && max_viewing_angle_deg <= 180, "ORBmatcher.maxViewingAngleDeg",
            "must be in (0, 180]");
  c.RequireRatio(min_distance_margin, "ORBmatcher.minDistanceMargin");
  c.RequireAtLeast(max_distance_margin, 1, "ORBmatcher.maxDistanceMargin");
  c.RequireRatio(frontal_view_cos, "ORBmatcher.frontalViewCos");
  c.RequirePositive(frontal_radius_px, "ORBmatcher.frontalRadiusPx");
  c.RequirePositive(oblique_radius_px, "ORBmatcher.obliqueRadiusPx");
  c.RequirePositive(fuse_chi2, "ORBmatcher.fuseChi2");
  c.RequirePositive(epipolar_chi2, "ORBmatcher.epipolarChi2");
  c.RequireAtLeast(epipole_min_distance_px, 0, "ORBmatcher.epipoleMinDistancePx");
  c.RequirePositive(triangulation_keypoints_per_cell, "ORBmatcher.triangulationKeypointsPerCell");
  return c.Problems();
}

void ORBmatcherOptions::Check() const { ThrowIfProblems(Problems()); }

ORBmatcher::ORBmatcher(const ORBmatcherOptions& options) : options_(options) { options_.Check(); }

std::optional<ProjectedPoint> ORBmatcher::ProjectIfVisible(const FeatureSet& features, const SE3& T_c_w,
                                                           const MapPoint& point) const {
  if (point.IsBad()) return std::nullopt;
  const MapPoint::Geometry geometry = point.GetGeometry();
  const Vec3 p_c = T_c_w * geometry.position;
  if (p_c.z() <= 0) return std::nullopt;
  ProjectedPoint projected;
  projected.px = features.Intrinsics().Project(p_c);
  if (!features.IsInImage(projected.px.x(), projected.px.y())) return std::nullopt;
  // The ray from the camera centre, in world coordinates: R_w_c * p_c.
  const Vec3 ray = T_c_w.linear().transpose() * p_c;
  projected.distance = ray.norm();
  if (projected.distance < options_.min_distance_margin * geometry.min_distance ||
      projected.distance > options_.max_distance_margin * geometry.max_distance) {
    return std::nullopt;
  }
  projected.view_cos = ray.dot(geometry.normal) / projected.distance;
  if (projected.view_cos < std::cos(options_.max_viewing_angle_deg * kDegToRad)) return std::nullopt;
  projected.predicted_level = point.PredictScale(projected.distance, features.Pyramid());
  return projected;
}

LocalMapSearchResult ORBmatcher::SearchByProjection(Frame& frame,
                                                    const std::vector<std::shared_ptr<MapPoint>>& points,
                                                    double radius_factor) const {
  LocalMapSearchResult result;
  const SE3 T_c_w = frame.T_c_w();
  const ScalePyramid& pyramid = frame.Pyramid();
  const std::unordered_set<const MapPoint*> associated = AssociatedPoints(frame);
  std::array<uint8_t, kDescriptorBytes> descriptor;
  for (size_t j = 0; j < points.size(); ++j) {
    const std::shared_ptr<MapPoint>& point = points[j];
    if (!point || point->IsBad() || associated.count(point.get())) continue;
    const std::optional<ProjectedPoint> projected = ProjectIfVisible(frame.Features(), T_c_w, *point);
    if (!projected) continue;
    result.visible.push_back(j);
    if (!point->GetDescriptor(&descriptor)) continue;

    const int level = projected->predicted_level;
    const double base = projected->view_cos > options_.frontal_view_cos ? options_.frontal_radius_px
                                                                         : options_.oblique_radius_px;
    const double radius = radius_factor * base * pyramid.scale_factors[static_cast<size_t>(level)];
    BestTwo best;
    for (size_t i : frame.GetFeaturesInArea(projected->px.x(), projected->px.y(), radius, level - 1, level)) {
      if (IsTaken(frame, i)) continue;
      best.Offer(DescriptorDistance(descriptor.data(), frame.Descriptor(i)), frame.UndistortedKeypoint(i).octave, i);
    }
    if (best.best > options_.high_threshold) continue;
    if (best.best_level == best.second_level && best.best > options_.nn_ratio * best.second) continue;
    frame.SetMapPoint(best.best_index, point);
    ++result.matched;
  }
  return result;
}

int ORBmatcher::SearchByProjection(Frame& current, const Frame& last, double radius_px) const {
  const SE3 T_c_w = current.T_c_w();
  const ScalePyramid& pyramid = current.Pyramid();
  const std::unordered_set<const MapPoint*> associated = AssociatedPoints(current);
  std::vector<size_t> matched_keypoints;
  std::vector<float> angle_differences;
  std::array<uint8_t, kDescriptorBytes> descriptor;
  for (size_t i = 0; i < last.NumFeatures(); ++i) {
    const std::shared_ptr<MapPoint>& point = last.GetMapPoint(i);
    if (!point || last.IsOutlier(i) || point->IsBad() || associated.count(point.get())) continue;
    const Vec3 p_c = T_c_w * point->Position();
    if (p_c.z() <= 0) continue;
    const Vec2 px = current.Intrinsics().Project(p_c);
    if (!current.IsInImage(px.x(), px.y())) continue;
    if (!point->GetDescriptor(&descriptor)) continue;

    const cv::KeyPoint& last_keypoint = last.UndistortedKeypoint(i);
    const int level = last_keypoint.octave;
    const double radius = radius_px * pyramid.scale_factors[static_cast<size_t>(level)];
    BestTwo best;
    for (size_t c : current.GetFeaturesInArea(px.x(), px.y(), radius, level - 1, level + 1)) {
      if (IsTaken(current, c)) continue;
      best.Offer(DescriptorDistance(descriptor.data(), current.Descriptor(c)), 0, c);
    }
    if (best.best > options_.high_threshold) continue;
    current.SetMapPoint(best.best_index, point);
    matched_keypoints.push_back(best.best_index);
    angle_differences.push_back(current.UndistortedKeypoint(best.best_index).angle - last_keypoint.angle);
  }
  int matched = static_cast<int>(matched_keypoints.size());
  for (int rejected : RejectedByOrientation(angle_differences)) {
    current.ClearMapPoint(matched_keypoints[static_cast<size_t>(rejected)]);
    --matched;
  }
  return matched;
}

int ORBmatcher::Fuse(Map& map, const std::shared_ptr<KeyFrame>& keyframe,
                     const std::vector<std::shared_ptr<MapPoint>>& points, double radius_factor) const {
  const SE3 T_c_w = keyframe->T_c_w();
  const FeatureSet& features = keyframe->Features();
  const ScalePyramid& pyramid = features.Pyramid();
  std::array<uint8_t, kDescriptorBytes> descriptor;
  int fused = 0;
  for (const std::shared_ptr<MapPoint>& point : points) {
    if (!point || point->IsBad() || point->IsObservedBy(keyframe->Id())) continue;
    const std::optional<ProjectedPoint> projected = ProjectIfVisible(features, T_c_w, *point);
    if (!projected || !point->GetDescriptor(&descriptor)) continue;
    const int level = projected->predicted_level;
    const double radius = radius_factor * pyramid.scale_factors[static_cast<size_t>(level)];
    BestTwo best;
    for (size_t i : features.GetFeaturesInArea(projected->px.x(), projected->px.y(), radius, level - 1, level)) {
      const cv::KeyPoint& kp = features.UndistortedKeypoint(i);
      const double ex = projected->px.x() - kp.pt.x, ey = projected->px.y() - kp.pt.y;
      if ((ex * ex + ey * ey) * pyramid.InvSigma2(kp.octave) > options_.fuse_chi2) continue;
      best.Offer(DescriptorDistance(descriptor.data(), features.Descriptor(i)), kp.octave, i);
    }
    if (best.best > options_.low_threshold) continue;
    const std::shared_ptr<MapPoint> existing = keyframe->GetMapPoint(best.best_index);
    if (existing && !existing->IsBad()) {
      // Keep the better-established point.
      if (existing->NumObservations() > point->NumObservations()) {
        map.ReplaceMapPoint(point, existing);
      } else {
        map.ReplaceMapPoint(existing, point);
      }
    } else {
      map.AddObservation(keyframe, best.best_index, point);
    }
    ++fused;
  }
  return fused;
}

int ORBmatcher::SearchByProjection(const KeyFrame& keyframe, const SE3& T_c_w,
                                   const std::vector<std::shared_ptr<MapPoint>>& points, double radius_factor,
                                   std::vector<std::shared_ptr<MapPoint>>* matches, bool tracking_thresholds) const {
  const FeatureSet& features = keyframe.Features();
  const int max_distance = tracking_thresholds ? options_.high_threshold : options_.low_threshold;
  const ScalePyramid& pyramid = features.Pyramid();
  std::unordered_set<MapPointId> taken;
  for (const std::shared_ptr<MapPoint>& point : *matches) {
    if (point) taken.insert(point->Id());
  }
  std::array<uint8_t, kDescriptorBytes> descriptor;
  int added = 0;
  for (const std::shared_ptr<MapPoint>& point : points) {
    if (!point || point->IsBad() || taken.count(point->Id()) > 0) continue;
    const std::optional<ProjectedPoint> projected = ProjectIfVisible(features, T_c_w, *point);
    if (!projected || !point->GetDescriptor(&descriptor)) continue;
    const int level = projected->predicted_level;
    const double radius = radius_factor * pyramid.scale_factors[static_cast<size_t>(level)];
    BestTwo best;
    for (size_t i : features.GetFeaturesInArea(projected->px.x(), projected->px.y(), radius, level - 1, level + 1)) {
      if ((*matches)[i]) continue;
      best.Offer(DescriptorDistance(descriptor.data(), features.Descriptor(i)), features.UndistortedKeypoint(i).octave,
                 i);
    }
    if (best.best > max_distance) continue;
    if (tracking_thresholds && best.best_level == best.second_level && best.best > options_.nn_ratio * best.second) continue;
    (*matches)[best.best_index] = point;
    taken.insert(point->Id());
    ++added;
  }
  return added;
}

std::vector<int> ORBmatcher::RejectedByOrientation(const std::vector<float>& angle_differences) const {
  if (!options_.check_orientation) return {};
  RotationHistogram histogram;
  for (size_t m = 0; m < angle_differences.size(); ++m) histogram.Add(angle_differences[m], static_cast<int>(m));
  return histogram.Rejected(options_.rotation_secondary_ratio);
}

}  // namespace fwslam
