// LoopClosing's verification of a place candidate (loop_closing.h, step 2).
//
// Pose first, then scale: at a loop most keypoints of the new keyframe have no
// map point yet (the place looks new to the current map), so point-to-point
// matches with the old place are few (7-22 on the rendered circles, where a
// Sim(3) RANSAC needs 20) while keypoint-to-point matches are several times
// more.
//  1. BoW matches of every keypoint of the keyframe to the points of the
//     candidate and its best covisibles (the loop side);
//  2. cv::solvePnPRansac (EPnP) places the keyframe in the loop side's world;
//     motion-only BA, a projection search of the candidate's neighbourhood
//     and BA again give the verified matches;
//  3. the scale (the drift between the two ends) from the depths of the
//     points both maps have.
// The consistency in time (loop_closing.cc) may be made up by covisibles of
// the keyframe that see the loop side where the loop puts them
// (CountCovisibleSupport); IsPlausibleDrift rejects loops that move the
// keyframe by more than drift can explain.

#include <algorithm>
#include <cmath>
#include <optional>
#include <unordered_set>

#include "fwslam/geometry/pnp.h"
#include "fwslam/place_recognition/bow_matcher.h"
#include "fwslam/slam/loop_closing.h"
#include "map_optimization.h"

namespace fwslam {
namespace {

/// The keyframe's points and those of its covisibles, unique and not bad.
std::vector<std::shared_ptr<MapPoint>> NeighbourhoodPoints(const std::shared_ptr<KeyFrame>& keyframe) {
  std::vector<std::shared_ptr<KeyFrame>> keyframes = keyframe->GetCovisibles();
  keyframes.insert(keyframes.begin(), keyframe);
  std::vector<std::shared_ptr<MapPoint>> points;
  std::unordered_set<MapPointId> seen;
  for (const std::shared_ptr<KeyFrame>& member : keyframes) {
    for (const std::shared_ptr<MapPoint>& point : member->GetMapPoints()) {
      if (!point->IsBad() && seen.insert(point->Id()).second) points.push_back(point);
    }
  }
  return points;
}

int CountMatches(const std::vector<std::shared_ptr<MapPoint>>& matches) {
  return static_cast<int>(std::count_if(matches.begin(), matches.end(), [](const auto& p) { return p != nullptr; }));
}

/// Per keypoint of `keyframe`, a loop-side point by BoW (null: none): the
/// candidate's and its best covisibles' points, each point used once.
std::vector<std::shared_ptr<MapPoint>> MatchToLoopSide(const KeyFrame& keyframe, const BowFeatures& bow,
                                                       const std::vector<std::shared_ptr<KeyFrame>>& loop_side,
                                                       const KeyFrameDatabase& database, double nn_ratio) {
  BowMatcherOptions options;
  options.nn_ratio = nn_ratio;
  const BowMatcher matcher(options);
  std::vector<std::shared_ptr<MapPoint>> matches(keyframe.NumFeatures());
  std::unordered_set<MapPointId> used;
  for (const std::shared_ptr<KeyFrame>& other : loop_side) {
    const std::shared_ptr<const BowFeatures> other_bow = database.GetBow(other->Id());
    if (!other_bow || other->IsBad()) continue;
    for (const BowMatch& match : matcher.SearchByBoW(*other, other_bow->features, keyframe.Features(), bow.features)) {
      if (matches[match.frame_index] || !match.point || match.point->IsBad()) continue;
      if (!used.insert(match.point->Id()).second) continue;
      matches[match.frame_index] = match.point;
    }
  }
  return matches;
}

/// EPnP in RANSAC on the matches; keeps only the inliers. False if too few.
bool EstimatePosePnP(const KeyFrame& keyframe, const LoopClosingOptions& options,
                     std::vector<std::shared_ptr<MapPoint>>* matches, SE3* T_c_w) {
  std::vector<cv::Point3d> object_points;
  std::vector<cv::Point2d> image_points;
  std::vector<size_t> indices;
  for (size_t i = 0; i < matches->size(); ++i) {
    if (!(*matches)[i]) continue;
    const Vec3 p_w = (*matches)[i]->Position();
    const cv::KeyPoint& kp = keyframe.UndistortedKeypoint(i);
    object_points.emplace_back(p_w.x(), p_w.y(), p_w.z());
    image_points.emplace_back(kp.pt.x, kp.pt.y);
    indices.push_back(i);
  }
  // Level-0 bound: the whitened chi-square bound at sigma = 1 px.
  PnPRansacOptions pnp;
  pnp.iterations = options.ransac_iterations;
  pnp.reprojection_px = static_cast<float>(std::sqrt(options.chi2_threshold));
  const PnPRansacResult result = SolvePnPRansac(object_points, image_points, keyframe.Intrinsics(), pnp);
  if (!result.found || static_cast<int>(result.inliers.size()) < options.min_pnp_inliers) return false;
  *T_c_w = result.T_c_w;
  std::vector<std::shared_ptr<MapPoint>> kept(matches->size());
  for (const int k : result.inliers) kept[indices[static_cast<size_t>(k)]] = (*matches)[indices[static_cast<size_t>(k)]];
  *matches = std::move(kept);
  return true;
}

}  // namespace

bool LoopClosing::Verify(const std::shared_ptr<KeyFrame>& keyframe, const std::shared_ptr<KeyFrame>& candidate,
                         Verified* out) {
  const std::shared_ptr<const BowFeatures> bow = database_->GetBow(keyframe->Id());
  if (!bow || candidate->IsBad()) return false;

  // 1-2. The keyframe placed in the loop side's world by its keypoints.
  std::vector<std::shared_ptr<KeyFrame>> loop_side = candidate->GetBestCovisibles(options_.verify_covisibles);
  loop_side.insert(loop_side.begin(), candidate);
  std::vector<std::shared_ptr<MapPoint>> matches =
      MatchToLoopSide(*keyframe, *bow, loop_side, *database_, options_.bow_nn_ratio);
  if (CountMatches(matches) < options_.min_bow_matches) return false;
  SE3 T_loop = SE3::Identity();
  if (!EstimatePosePnP(*keyframe, options_, &matches, &T_loop)) return false;
  PoseOptimizationOptions pose_options;
  pose_options.min_inliers = options_.min_pnp_inliers;
  if (OptimizeKeyFramePose(*keyframe, &T_loop, &matches, pose_options) < options_.min_pnp_inliers) return false;
  std::vector<std::shared_ptr<MapPoint>> loop_points = NeighbourhoodPoints(candidate);
  matcher_.SearchByProjection(*keyframe, T_loop, loop_points, options_.search_radius_factor, &matches);
  const int inliers = OptimizeKeyFramePose(*keyframe, &T_loop, &matches, pose_options);
  if (inliers < options_.min_total_matches) return false;

  // 3. The scale: a point's depth in this camera in the current map over its
  // depth as the loop side has it. The median ignores the young points of the
  // current side that were triangulated wrong.
  const SE3 T_c_w = keyframe->T_c_w();
  std::vector<double> ratios;
  for (size_t i = 0; i < matches.size(); ++i) {
    const std::shared_ptr<MapPoint>& loop_point = matches[i];
    const std::shared_ptr<MapPoint> own = keyframe->GetMapPoint(i);
    if (!loop_point || !own || own->IsBad() || own == loop_point) continue;
    const double depth_own = (T_c_w * own->Position()).z();
    const double depth_loop = (T_loop * loop_point->Position()).z();
    if (depth_own > 0 && depth_loop > 0) ratios.push_back(depth_own / depth_loop);
  }
  if (static_cast<int>(ratios.size()) < options_.min_scale_pairs) return false;
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2), ratios.end());
  const double scale = ratios[ratios.size() / 2];

  // x_current = s (R x_loop_world + t): the pose in the loop side's world,
  // scaled to the current map's units (Sim3::ToSE3 gives T_loop back).
  out->loop = candidate;
  out->S_c_w = Sim3(T_loop.rotation(), scale * T_loop.translation(), scale);
  out->scale = scale;
  out->matches = std::move(matches);
  out->loop_points = std::move(loop_points);
  out->num_matches = inliers;
  return true;
}

bool LoopClosing::IsPlausibleDrift(const Map& map, const KeyFrame& keyframe, const Verified& loop) const {
  // The path: keyframe centres in creation order from the loop keyframe on.
  double path = 0.0;
  std::optional<Vec3> previous;
  for (const std::shared_ptr<KeyFrame>& other : map.GetAllKeyFrames()) {
    if (other->IsBad() || other->Id() < loop.loop->Id() || other->Id() > keyframe.Id()) continue;
    const Vec3 centre = other->T_w_c().translation();
    if (previous) path += (centre - *previous).norm();
    previous = centre;
  }
  const Vec3 before = keyframe.T_w_c().translation();
  const Vec3 after = loop.S_c_w.ToSE3().inverse().translation();
  const double jump = (after - before).norm();
  return jump <= options_.max_drift_ratio * path;
}

int LoopClosing::CountCovisibleSupport(const KeyFrame& keyframe, const Verified& loop) const {
  int support = 0;
  const SE3 T_w_c = keyframe.T_w_c();
  for (const std::shared_ptr<KeyFrame>& covisible : keyframe.GetBestCovisibles(options_.covisible_checks)) {
    if (covisible->IsBad()) continue;
    // The covisible keeps its pose relative to the keyframe (in the current
    // map's scale); the loop's Sim(3) places both in the loop side's world.
    const Sim3 S_j_w = Sim3(covisible->T_c_w() * T_w_c) * loop.S_c_w;
    std::vector<std::shared_ptr<MapPoint>> matches(covisible->NumFeatures());
    const int found =
        matcher_.SearchByProjection(*covisible, S_j_w.ToSE3(), loop.loop_points, options_.search_radius_factor, &matches);
    if (found >= options_.covisible_min_matches) ++support;
  }
  return support;
}

}  // namespace fwslam
