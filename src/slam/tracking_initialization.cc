// Monocular initialization: two frames with enough matches -> TwoViewReconstruction
// (homography / fundamental model selection) -> initial map -> full BA ->
// scale set so that the median depth in the first keyframe is 1.

#include <algorithm>

#include "fwslam/core/error.h"
#include "fwslam/slam/tracking.h"
#include "map_optimization.h"

namespace fwslam {
namespace {

/// R_H threshold that always selects the fundamental model.
constexpr double kNeverHomography = 0.999999;

}  // namespace

void Tracking::MonocularInitialization(Frame& frame) {
  const TrackingOptions& options = settings_.tracking;
  auto restart_from = [&](const Frame& candidate) {
    initial_frame_.reset();
    init_previous_positions_.clear();
    init_attempt_frames_ = 0;
    init_match_failures_ = 0;
    pending_init_frames_.clear();
    if (static_cast<int>(candidate.NumFeatures()) <= options.init_min_features) return;
    initial_frame_ = candidate;
    initial_R_virtual_real_ = current_R_virtual_real_;
    initial_record_index_ = records_.size();
    for (const cv::KeyPoint& kp : candidate.Features().UndistortedKeypoints()) {
      init_previous_positions_.emplace_back(kp.pt.x, kp.pt.y);
    }
  };
  if (!initial_frame_) {
    restart_from(frame);
    return;
  }
  if (static_cast<int>(frame.NumFeatures()) <= options.init_min_features ||
      ++init_attempt_frames_ > options.init_max_frames) {
    restart_from(frame);
    return;
  }

  std::vector<Vec2> positions = init_previous_positions_;
  const std::vector<int> matches =
      matcher_.SearchForInitialization(*initial_frame_, frame, &positions, options.init_window_px);
  const int num_matches =
      static_cast<int>(std::count_if(matches.begin(), matches.end(), [](int m) { return m >= 0; }));
  if (num_matches < options.init_min_matches) {
    // A blurred frame between good ones is skipped; an initial frame that keeps
    // failing is replaced.
    if (++init_match_failures_ <= options.init_max_match_failures) {
      pending_init_frames_.push_back({frame, records_.size()});
      return;
    }
    restart_from(frame);
    return;
  }
  init_previous_positions_ = positions;
  init_match_failures_ = 0;

  TwoViewReconstructionOptions reconstruction_options;
  reconstruction_options.seed = static_cast<uint64_t>(settings_.system.seed) + 1;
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
    pending_init_frames_.push_back({frame, records_.size()});
    return;
  }
  for (size_t i = 0; i < matches.size(); ++i) {
    if (matches[i] < 0) result.triangulated[i] = false;
  }
  if (!CreateInitialMap(frame, result, matches)) restart_from(frame);
}

bool Tracking::CreateInitialMap(Frame& frame, const TwoViewReconstruction::Result& result,
                                const std::vector<int>& matches) {
  const TrackingOptions& options = settings_.tracking;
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
  kf_first->UpdateConnections(settings_.mapping.covisibility_min_weight);
  kf_second->UpdateConnections(settings_.mapping.covisibility_min_weight);

  BundleAdjustmentOptions ba;
  ba.max_iterations = options.init_ba_iterations;
  ba.num_threads = settings_.system.deterministic ? 1 : settings_.mapping.ceres_threads;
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
    return false;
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

  keyframe_corrections_[kf_first->Id()] = initial_R_virtual_real_;
  keyframe_corrections_[kf_second->Id()] = current_R_virtual_real_;
  // The first frame's own record is rewritten so the trajectory starts there.
  if (initial_record_index_ < records_.size()) {
    FrameRecord& record = records_[initial_record_index_];
    record.tracked = true;
    record.map = map->Id();
    record.reference = kf_first;
    record.offset = KeyFrameOffset::Measure(kf_first->T_c_w(), *kf_first);
  }

  RegisterPendingInitFrames(*map, kf_first, kf_second);
  local_mapping_.InsertKeyFrame({map, kf_first});
  local_mapping_.InsertKeyFrame({map, kf_second});
  last_keyframe_ = kf_second;
  last_keyframe_time_ = frame.Timestamp();
  reference_keyframe_ = kf_second;
  local_keyframes_ = {kf_first, kf_second};
  local_points_ = map->GetAllMapPoints();
  initial_frame_.reset();
  init_previous_positions_.clear();
  velocity_.reset();
  state_ = TrackingState::kOk;
  ++num_initializations_;
  return true;
}

void Tracking::RegisterPendingInitFrames(const Map& map, const std::shared_ptr<KeyFrame>& first,
                                         const std::shared_ptr<KeyFrame>& second) {
  const std::vector<std::shared_ptr<MapPoint>> points = map.GetAllMapPoints();
  const SE3 T_first_w = first->T_c_w();
  const SE3 T_second_w = second->T_c_w();
  const double span = second->Timestamp() - first->Timestamp();
  for (auto& [frame, record_index] : pending_init_frames_) {
    // Start from the pose interpolated in time between the two keyframes.
    const double a = span > 0 ? (frame.Timestamp() - first->Timestamp()) / span : 0.0;
    const Quat q = Quat(T_first_w.rotation()).slerp(a, Quat(T_second_w.rotation()));
    frame.SetPose(MakeSE3(q, (1 - a) * T_first_w.translation() + a * T_second_w.translation()));
    for (size_t i = 0; i < frame.NumFeatures(); ++i) frame.ClearMapPoint(i);
    matcher_.SearchByProjection(frame, points, settings_.tracking.recovered_radius_factor);
    if (OptimizePose(frame) < settings_.tracking.local_map_min_inliers) continue;
    FrameRecord& record = records_.at(record_index);
    record.tracked = true;
    record.map = map.Id();
    record.reference = first;
    record.offset = KeyFrameOffset::Measure(frame.T_c_w(), *first);
  }
  pending_init_frames_.clear();
}

}  // namespace fwslam
