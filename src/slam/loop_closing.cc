// LoopClosing: the thread, detection (consistent place candidates) and
// verification (Sim(3) RANSAC, refinement, guided matching). The correction
// is in loop_correction.cc.

#include "fwslam/slam/loop_closing.h"

#include <algorithm>
#include <optional>

#include "fwslam/geometry/sim3_solver.h"
#include "fwslam/optimization/sim3_optimization.h"
#include "fwslam/place_recognition/bow_matcher.h"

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

/// The correspondence of a point pair as the Sim(3) solver sees it: point1
/// observed by keypoint index1 of keyframe1 (pose T1), point2 seen from the
/// loop candidate (pose T2) at pixel2 with information2.
Sim3Correspondence MakeCorrespondence(const KeyFrame& keyframe1, const SE3& T1, size_t index1, const Vec3& p1_w,
                                      const SE3& T2, const Vec3& p2_w, const Vec2& pixel2, double information2) {
  Sim3Correspondence c;
  c.p1 = T1 * p1_w;
  c.p2 = T2 * p2_w;
  const cv::KeyPoint& kp1 = keyframe1.UndistortedKeypoint(index1);
  c.pixel1 = Vec2(kp1.pt.x, kp1.pt.y);
  c.information1 = keyframe1.Pyramid().InvSigma2(kp1.octave);
  c.pixel2 = pixel2;
  c.information2 = information2;
  return c;
}

}  // namespace

LoopClosing::LoopClosing(bool threaded, size_t queue_capacity, const LoopClosingOptions& options,
                         std::shared_ptr<KeyFrameDatabase> database, int covisibility_min_weight,
                         std::uint64_t seed)
    : options_(options),
      database_(std::move(database)),
      covisibility_min_weight_(covisibility_min_weight),
      seed_(seed),
      queue_(queue_capacity) {
  options_.Check();
  if (threaded) thread_ = std::thread([this] { Run(); });
}

LoopClosing::~LoopClosing() { Shutdown(); }

void LoopClosing::InsertKeyFrame(MappedKeyFrame keyframe) {
  if (thread_.joinable()) {
    queue_.Push(std::move(keyframe));
  } else {
    ProcessOne(keyframe);
  }
}

void LoopClosing::Shutdown() {
  queue_.Stop();
  if (thread_.joinable()) thread_.join();
}

void LoopClosing::Run() {
  while (std::optional<MappedKeyFrame> keyframe = queue_.Pop()) ProcessOne(*keyframe);
}

StageStatistics LoopClosing::Statistics() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return stats_;
}

StageStatistics LoopClosing::CorrectionStatistics() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return correction_stats_;
}

std::vector<LoopRecord> LoopClosing::Loops() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return loops_;
}

void LoopClosing::ProcessOne(const MappedKeyFrame& input) {
  processed_.fetch_add(1);
  const std::shared_ptr<KeyFrame>& keyframe = input.keyframe;
  if (!options_.enable || !database_ || !keyframe || keyframe->IsBad() || !database_->Contains(keyframe->Id()))
    return;
  Timer total;
  Timer timer;
  StageTimes times;
  // The keyframe must not be culled while it is matched and corrected.
  keyframe->SetProtected(true);
  ++keyframes_since_loop_;
  std::vector<std::shared_ptr<KeyFrame>> candidates = DetectLoop(*input.map, keyframe);
  times.Add("detect", timer.ElapsedMs());
  timer.Restart();
  Verified verified;
  bool found = false;
  for (const std::shared_ptr<KeyFrame>& candidate : candidates) {
    candidate->SetProtected(true);
    found = Verify(keyframe, candidate, &verified);
    if (found) break;
    candidate->SetProtected(false);
  }
  times.Add("verify", timer.ElapsedMs());
  if (found) {
    timer.Restart();
    const StageTimes correction = CorrectLoop(*input.map, keyframe, verified);
    verified.loop->SetProtected(false);
    times.Add("correct", timer.ElapsedMs());
    groups_.clear();  // The map moved: old groups are no evidence for the next keyframes.
    keyframes_since_loop_ = 0;
    std::lock_guard<std::mutex> lock(stats_mutex_);
    correction_stats_.Add(correction);
    loops_.push_back({keyframe->Id(), verified.loop->Id(), verified.scale, verified.num_matches,
                      correction.Get("total")});
  }
  keyframe->SetProtected(false);
  times.Add("total", total.ElapsedMs());
  std::lock_guard<std::mutex> lock(stats_mutex_);
  stats_.Add(times);
}

std::vector<std::shared_ptr<KeyFrame>> LoopClosing::DetectLoop(const Map& map,
                                                               const std::shared_ptr<KeyFrame>& keyframe) {
  if (map.Id() != groups_map_) {
    groups_.clear();
    groups_map_ = map.Id();
  }
  if (static_cast<int>(map.NumKeyFrames()) < options_.min_map_keyframes ||
      keyframes_since_loop_ <= options_.min_keyframes_since_loop) {
    groups_.clear();
    return {};
  }
  // A true loop must look at least as similar as the keyframe's weakest covisible.
  const std::shared_ptr<const BowFeatures> bow = database_->GetBow(keyframe->Id());
  double min_score = 1.0;
  for (const std::shared_ptr<KeyFrame>& covisible : keyframe->GetCovisibles()) {
    const std::shared_ptr<const BowFeatures> other = database_->GetBow(covisible->Id());
    if (other) min_score = std::min(min_score, bow::Score(bow->bow, other->bow));
  }
  std::vector<PlaceCandidate> places = database_->DetectLoopCandidates(*keyframe, min_score);
  // The database leaves out the keyframe's covisibles; a candidate connected
  // to one of them is the recent past seen from a little further, not a loop
  // (and correcting it would move keyframes on both sides of the "loop").
  std::unordered_set<KeyFrameId> near{keyframe->Id()};
  for (const std::shared_ptr<KeyFrame>& covisible : keyframe->GetCovisibles()) near.insert(covisible->Id());

  // Consistency: a candidate's group (it and its covisibles) must share a
  // keyframe with a group the previous keyframe kept.
  const int needed = options_.consistent_keyframes - 1;
  std::vector<Group> groups;
  std::vector<bool> extended(groups_.size(), false);
  std::vector<std::shared_ptr<KeyFrame>> consistent;
  for (const PlaceCandidate& place : places) {
    const std::shared_ptr<KeyFrame>& candidate = place.keyframe;
    // Other maps are for map merging, not for this map's loops.
    if (!candidate || candidate->IsBad() || !map.HasKeyFrame(candidate->Id())) continue;
    Group group;
    group.members.insert(candidate->Id());
    for (const std::shared_ptr<KeyFrame>& covisible : candidate->GetCovisibles()) group.members.insert(covisible->Id());
    if (std::any_of(group.members.begin(), group.members.end(), [&](KeyFrameId id) { return near.count(id) > 0; }))
      continue;
    bool found_again = false;
    bool enough = false;
    for (size_t g = 0; g < groups_.size(); ++g) {
      const bool shares = std::any_of(group.members.begin(), group.members.end(),
                                      [&](KeyFrameId id) { return groups_[g].members.count(id) > 0; });
      if (!shares) continue;
      found_again = true;
      const int consistency = groups_[g].consistency + 1;
      if (!extended[g]) {
        groups.push_back({group.members, consistency});
        extended[g] = true;
      }
      enough = enough || consistency >= needed;
    }
    if (!found_again) groups.push_back({group.members, 0});
    if (enough || needed == 0) consistent.push_back(candidate);
  }
  groups_ = std::move(groups);
  return consistent;
}

bool LoopClosing::Verify(const std::shared_ptr<KeyFrame>& keyframe, const std::shared_ptr<KeyFrame>& candidate,
                         Verified* out) {
  const std::shared_ptr<const BowFeatures> bow1 = database_->GetBow(keyframe->Id());
  if (!bow1 || candidate->IsBad()) return false;
  BowMatcherOptions matcher_options;
  matcher_options.nn_ratio = options_.bow_nn_ratio;
  const BowMatcher bow_matcher(matcher_options);

  // BoW matches with the candidate and its best covisibles: near the end of a
  // loop few keyframes see the old place, and one keyframe pair alone often
  // shares fewer points than the Sim(3) needs. Each loop-side point is taken
  // as the candidate sees it: at its keypoint there, or (a covisible's point)
  // at its projection, which the candidate's map part agrees with.
  std::vector<std::shared_ptr<KeyFrame>> loop_side = candidate->GetBestCovisibles(options_.verify_covisibles);
  loop_side.insert(loop_side.begin(), candidate);
  const SE3 T1 = keyframe->T_c_w();
  const SE3 T2 = candidate->T_c_w();
  const PinholeIntrinsics& K2 = candidate->Intrinsics();
  std::vector<Sim3Correspondence> correspondences;
  std::vector<std::pair<size_t, std::shared_ptr<MapPoint>>> used;  ///< (keypoint in keyframe, loop point).
  std::vector<bool> keypoint_used(keyframe->NumFeatures(), false);
  std::unordered_set<MapPointId> point_used;
  for (const std::shared_ptr<KeyFrame>& other : loop_side) {
    const std::shared_ptr<const BowFeatures> bow2 = database_->GetBow(other->Id());
    if (!bow2 || other->IsBad()) continue;
    for (const KeyFrameBowMatch& match : bow_matcher.SearchByBoW(*keyframe, bow1->features, *other, bow2->features)) {
      const std::shared_ptr<MapPoint>& point1 = match.point1;
      const std::shared_ptr<MapPoint>& point2 = match.point2;
      if (!point1 || !point2 || point1 == point2 || point1->IsBad() || point2->IsBad() ||
          keypoint_used[match.index1] || point_used.count(point2->Id()) > 0)
        continue;
      const Vec3 p2_w = point2->Position();
      const Vec3 p2_c = T2 * p2_w;
      Vec2 pixel2;
      const std::optional<size_t> index_in_candidate = point2->IndexIn(candidate->Id());
      if (index_in_candidate) {
        const cv::KeyPoint& kp = candidate->UndistortedKeypoint(*index_in_candidate);
        pixel2 = Vec2(kp.pt.x, kp.pt.y);
      } else if (p2_c.z() > 0) {
        pixel2 = K2.Project(p2_c);
      } else {
        continue;
      }
      const int level = other->UndistortedKeypoint(match.index2).octave;
      correspondences.push_back(MakeCorrespondence(*keyframe, T1, match.index1, point1->Position(), T2, p2_w,
                                                   pixel2, other->Pyramid().InvSigma2(level)));
      used.emplace_back(match.index1, point2);
      keypoint_used[match.index1] = true;
      point_used.insert(point2->Id());
    }
  }
  if (static_cast<int>(correspondences.size()) < options_.min_bow_matches) return false;

  Sim3RansacOptions ransac;
  ransac.max_iterations = options_.ransac_iterations;
  ransac.chi2_threshold = options_.chi2_threshold;
  ransac.min_inliers = options_.min_sim3_inliers;
  ransac.seed = seed_ + ransac_calls_++;
  const Sim3RansacResult estimate =
      EstimateSim3Ransac(correspondences, keyframe->Intrinsics(), candidate->Intrinsics(), ransac);
  if (!estimate.success) return false;

  Sim3RefinementOptions refinement;
  refinement.chi2_threshold = options_.chi2_threshold;
  const Sim3RefinementResult refined = RefineSim3(correspondences, keyframe->Intrinsics(),
                                                  candidate->Intrinsics(), estimate.S_1_2, refinement);
  if (refined.num_inliers < options_.min_refined_inliers) return false;

  // Guided matching: the candidate's neighbourhood seen from the keyframe
  // placed in the loop side's world by the Sim(3).
  out->loop = candidate;
  out->S_c_w = refined.S_1_2 * Sim3(T2);
  out->scale = refined.S_1_2.scale();
  out->matches.assign(keyframe->NumFeatures(), nullptr);
  for (size_t k = 0; k < used.size(); ++k) {
    if (refined.inliers[k]) out->matches[used[k].first] = used[k].second;
  }
  out->loop_points = NeighbourhoodPoints(candidate);
  matcher_.SearchByProjection(*keyframe, out->S_c_w.ToSE3(), out->loop_points, options_.search_radius_factor,
                              &out->matches);
  out->num_matches = static_cast<int>(
      std::count_if(out->matches.begin(), out->matches.end(), [](const auto& point) { return point != nullptr; }));
  return out->num_matches >= options_.min_total_matches;
}

}  // namespace fwslam
