#include "fwslam/slam/local_mapping.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "fwslam/core/thread_name.h"
#include "fwslam/core/thread_priority.h"
#include "fwslam/geometry/two_view_geometry.h"
#include "map_optimization.h"

namespace fwslam {

LocalMapping::LocalMapping(const LocalMappingOptions& options, const ORBmatcherOptions& matcher, bool threaded,
                           KeyFrameSink next, std::shared_ptr<KeyFrameDatabase> database)
    : options_(options),
      threaded_(threaded),
      next_(std::move(next)),
      matcher_(matcher),
      database_(std::move(database)),
      queue_(options.queue_capacity) {
  options_.Check();
  if (threaded_) {
    thread_ = std::thread([this] {
      NameCurrentThread("fw_mapping");
      LowerCurrentThreadPriority(options_.thread_nice);
      Run();
    });
  }
}

LocalMapping::~LocalMapping() { Shutdown(); }

void LocalMapping::InsertKeyFrame(MappedKeyFrame keyframe) {
  busy_.fetch_add(1);
  if (threaded_) {
    abort_ba_.store(true);
    {
      std::lock_guard<std::mutex> lock(pending_mutex_);
      pending_.push_back(keyframe);
    }
    if (!queue_.Push(keyframe)) {
      busy_.fetch_sub(1);
      ForgetPending(keyframe.keyframe);
    }
    return;
  }
  ProcessOne(keyframe);
  busy_.fetch_sub(1);
}

void LocalMapping::Shutdown() {
  queue_.Stop();
  if (thread_.joinable()) thread_.join();
}

void LocalMapping::Run() {
  while (std::optional<MappedKeyFrame> keyframe = queue_.Pop()) {
    ProcessOne(*keyframe);
    busy_.fetch_sub(1);
  }
}

PauseGuard LocalMapping::Pause() {
  abort_ba_.store(true);
  paused_.store(true);
  return PauseGuard(std::unique_lock<std::mutex>(pause_mutex_), &paused_);
}

void LocalMapping::ForgetPending(const std::shared_ptr<KeyFrame>& keyframe) {
  std::lock_guard<std::mutex> lock(pending_mutex_);
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&](const MappedKeyFrame& p) { return p.keyframe == keyframe; }),
                 pending_.end());
}

std::vector<MappedKeyFrame> LocalMapping::PendingKeyFrames() const {
  std::lock_guard<std::mutex> lock(pending_mutex_);
  return pending_;
}

StageStatistics LocalMapping::Statistics() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return stats_;
}

void LocalMapping::ProcessOne(const MappedKeyFrame& input) {
  const std::shared_ptr<KeyFrame>& keyframe = input.keyframe;
  StageTimes times;
  std::unique_lock<std::mutex> not_paused(pause_mutex_);
  // Resolved once unpaused: a map merge moves queued keyframes into the merged map.
  const std::shared_ptr<Map> surviving = SurvivingMap(input.map);
  Map& map = *surviving;
  // Started: from here on a correction finds it mapped, not pending.
  if (threaded_) ForgetPending(keyframe);
  Timer total;
  Timer timer;
  abort_ba_.store(false);
  auto lap = [&](const char* stage) {
    times.Add(stage, timer.ElapsedMs());
    timer.Restart();
  };
  if (!keyframe->IsBad()) {
    ProcessNewKeyFrame(map, keyframe);
    // A keyframe of a map Tracking clears meanwhile may still get in: queries skip bad ones.
    if (database_) database_->Add(keyframe);
    lap("process");
    MapPointCulling(map);
    lap("cull_points");
    CreateNewMapPoints(map, keyframe);
    lap("triangulate");
    const bool waiting = threaded_ && queue_.Size() > 0;
    if (!waiting) {
      SearchInNeighbors(map, keyframe);
      lap("fuse");
    }
    if (!waiting && !(threaded_ && queue_.Size() > 0)) {
      if (map.NumKeyFrames() > 2) LocalBundleAdjustment(map, keyframe);
      lap("local_ba");
      KeyFrameCulling(map, keyframe);
      lap("cull_keyframes");
    }
  }
  processed_.fetch_add(1);
  times.Add("total", total.ElapsedMs());
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    stats_.Add(times);
  }
  not_paused.unlock();
  if (next_) next_(input);
}

void LocalMapping::ProcessNewKeyFrame(Map& /*map*/, const std::shared_ptr<KeyFrame>& keyframe) {
  for (const std::shared_ptr<MapPoint>& point : keyframe->GetMapPoints()) {
    point->UpdateNormalAndDepth();
    point->ComputeDistinctiveDescriptor();
  }
  keyframe->UpdateConnections(options_.covisibility_min_weight);
}

void LocalMapping::MapPointCulling(Map& map) {
  const size_t current = processed_.load();
  std::deque<RecentPoint> kept;
  for (RecentPoint& recent : recent_points_) {
    const std::shared_ptr<MapPoint> point = recent.point.lock();
    if (!point || point->IsBad()) continue;
    const size_t age = current - recent.created_at;
    if (point->FoundRatio() < options_.culling_found_ratio) {
      map.EraseMapPoint(point->Id());
    } else if (age >= options_.culling_check_age &&
               static_cast<int>(point->NumObservations()) < options_.culling_min_observations) {
      map.EraseMapPoint(point->Id());
    } else if (age < options_.culling_watch_age) {
      kept.push_back(recent);
    }
  }
  recent_points_.swap(kept);
}

void LocalMapping::CreateNewMapPoints(Map& map, const std::shared_ptr<KeyFrame>& keyframe) {
  const PinholeIntrinsics& K = keyframe->Intrinsics();
  const SE3 T1 = keyframe->T_c_w();
  const Vec3 O1 = keyframe->CameraCenter();
  const Eigen::Matrix<double, 3, 4> P1 = ProjectionMatrix(K, T1);
  const ScalePyramid& pyramid = keyframe->Pyramid();
  const double ratio_factor = options_.scale_consistency_factor * pyramid.ScaleFactor();

  for (const std::shared_ptr<KeyFrame>& neighbour :
       keyframe->GetBestCovisibles(options_.triangulation_neighbours)) {
    if (!neighbour || neighbour->IsBad()) continue;
    const SE3 T2 = neighbour->T_c_w();
    const Vec3 O2 = neighbour->CameraCenter();
    std::vector<double> depths;
    for (const std::shared_ptr<MapPoint>& point : neighbour->GetMapPoints()) {
      depths.push_back((T2 * point->Position()).z());
    }
    const double median_depth = Median(depths);
    if (!(median_depth > 0) || (O2 - O1).norm() / median_depth < options_.min_baseline_depth_ratio) continue;

    const Mat3 F12 = ORBmatcher::ComputeF12(*keyframe, *neighbour);
    const Eigen::Matrix<double, 3, 4> P2 = ProjectionMatrix(neighbour->Intrinsics(), T2);
    for (const auto& [i1, i2] : matcher_.SearchForTriangulation(*keyframe, *neighbour, F12)) {
      const cv::KeyPoint& kp1 = keyframe->UndistortedKeypoint(i1);
      const cv::KeyPoint& kp2 = neighbour->UndistortedKeypoint(i2);
      const Vec2 x1(kp1.pt.x, kp1.pt.y);
      const Vec2 x2(kp2.pt.x, kp2.pt.y);
      const Vec3 ray1 = T1.rotation().transpose() * K.Unproject(x1);
      const Vec3 ray2 = T2.rotation().transpose() * neighbour->Intrinsics().Unproject(x2);
      const double parallax_cos = ray1.dot(ray2) / (ray1.norm() * ray2.norm());
      if (!(parallax_cos > 0 && parallax_cos < options_.max_parallax_cos)) continue;
      Vec3 p_w;
      if (!TriangulateDLT(P1, P2, x1, x2, &p_w)) continue;
      const Vec3 p1 = T1 * p_w;
      const Vec3 p2 = T2 * p_w;
      if (!(p1.z() > 0 && p2.z() > 0)) continue;  // Cheirality.
      const double e1 =
          (K.Project(p1) - x1).squaredNorm() / pyramid.level_sigma2[static_cast<size_t>(kp1.octave)];
      const double e2 = (neighbour->Intrinsics().Project(p2) - x2).squaredNorm() /
                        neighbour->Pyramid().level_sigma2[static_cast<size_t>(kp2.octave)];
      if (e1 > options_.reprojection_chi2 || e2 > options_.reprojection_chi2) continue;
      // Scale consistency: the distance ratio must agree with the pyramid levels.
      const double d1 = (p_w - O1).norm();
      const double d2 = (p_w - O2).norm();
      if (!(d1 > 0 && d2 > 0)) continue;
      const double ratio_distance = d2 / d1;
      const double ratio_octave = pyramid.scale_factors[static_cast<size_t>(kp1.octave)] /
                                  neighbour->Pyramid().scale_factors[static_cast<size_t>(kp2.octave)];
      if (ratio_distance * ratio_factor < ratio_octave || ratio_distance > ratio_octave * ratio_factor)
        continue;

      const std::shared_ptr<MapPoint> point = map.CreateMapPoint(p_w, keyframe);
      map.AddObservation(keyframe, i1, point);
      map.AddObservation(neighbour, i2, point);
      point->ComputeDistinctiveDescriptor();
      point->UpdateNormalAndDepth();
      recent_points_.push_back({point, processed_.load()});
    }
  }
}

void LocalMapping::SearchInNeighbors(Map& map, const std::shared_ptr<KeyFrame>& keyframe) {
  std::vector<std::shared_ptr<KeyFrame>> targets;
  std::unordered_set<KeyFrameId> included{keyframe->Id()};
  for (const std::shared_ptr<KeyFrame>& neighbour : keyframe->GetBestCovisibles(options_.fuse_neighbours)) {
    if (neighbour->IsBad() || !included.insert(neighbour->Id()).second) continue;
    targets.push_back(neighbour);
  }
  const size_t first_order = targets.size();
  for (size_t k = 0; k < first_order; ++k) {
    for (const std::shared_ptr<KeyFrame>& second :
         targets[k]->GetBestCovisibles(options_.fuse_second_neighbours)) {
      if (second->IsBad() || !included.insert(second->Id()).second) continue;
      targets.push_back(second);
    }
  }

  // The keyframe's points into the neighbours, then the neighbours' points into it.
  const std::vector<std::shared_ptr<MapPoint>> own = keyframe->GetMapPoints();
  for (const std::shared_ptr<KeyFrame>& target : targets) {
    matcher_.Fuse(map, target, own, options_.fuse_radius_factor);
  }
  // Hash set: the targets hold ~20 x 1000 points at 1080p, an ordered set's
  // node per point was a visible share of this stage.
  std::vector<std::shared_ptr<MapPoint>> candidates;
  std::unordered_set<MapPointId> seen;
  seen.reserve(targets.size() * keyframe->NumFeatures());  // An upper bound.
  for (const std::shared_ptr<KeyFrame>& target : targets) {
    for (const std::shared_ptr<MapPoint>& point : target->GetMapPoints()) {
      if (!point->IsBad() && seen.insert(point->Id()).second) candidates.push_back(point);
    }
  }
  matcher_.Fuse(map, keyframe, candidates, options_.fuse_radius_factor);

  for (const std::shared_ptr<MapPoint>& point : keyframe->GetMapPoints()) {
    point->ComputeDistinctiveDescriptor();
    point->UpdateNormalAndDepth();
  }
  keyframe->UpdateConnections(options_.covisibility_min_weight);
}

void LocalMapping::LocalBundleAdjustment(Map& map, const std::shared_ptr<KeyFrame>& keyframe) {
  std::vector<std::shared_ptr<KeyFrame>> local{keyframe};
  for (const std::shared_ptr<KeyFrame>& neighbour :
       keyframe->GetBestCovisibles(options_.local_ba_max_keyframes - 1)) {
    if (!neighbour->IsBad()) local.push_back(neighbour);
  }
  BundleAdjustmentOptions options;
  options.max_iterations = options_.local_ba_iterations;
  options.function_tolerance = options_.local_ba_function_tolerance;
  options.refine_iterations = options_.local_ba_refine_iterations;
  options.refine_min_outlier_fraction = options_.local_ba_refine_min_outlier_fraction;
  options.num_threads = options_.ceres_threads;
  if (threaded_) options.abort = &abort_ba_;
  BundleAdjustMap(map, local, options);
}

void LocalMapping::KeyFrameCulling(Map& map, const std::shared_ptr<KeyFrame>& keyframe) {
  const std::shared_ptr<KeyFrame> root = map.RootKeyFrame();
  // Each point's observers with their keypoint levels, read once per call:
  // the candidates share most of their points, and copying a point's
  // observations for every candidate that sees it was most of this stage.
  // Erasing a candidate only makes it bad (checked below when counting) and
  // can make points bad (checked live), so the cache never changes a verdict.
  struct Observer {
    std::shared_ptr<KeyFrame> keyframe;
    int level;
  };
  std::unordered_map<MapPointId, std::vector<Observer>> observers_of;
  auto observers = [&](const MapPoint& point) -> const std::vector<Observer>& {
    auto [it, inserted] = observers_of.try_emplace(point.Id());
    if (inserted) {
      for (const auto& [id, observation] : point.Observations()) {
        std::shared_ptr<KeyFrame> other = observation.keyframe.lock();
        if (!other) continue;
        const int level = other->UndistortedKeypoint(observation.index).octave;
        it->second.push_back({std::move(other), level});
      }
    }
    return it->second;
  };
  for (const std::shared_ptr<KeyFrame>& candidate : keyframe->GetCovisibles()) {
    if (candidate->IsBad() || candidate == root) continue;
    int num_points = 0;
    int redundant = 0;
    const std::vector<std::shared_ptr<MapPoint>> matches = candidate->GetMapPointMatches();
    for (size_t i = 0; i < matches.size(); ++i) {
      const std::shared_ptr<MapPoint>& point = matches[i];
      if (!point || point->IsBad()) continue;
      ++num_points;
      if (static_cast<int>(point->NumObservations()) <= options_.redundant_observers) continue;
      const int level = candidate->UndistortedKeypoint(i).octave;
      int count = 0;
      for (const Observer& observer : observers(*point)) {
        if (observer.keyframe == candidate || observer.keyframe->IsBad()) continue;
        // Seen at the same or a finer scale (one level of slack).
        if (observer.level <= level + 1) ++count;
        if (count >= options_.redundant_observers) break;
      }
      if (count >= options_.redundant_observers) ++redundant;
    }
    if (num_points > 0 && redundant > options_.redundant_ratio * num_points &&
        map.EraseKeyFrame(candidate->Id()) && database_)
      database_->Erase(candidate->Id());
  }
}

}  // namespace fwslam
