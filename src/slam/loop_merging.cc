// LoopClosing's side of map merging: when another map is worth a search, and
// the merge of a confirmed match (the merge itself is MapMerging's,
// map_merging.cc; detection and verification are the loop's, loop_closing.cc
// and loop_verification.cc, across maps).

#include "fwslam/slam/loop_closing.h"

namespace fwslam {

bool LoopClosing::OtherMapsToMerge(const std::shared_ptr<Map>& map) const {
  // Only the active map merges (ORB-SLAM3 too): the keyframes a lost map
  // still has in the queues are not searched.
  if (atlas_->ActiveMap() != map) return false;
  for (const std::shared_ptr<Map>& other : atlas_->GetAllMaps()) {
    if (other != map && other->NumKeyFrames() > 0) return true;
  }
  return false;
}

bool LoopClosing::MergeMaps(const std::shared_ptr<Map>& map, const std::shared_ptr<KeyFrame>& keyframe,
                            const Verified& match) {
  std::shared_ptr<Map> other;
  for (const std::shared_ptr<Map>& candidate : atlas_->GetAllMaps()) {
    if (candidate != map && candidate->HasKeyFrame(match.loop->Id())) other = candidate;
  }
  if (!other) return false;  // Its map was cleared meanwhile.
  Timer timer;
  size_t moved = 0;
  std::optional<StageTimes> times =
      merging_->Merge(map, other, MergeMatch{keyframe, match.loop, match.S_c_w, match.matches}, &moved);
  if (!times) return false;
  if (options_.global_ba) times->Add("global_ba", GlobalBundleAdjustment(*other));
  // Both maps moved: no group or hypothesis of either search holds, and the
  // merged map's loops wait as after a loop correction.
  loop_search_ = PlaceSearch(false);
  merge_search_ = PlaceSearch(true);
  keyframes_since_loop_ = 0;
  std::lock_guard<std::mutex> lock(stats_mutex_);
  merge_stats_.Add(*times);
  merges_.push_back({keyframe->Id(), match.loop->Id(), map->Id(), other->Id(), match.scale, match.num_matches, moved,
                     timer.ElapsedMs()});
  return true;
}

StageStatistics LoopClosing::MergeStatistics() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return merge_stats_;
}

std::vector<MergeRecord> LoopClosing::Merges() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return merges_;
}

}  // namespace fwslam
