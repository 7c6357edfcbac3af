// LoopClosing: the thread and the detection (place candidates and their
// consistency). The verification is in loop_verification.cc, the correction
// in loop_correction.cc.

#include "fwslam/slam/loop_closing.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "fwslam/core/thread_name.h"
#include "fwslam/core/thread_priority.h"

namespace fwslam {

LoopClosing::LoopClosing(const LoopClosingOptions& options, const ORBmatcherOptions& matcher, bool threaded,
                         std::shared_ptr<KeyFrameDatabase> database, MapperControl* mapper)
    : options_(options),
      database_(std::move(database)),
      matcher_(matcher),
      mapper_(mapper),
      queue_(options.queue_capacity) {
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
  NameCurrentThread("fw_loop");
  LowerCurrentThreadPriority(options_.thread_nice);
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
  const std::vector<Candidate> candidates = DetectLoop(*input.map, keyframe);
  times.Add("detect", timer.ElapsedMs());
  timer.Restart();
  // A geometrically verified candidate needs consistent_keyframes - 1 more
  // confirmations: window keyframes that agree with it, earlier keyframes
  // that found its group, or the next keyframes verifying it as a hypothesis.
  const int needed = options_.consistent_keyframes - 1;
  Verified verified;
  bool found = hypothesis_ && ConfirmHypothesis(*input.map, keyframe, &verified);
  // Verifying costs ~10 ms a candidate: of the places seen for the first
  // time only the best-scoring one is tried.
  bool first_sighting_tried = false;
  for (const Candidate& candidate : candidates) {
    if (found) break;
    if (hypothesis_ && candidate.keyframe == hypothesis_->loop) continue;  // Just tried where it predicts.
    if (candidate.consistency == 0 && !candidate.nearby) {
      if (first_sighting_tried) continue;
      first_sighting_tried = true;
    }
    candidate.keyframe->SetProtected(true);
    Verified trial;
    if (Verify(*input.map, keyframe, candidate.keyframe, std::nullopt, {}, &trial) &&
        IsPlausibleDrift(*input.map, *keyframe, trial)) {
      const int confirmations = candidate.consistency + trial.agreeing;
      if (trial.complete && confirmations >= needed) {
        verified = std::move(trial);
        found = true;
        break;
      }
      if (!hypothesis_ || confirmations > hypothesis_->confirmations)
        hypothesis_ = Hypothesis{candidate.keyframe, trial.S_c_w.inverse() * Sim3(keyframe->T_c_w()), confirmations, 0,
                                 trial.scale_ratios};
    }
    candidate.keyframe->SetProtected(false);
  }
  times.Add("verify", timer.ElapsedMs());
  if (found) {
    timer.Restart();
    StageTimes correction = CorrectLoop(*input.map, keyframe, verified);
    if (options_.global_ba) correction.Add("global_ba", GlobalBundleAdjustment(*input.map));
    verified.loop->SetProtected(false);
    times.Add("correct", timer.ElapsedMs());
    groups_.clear();  // The map moved: old groups are no evidence for the next keyframes.
    hypothesis_.reset();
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

bool LoopClosing::ConfirmHypothesis(const Map& map, const std::shared_ptr<KeyFrame>& keyframe, Verified* out) {
  if (hypothesis_->loop->IsBad() || !map.HasKeyFrame(hypothesis_->loop->Id())) {
    hypothesis_.reset();
    return false;
  }
  const Sim3 S_k_loop = Sim3(keyframe->T_c_w()) * hypothesis_->S_loop_current.inverse();
  Verified trial;
  if (!Verify(map, keyframe, hypothesis_->loop, S_k_loop.ToSE3(), hypothesis_->scale_ratios, &trial) ||
      !IsPlausibleDrift(map, *keyframe, trial)) {
    if (++hypothesis_->failures >= options_.hypothesis_max_failures) hypothesis_.reset();
    return false;
  }
  hypothesis_->confirmations += 1 + trial.agreeing;
  hypothesis_->scale_ratios.insert(hypothesis_->scale_ratios.end(), trial.scale_ratios.begin(),
                                   trial.scale_ratios.end());
  hypothesis_->S_loop_current = trial.S_c_w.inverse() * Sim3(keyframe->T_c_w());
  hypothesis_->failures = 0;
  if (!trial.complete || hypothesis_->confirmations < options_.consistent_keyframes - 1) return false;
  trial.loop->SetProtected(true);
  *out = std::move(trial);
  return true;
}

std::shared_ptr<KeyFrame> LoopClosing::NearbyKeyFrame(const Map& map, const KeyFrame& keyframe,
                                                      const std::unordered_set<KeyFrameId>& near) const {
  const double depth = keyframe.SceneDepthQuantile(0.5);
  if (options_.nearby_distance_ratio <= 0 || depth <= 0) return nullptr;
  const SE3 T_w_c = keyframe.T_w_c();
  const double min_cos = std::cos(options_.nearby_max_angle_deg * 3.14159265358979323846 / 180.0);
  double best = options_.nearby_distance_ratio * depth;
  std::shared_ptr<KeyFrame> nearest;
  for (const std::shared_ptr<KeyFrame>& other : map.GetAllKeyFrames()) {
    if (other->IsBad() || other->Id() >= keyframe.Id() || near.count(other->Id()) > 0) continue;
    const SE3 T_w_o = other->T_w_c();
    if (T_w_c.rotation().col(2).dot(T_w_o.rotation().col(2)) < min_cos) continue;
    const double distance = (T_w_o.translation() - T_w_c.translation()).norm();
    if (distance >= best) continue;
    // Connected to the keyframe's neighbourhood: the recent past, not a loop.
    const std::vector<std::shared_ptr<KeyFrame>> covisibles = other->GetCovisibles();
    if (std::any_of(covisibles.begin(), covisibles.end(),
                    [&](const std::shared_ptr<KeyFrame>& c) { return near.count(c->Id()) > 0; }))
      continue;
    best = distance;
    nearest = other;
  }
  return nearest;
}

std::vector<LoopClosing::Candidate> LoopClosing::DetectLoop(const Map& map,
                                                            const std::shared_ptr<KeyFrame>& keyframe) {
  if (map.Id() != groups_map_) {
    groups_.clear();
    hypothesis_.reset();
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

  // Consistency: how many consecutive earlier keyframes kept a group that
  // shares a keyframe with the candidate's group (it and its covisibles).
  std::vector<Group> groups;
  std::vector<bool> extended(groups_.size(), false);
  std::vector<Candidate> candidates;
  for (const PlaceCandidate& place : places) {
    const std::shared_ptr<KeyFrame>& candidate = place.keyframe;
    // Other maps are for map merging, not for this map's loops.
    if (!candidate || candidate->IsBad() || !map.HasKeyFrame(candidate->Id())) continue;
    Group group;
    group.members.insert(candidate->Id());
    for (const std::shared_ptr<KeyFrame>& covisible : candidate->GetCovisibles()) group.members.insert(covisible->Id());
    if (std::any_of(group.members.begin(), group.members.end(), [&](KeyFrameId id) { return near.count(id) > 0; }))
      continue;
    int consistency = 0;
    for (size_t g = 0; g < groups_.size(); ++g) {
      const bool shares = std::any_of(group.members.begin(), group.members.end(),
                                      [&](KeyFrameId id) { return groups_[g].members.count(id) > 0; });
      if (!shares) continue;
      consistency = std::max(consistency, groups_[g].consistency + 1);
      if (!extended[g]) {
        groups.push_back({group.members, groups_[g].consistency + 1});
        extended[g] = true;
      }
    }
    if (consistency == 0) groups.push_back({group.members, 0});
    candidates.push_back({candidate, consistency});
  }
  groups_ = std::move(groups);
  if (const std::shared_ptr<KeyFrame> nearby = NearbyKeyFrame(map, *keyframe, near)) {
    const bool listed = std::any_of(candidates.begin(), candidates.end(),
                                    [&](const Candidate& c) { return c.keyframe == nearby; });
    if (!listed) candidates.push_back({nearby, 0, true});
  }
  // Most consistent first; the database's score order among equals.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.consistency > b.consistency; });
  return candidates;
}

}  // namespace fwslam
