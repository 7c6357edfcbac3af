// MonocularInitializer: see monocular_initializer.h.

#include "fwslam/slam/monocular_initializer.h"

#include <algorithm>

#include "fwslam/core/error.h"
#include "fwslam/slam/frame_tracker.h"
#include "map_optimization.h"

namespace fwslam {
namespace {

/// R_H threshold that always selects the fundamental model.
constexpr double kNeverHomography = 0.999999;

}  // namespace

MonocularInitializer::MonocularInitializer(const Options& options, std::shared_ptr<Atlas> atlas,
                                           TrajectoryRecorder& recorder)
    : options_(options), atlas_(std::move(atlas)), recorder_(recorder), matcher_(options.matcher) {
  if (!atlas_) throw Error("MonocularInitializer: null Atlas");
}

void MonocularInitializer::RestartFrom(const Frame& candidate, size_t record_index) {
  initial_frame_.reset();
  previous_positions_.clear();
  attempt_frames_ = 0;
  match_failures_ = 0;
  pending_frames_.clear();
  if (static_cast<int>(candidate.NumFeatures()) <= options_.tracking.init_min_features) return;
  initial_frame_ = candidate;
  initial_record_index_ = record_index;
  for (const cv::KeyPoint& kp : candidate.Features().UndistortedKeypoints()) {
    previous_positions_.emplace_back(kp.pt.x, kp.pt.y);
  }
}

std::optional<InitialMap> MonocularInitializer::Initialize(Frame& frame, size_t record_index) {
  const TrackingOptions& options = options_.tracking;
  if (!initial_frame_) {
    RestartFrom(frame, record_index);
    return std::nullopt;
  }
  if (static_cast<int>(frame.NumFeatures()) <= options.init_min_features ||
      ++attempt_frames_ > options.init_max_frames) {
    RestartFrom(frame, record_index);
    return std::nullopt;
  }

  std::vector<Vec2> positions = previous_positions_;
  const std::vector<int> matches =
      matcher_.SearchForInitialization(*initial_frame_, frame, &positions, options.init_window_px);
  const int num_matches =
      static_cast<int>(std::count_if(matches.begin(), matches.end(), [](int m) { return m >= 0; }));
  if (num_matches < options.init_min_matches) {
    // A blurred frame between good ones is skipped; an initial frame that keeps
    // failing is replaced.
    if (++match_failures_ <= options.init_max_match_failures) {
      pending_frames_.push_back({frame, record_index});
      return std::nullopt;
    }
    RestartFrom(frame, record_index);
    return std::nullopt;
  }
  previous_positions_ = positions;
  match_failures_ = 0;

  TwoViewReconstructionOptions reconstruction_options;
  reconstruction_options.seed = static_cast<uint64_t>(options_.seed) + 1;
  TwoViewReconstruction::Result result;
  auto reconstruct = [&](const TwoViewReconstructionOptions& two_view) {
    return TwoViewReconstruction(frame.Intrinsics(), two_view)
        .Reconstruct(initial_frame_->Features().UndistortedKeypoints(),
                     frame.Features().UndistortedKeypoints(), matches, &result);
  };
  TwoViewReconstruction::Summary summary = reconstruct(reconstruction_options);
  if (!summary.success && summary.model == TwoViewReconstruction::Model::kHomography &&
      options.init_fundamental_fallback) {
    // A plane's homography has two valid decompositions; the points off the
    // plane (buildings, trees) decide between them through the epipolar model.
    TwoViewReconstructionOptions epipolar = reconstruction_options;
    epipolar.homography_ratio = kNeverHomography;
    summary = reconstruct(epipolar);
  }
  if (!summary.success) {
    pending_frames_.push_back({frame, record_index});
    return std::nullopt;
  }
  for (size_t i = 0; i < matches.size(); ++i) {
    if (matches[i] < 0) result.triangulated[i] = false;
  }
  std::optional<InitialMap> initial = CreateInitialMap(frame, result, matches);
  if (!initial) RestartFrom(frame, record_index);
  return initial;
}

std::optional<InitialMap> MonocularInitializer::CreateInitialMap(Frame& frame,
                                                                 const TwoViewReconstruction::Result& result,
                                                                 const std::vector<int>& matches) {
  const TrackingOptions& options = options_.tracking;
  std::shared_ptr<Map> map = atlas_->ActiveMap();
  if (map->NumKeyFrames() > 0) map = atlas_->CreateNewMap();

  Frame& first = *initial_frame_;
  first.SetPose(SE3::Identity());
  frame.SetPose(result.T_2_1());
  const std::shared_ptr<KeyFrame> kf_first = map->CreateKeyFrame(first);
  const std::shared_ptr<KeyFrame> kf_second = map->CreateKeyFrame(frame);
  for (size_t i1 = 0; i1 < matches.size(); ++i1) {
    if (!result.triangulated[i1]) continue;
    const size_t i2 = static_cast<size_t>(matches[i1]);
    const std::shared_ptr<MapPoint> point = map->CreateMapPoint(result.points[i1], kf_first);
    map->AddObservation(kf_first, i1, point);
    map->AddObservation(kf_second, i2, point);
    point->ComputeDistinctiveDescriptor();
    point->UpdateNormalAndDepth();
  }
  kf_first->UpdateConnections(options_.covisibility_min_weight);
  kf_second->UpdateConnections(options_.covisibility_min_weight);

  BundleAdjustmentOptions ba;
  ba.max_iterations = options.init_ba_iterations;
  ba.num_threads = options_.ba_threads;
  BundleAdjustMap(*map, {kf_first, kf_second}, ba);

  // Scale: median depth of the first keyframe's points = 1.
  std::vector<double> depths;
  const SE3 T_first_w = kf_first->T_c_w();
  for (const std::shared_ptr<MapPoint>& point : kf_first->GetMapPoints()) {
    depths.push_back((T_first_w * point->Position()).z());
  }
  const double median_depth = Median(depths);
  if (!(median_depth > 0) || kf_second->TrackedMapPoints(1) < options.init_min_map_points) {
    map->Clear();
    return std::nullopt;
  }
  const double scale = 1.0 / median_depth;
  {
    std::lock_guard<std::mutex> lock(map->UpdateMutex());
    SE3 T_second_w = kf_second->T_c_w();
    T_second_w.translation() *= scale;
    kf_second->SetPose(T_second_w);
    for (const std::shared_ptr<MapPoint>& point : map->GetAllMapPoints()) {
      point->SetPosition(point->Position() * scale);
    }
  }
  for (const std::shared_ptr<MapPoint>& point : map->GetAllMapPoints()) point->UpdateNormalAndDepth();

  frame.SetPose(kf_second->T_c_w());
  for (size_t i = 0; i < frame.NumFeatures(); ++i) frame.ClearMapPoint(i);
  const std::vector<std::shared_ptr<MapPoint>> associations = kf_second->GetMapPointMatches();
  for (size_t i = 0; i < associations.size(); ++i) {
    if (associations[i]) frame.SetMapPoint(i, associations[i]);
  }

  // The first frame's own record is rewritten so the trajectory starts there.
  if (initial_record_index_ < recorder_.Size()) {
    recorder_.MarkTracked(initial_record_index_, map->Id(), *kf_first, kf_first->T_c_w());
  }
  RegisterPendingFrames(*map, kf_first, kf_second);
  initial_frame_.reset();
  previous_positions_.clear();
  return InitialMap{map, kf_first, kf_second};
}

void MonocularInitializer::RegisterPendingFrames(const Map& map, const std::shared_ptr<KeyFrame>& first,
                                                 const std::shared_ptr<KeyFrame>& second) {
  const std::vector<std::shared_ptr<MapPoint>> points = map.GetAllMapPoints();
  const SE3 T_first_w = first->T_c_w();
  const SE3 T_second_w = second->T_c_w();
  const double span = second->Timestamp() - first->Timestamp();
  for (auto& [frame, record_index] : pending_frames_) {
    // Start from the pose interpolated in time between the two keyframes.
    const double a = span > 0 ? (frame.Timestamp() - first->Timestamp()) / span : 0.0;
    const Quat q = Quat(T_first_w.rotation()).slerp(a, Quat(T_second_w.rotation()));
    frame.SetPose(MakeSE3(q, (1 - a) * T_first_w.translation() + a * T_second_w.translation()));
    for (size_t i = 0; i < frame.NumFeatures(); ++i) frame.ClearMapPoint(i);
    matcher_.SearchByProjection(frame, points, options_.tracking.recovered_radius_factor);
    // Not the current frame: no stabilizer rotation prior.
    if (FrameTracker::OptimizePose(frame, options_.tracking.min_pose_inliers, RotationPrior{}) <
        options_.tracking.local_map_min_inliers)
      continue;
    recorder_.MarkTracked(record_index, map.Id(), *first, frame.T_c_w());
  }
  pending_frames_.clear();
}

}  // namespace fwslam
