// Relocalizer: see relocalizer.h.

#include "fwslam/slam/relocalizer.h"

#include <set>

#include "fwslam/core/error.h"
#include "fwslam/geometry/pnp.h"
#include "fwslam/place_recognition/relocalization_query.h"
#include "fwslam/slam/frame_tracker.h"

namespace fwslam {
namespace {

/// The candidate's points and those of its best covisibles, unique, not bad.
std::vector<std::shared_ptr<MapPoint>> CandidateLocalPoints(const KeyFrame& candidate, size_t neighbours) {
  std::vector<std::shared_ptr<KeyFrame>> keyframes = candidate.GetBestCovisibles(neighbours);
  std::vector<std::shared_ptr<MapPoint>> points;
  std::set<MapPointId> seen;
  auto add = [&](const KeyFrame& keyframe) {
    for (const std::shared_ptr<MapPoint>& point : keyframe.GetMapPoints()) {
      if (!point->IsBad() && seen.insert(point->Id()).second) points.push_back(point);
    }
  };
  add(candidate);
  for (const std::shared_ptr<KeyFrame>& keyframe : keyframes) {
    if (keyframe && !keyframe->IsBad()) add(*keyframe);
  }
  return points;
}

}  // namespace

Relocalizer::Relocalizer(const TrackingOptions& options, const ORBmatcherOptions& matcher,
                         std::shared_ptr<KeyFrameDatabase> database)
    : options_(options), database_(std::move(database)), matcher_(matcher) {
  if (!database_) throw Error("Relocalizer: null KeyFrameDatabase");
}

std::shared_ptr<KeyFrame> Relocalizer::Relocalize(Frame& frame, const Map& map, const RotationPrior& prior,
                                                  FrameBowCache& bow) {
  // Other maps of the Atlas are for map merging, not for this map's trajectory.
  return RelocalizeIn(frame, [&map](KeyFrameId id) { return map.HasKeyFrame(id); }, prior, bow);
}

std::shared_ptr<KeyFrame> Relocalizer::Relocalize(Frame& frame, const std::vector<std::shared_ptr<Map>>& maps,
                                                  const RotationPrior& prior, FrameBowCache& bow) {
  const auto in_any = [&maps](KeyFrameId id) {
    for (const std::shared_ptr<Map>& map : maps) {
      if (map->HasKeyFrame(id)) return true;
    }
    return false;
  };
  return RelocalizeIn(frame, in_any, prior, bow);
}

std::shared_ptr<KeyFrame> Relocalizer::RelocalizeIn(Frame& frame, const std::function<bool(KeyFrameId)>& in_scope,
                                                    const RotationPrior& prior, FrameBowCache& bow) {
  const TrackingOptions& options = options_;
  FrameTracker::ClearAssociations(frame);
  // A featureless (e.g. black) frame is no attempt: nothing to time either.
  if (frame.NumFeatures() == 0) return nullptr;
  Timer total;
  Timer timer;
  RelocalizationQueryOptions query;
  query.min_matches = options.reloc_min_bow_matches;
  query.matcher.nn_ratio = options.reloc_nn_ratio;
  const std::vector<RelocalizationCandidate> candidates =
      QueryRelocalization(*database_, frame, bow.Of(frame), query);
  StageTimes times;
  times.Add("query", timer.ElapsedMs());

  const std::optional<SE3> prior_pose = frame.HasPose() ? std::optional<SE3>(frame.T_c_w()) : std::nullopt;
  double pnp_ms = 0.0;
  double optimize_ms = 0.0;
  std::shared_ptr<KeyFrame> relocalized;
  int tried = 0;
  for (const RelocalizationCandidate& candidate : candidates) {
    if (tried >= options.reloc_max_candidates) break;
    const std::shared_ptr<KeyFrame>& keyframe = candidate.place.keyframe;
    if (!keyframe || keyframe->IsBad() || !in_scope(keyframe->Id())) continue;
    ++tried;
    if (RelocalizeAgainst(frame, *keyframe, candidate.matches, prior, &pnp_ms, &optimize_ms) >=
        options.reloc_min_inliers) {
      relocalized = keyframe;
      break;
    }
  }
  if (!relocalized) {
    // Leave the frame as it came: the caller falls back to the coasting pose.
    FrameTracker::ClearAssociations(frame);
    if (prior_pose) frame.SetPose(*prior_pose);
  }
  times.Add("pnp", pnp_ms);
  times.Add("optimize", optimize_ms);
  times.Add("total", total.ElapsedMs());
  attempt_stats_.Add(times);
  if (relocalized) success_stats_.Add(times);
  return relocalized;
}

int Relocalizer::RelocalizeAgainst(Frame& frame, const KeyFrame& candidate, const std::vector<BowMatch>& matches,
                                   const RotationPrior& prior, double* pnp_ms, double* optimize_ms) {
  const TrackingOptions& options = options_;
  std::vector<cv::Point3d> object_points;
  std::vector<cv::Point2d> image_points;
  std::vector<const BowMatch*> used;
  for (const BowMatch& match : matches) {
    if (!match.point || match.point->IsBad()) continue;
    const Vec3 p_w = match.point->Position();
    const cv::KeyPoint& kp = frame.UndistortedKeypoint(match.frame_index);
    object_points.emplace_back(p_w.x(), p_w.y(), p_w.z());
    image_points.emplace_back(kp.pt.x, kp.pt.y);
    used.push_back(&match);
  }
  if (static_cast<int>(used.size()) < options.reloc_pnp_min_inliers) return 0;

  Timer timer;
  PnPRansacOptions pnp;
  pnp.iterations = options.reloc_pnp_iterations;
  pnp.reprojection_px = static_cast<float>(options.reloc_pnp_reprojection_px);
  pnp.confidence = options.reloc_pnp_confidence;
  const PnPRansacResult result = SolvePnPRansac(object_points, image_points, frame.Intrinsics(), pnp);
  *pnp_ms += timer.ElapsedMs();
  if (!result.found || static_cast<int>(result.inliers.size()) < options.reloc_pnp_min_inliers) return 0;

  timer.Restart();
  frame.SetPose(result.T_c_w);
  FrameTracker::ClearAssociations(frame);
  for (const int i : result.inliers) {
    const BowMatch& match = *used[static_cast<size_t>(i)];
    frame.SetMapPoint(match.frame_index, match.point);
  }
  int good = FrameTracker::OptimizePose(frame, options.min_pose_inliers, prior);
  if (good >= options.reloc_min_optimized_inliers && good < options.reloc_min_inliers) {
    // Few inliers: look for more of the candidate's neighbourhood around the pose.
    const std::vector<std::shared_ptr<MapPoint>> points =
        CandidateLocalPoints(candidate, options.local_neighbours_per_keyframe);
    matcher_.SearchByProjection(frame, points, options.reloc_search_radius_factor);
    good = FrameTracker::OptimizePose(frame, options.min_pose_inliers, prior);
    if (good > options.reloc_refine_min_inliers && good < options.reloc_min_inliers) {
      matcher_.SearchByProjection(frame, points, options.reloc_refine_radius_factor);
      good = FrameTracker::OptimizePose(frame, options.min_pose_inliers, prior);
    }
  }
  *optimize_ms += timer.ElapsedMs();
  return good;
}

}  // namespace fwslam
