// LoopClosing: the thread and the detection (place candidates and their
// consistency, for loops and for merges). The verification is in
// loop_verification.cc, the correction in loop_correction.cc, the merge's side
// in loop_merging.cc.

#include "fwslam/slam/loop_closing.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "fwslam/core/thread_name.h"
#include "fwslam/core/thread_priority.h"

namespace fwslam {

LoopClosing::LoopClosing(const LoopClosingOptions& options, const ORBmatcherOptions& matcher, bool threaded,
                         std::shared_ptr<KeyFrameDatabase> database, MapperControl* mapper,
                         std::shared_ptr<Atlas> atlas, const MapMergingOptions& merging)
    : options_(options),
      database_(std::move(database)),
      matcher_(matcher),
      mapper_(mapper),
      atlas_(std::move(atlas)),
      queue_(options.queue_capacity) {
  options_.Check();
  if (atlas_ && merging.enable) merging_.emplace(merging, options_, matcher, atlas_, mapper_);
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
  // Queued before a merge: the keyframe is in the merged map now.
  const std::shared_ptr<Map> map = SurvivingMap(input.map);
  Timer total;
  Timer timer;
  StageTimes times;
  // The keyframe must not be culled while it is matched and corrected.
  keyframe->SetProtected(true);
  ++keyframes_since_loop_;
  // Merges first (ORB-SLAM3 too): a place of another map, then of this one.
  Verified verified;
  bool merge = false;
  if (merging_ && OtherMapsToMerge(map)) {
    merge = VerifyCandidates(*map, keyframe, DetectPlaces(*map, keyframe, merge_search_), merge_search_, &verified);
    times.Add("merge_search", timer.ElapsedMs());
    timer.Restart();
  }
  bool found = merge;
  if (!merge) {
    const std::vector<Candidate> candidates = DetectPlaces(*map, keyframe, loop_search_);
    times.Add("detect", timer.ElapsedMs());
    timer.Restart();
    found = VerifyCandidates(*map, keyframe, candidates, loop_search_, &verified);
    times.Add("verify", timer.ElapsedMs());
  }
  if (merge) {
    timer.Restart();
    MergeMaps(map, keyframe, verified);
    verified.loop->SetProtected(false);
    times.Add("merge", timer.ElapsedMs());
  } else if (found) {
    timer.Restart();
    StageTimes correction = CorrectLoop(*map, keyframe, verified);
    if (options_.global_ba) correction.Add("global_ba", GlobalBundleAdjustment(*map));
    verified.loop->SetProtected(false);
    times.Add("correct", timer.ElapsedMs());
    // The map moved: old groups are no evidence for the next keyframes.
    loop_search_.groups.clear();
    loop_search_.hypothesis.reset();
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

bool LoopClosing::VerifyCandidates(const Map& map, const std::shared_ptr<KeyFrame>& keyframe,
                                   const std::vector<Candidate>& candidates, PlaceSearch& search, Verified* out) {
  // A geometrically verified candidate needs consistent_keyframes - 1 more
  // confirmations: window keyframes that agree with it, earlier keyframes
  // that found its group, or the next keyframes verifying it as a hypothesis.
  const int needed = options_.consistent_keyframes - 1;
  bool found = search.hypothesis && ConfirmHypothesis(map, keyframe, search, out);
  // Verifying costs ~10 ms a candidate: of the places seen for the first
  // time only the best-scoring one is tried.
  bool first_sighting_tried = false;
  for (const Candidate& candidate : candidates) {
    if (found) break;
    if (search.hypothesis && candidate.keyframe == search.hypothesis->loop) continue;  // Just tried where it predicts.
    if (candidate.consistency == 0 && !candidate.nearby) {
      if (first_sighting_tried) continue;
      first_sighting_tried = true;
    }
    candidate.keyframe->SetProtected(true);
    Verified trial;
    // Across maps the alignment is free (another map's frame and scale): no drift bound.
    if (Verify(map, keyframe, candidate.keyframe, std::nullopt, {}, &trial) &&
        (search.across_maps || IsPlausibleDrift(map, *keyframe, trial))) {
      const int confirmations = candidate.consistency + trial.agreeing;
      if (trial.complete && confirmations >= needed) {
        *out = std::move(trial);
        found = true;
        break;
      }
      if (!search.hypothesis || confirmations > search.hypothesis->confirmations)
        search.hypothesis = Hypothesis{candidate.keyframe, trial.S_c_w.inverse() * Sim3(keyframe->T_c_w()),
                                       confirmations, 0, trial.scale_ratios};
    }
    candidate.keyframe->SetProtected(false);
  }
  return found;
}

bool LoopClosing::ConfirmHypothesis(const Map& map, const std::shared_ptr<KeyFrame>& keyframe, PlaceSearch& search,
                                    Verified* out) {
  std::optional<Hypothesis>& hypothesis = search.hypothesis;
  // A loop's other end is in the keyframe's map, a merge's in another one.
  if (hypothesis->loop->IsBad() || map.HasKeyFrame(hypothesis->loop->Id()) == search.across_maps) {
    hypothesis.reset();
    return false;
  }
  const Sim3 S_k_loop = Sim3(keyframe->T_c_w()) * hypothesis->S_loop_current.inverse();
  Verified trial;
  if (!Verify(map, keyframe, hypothesis->loop, S_k_loop.ToSE3(), hypothesis->scale_ratios, &trial) ||
      (!search.across_maps && !IsPlausibleDrift(map, *keyframe, trial))) {
    if (++hypothesis->failures >= options_.hypothesis_max_failures) hypothesis.reset();
    return false;
  }
  hypothesis->confirmations += 1 + trial.agreeing;
  hypothesis->scale_ratios.insert(hypothesis->scale_ratios.end(), trial.scale_ratios.begin(),
                                  trial.scale_ratios.end());
  hypothesis->S_loop_current = trial.S_c_w.inverse() * Sim3(keyframe->T_c_w());
  hypothesis->failures = 0;
  if (!trial.complete || hypothesis->confirmations < options_.consistent_keyframes - 1) return false;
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

std::vector<LoopClosing::Candidate> LoopClosing::DetectPlaces(const Map& map,
                                                              const std::shared_ptr<KeyFrame>& keyframe,
                                                              PlaceSearch& search) {
  if (map.Id() != search.map) {
    search.groups.clear();
    search.hypothesis.reset();
    search.map = map.Id();
  }
  // Another map's place is no recent past: a merge needs no keyframes since the last correction.
  if (static_cast<int>(map.NumKeyFrames()) < options_.min_map_keyframes ||
      (!search.across_maps && keyframes_since_loop_ <= options_.min_keyframes_since_loop)) {
    search.groups.clear();
    return {};
  }
  // A true loop must look at least as similar as the keyframe's weakest covisible.
  const std::shared_ptr<const BowFeatures> bow = database_->GetBow(keyframe->Id());
  double min_score = 1.0;
  for (const std::shared_ptr<KeyFrame>& covisible : keyframe->GetCovisibles()) {
    const std::shared_ptr<const BowFeatures> other = database_->GetBow(covisible->Id());
    if (other) min_score = std::min(min_score, bow::Score(bow->bow, other->bow));
  }
  std::vector<PlaceCandidate> places;
  if (search.across_maps) {
    std::vector<KeyFrameId> own_map;
    for (const std::shared_ptr<KeyFrame>& own : map.GetAllKeyFrames()) own_map.push_back(own->Id());
    places = database_->DetectMergeCandidates(*keyframe, min_score, own_map);
  } else {
    places = database_->DetectLoopCandidates(*keyframe, min_score);
  }
  // The database leaves out the keyframe's covisibles; a candidate connected
  // to one of them is the recent past seen from a little further, not a loop
  // (and correcting it would move keyframes on both sides of the "loop").
  std::unordered_set<KeyFrameId> near{keyframe->Id()};
  for (const std::shared_ptr<KeyFrame>& covisible : keyframe->GetCovisibles()) near.insert(covisible->Id());

  // Consistency: how many consecutive earlier keyframes kept a group that
  // shares a keyframe with the candidate's group (it and its covisibles).
  std::vector<Group> groups;
  std::vector<bool> extended(search.groups.size(), false);
  std::vector<Candidate> candidates;
  for (const PlaceCandidate& place : places) {
    const std::shared_ptr<KeyFrame>& candidate = place.keyframe;
    // Loops in this map, merges with the others.
    if (!candidate || candidate->IsBad() || map.HasKeyFrame(candidate->Id()) == search.across_maps) continue;
    Group group;
    group.members.insert(candidate->Id());
    for (const std::shared_ptr<KeyFrame>& covisible : candidate->GetCovisibles()) group.members.insert(covisible->Id());
    if (std::any_of(group.members.begin(), group.members.end(), [&](KeyFrameId id) { return near.count(id) > 0; }))
      continue;
    int consistency = 0;
    for (size_t g = 0; g < search.groups.size(); ++g) {
      const Group& previous = search.groups[g];
      const bool shares = std::any_of(group.members.begin(), group.members.end(),
                                      [&](KeyFrameId id) { return previous.members.count(id) > 0; });
      if (!shares) continue;
      consistency = std::max(consistency, previous.consistency + 1);
      if (!extended[g]) {
        groups.push_back({group.members, previous.consistency + 1});
        extended[g] = true;
      }
    }
    if (consistency == 0) groups.push_back({group.members, 0});
    candidates.push_back({candidate, consistency});
  }
  search.groups = std::move(groups);
  // The map's own poses say nothing about where another map is.
  if (const std::shared_ptr<KeyFrame> nearby = search.across_maps ? nullptr : NearbyKeyFrame(map, *keyframe, near)) {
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
