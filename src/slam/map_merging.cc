// MapMerging: the merge of the active map into another map of the Atlas (see
// map_merging.h for the steps).

#include "fwslam/slam/map_merging.h"

#include <algorithm>
#include <unordered_map>

#include "essential_graph.h"
#include "fwslam/core/error.h"
#include "map_optimization.h"

namespace fwslam {
namespace {

/// The keyframe and at most `n` of its best covisibles (not bad).
std::vector<std::shared_ptr<KeyFrame>> Window(const std::shared_ptr<KeyFrame>& keyframe, int n) {
  std::vector<std::shared_ptr<KeyFrame>> window{keyframe};
  for (const std::shared_ptr<KeyFrame>& covisible : keyframe->GetBestCovisibles(static_cast<size_t>(n))) {
    if (!covisible->IsBad()) window.push_back(covisible);
  }
  return window;
}

/// The window keyframes' points, each once, not bad.
std::vector<std::shared_ptr<MapPoint>> WindowPoints(const std::vector<std::shared_ptr<KeyFrame>>& window) {
  std::vector<std::shared_ptr<MapPoint>> points;
  std::unordered_set<MapPointId> seen;
  for (const std::shared_ptr<KeyFrame>& keyframe : window) {
    for (const std::shared_ptr<MapPoint>& point : keyframe->GetMapPoints()) {
      if (!point->IsBad() && seen.insert(point->Id()).second) points.push_back(point);
    }
  }
  return points;
}

/// Makes `keyframe` the root of its spanning tree (the parent chain up to
/// the root reversed), then hangs the tree under `parent` (another tree).
void RerootUnder(const std::shared_ptr<KeyFrame>& keyframe, const std::shared_ptr<KeyFrame>& parent) {
  std::vector<std::shared_ptr<KeyFrame>> chain{keyframe};
  while (std::shared_ptr<KeyFrame> up = chain.back()->GetParent()) chain.push_back(std::move(up));
  // From the old root down, each keyframe of the chain becomes its child's child.
  for (size_t i = chain.size() - 1; i > 0; --i) chain[i]->ChangeParent(chain[i - 1]);
  keyframe->ChangeParent(parent);
}

}  // namespace

MapMerging::MapMerging(const MapMergingOptions& options, const LoopClosingOptions& loop,
                       const ORBmatcherOptions& matcher, std::shared_ptr<Atlas> atlas, MapperControl* mapper)
    : options_(options), loop_(loop), matcher_(matcher), atlas_(std::move(atlas)), mapper_(mapper) {
  options_.Check();
  if (!atlas_) throw Error("MapMerging: null Atlas");
}

bool MapMerging::MoveIntoOther(const std::shared_ptr<Map>& current, const std::shared_ptr<Map>& other,
                               const MergeMatch& match, size_t* moved) {
  // Tracking holds the active map's UpdateMutex for a whole frame: the move
  // lands between two frames, and the switch of the active map with it.
  std::lock_guard<std::mutex> current_lock(current->UpdateMutex());
  std::lock_guard<std::mutex> other_lock(other->UpdateMutex());
  if (atlas_->ActiveMap() != current || match.keyframe->IsBad() || match.other->IsBad() ||
      !current->HasKeyFrame(match.keyframe->Id()) || !other->HasKeyFrame(match.other->Id()))
    return false;
  // x_other = S_other_current x_current; each keyframe i takes
  // S_i_other = S_i_k S_k_other, the map's relative poses kept.
  const SE3 T_w_k = match.keyframe->T_w_c();
  const Sim3 S_other_current = match.S_c_w.inverse() * Sim3(match.keyframe->T_c_w());
  const std::vector<std::shared_ptr<KeyFrame>> keyframes = current->GetAllKeyFrames();
  for (const std::shared_ptr<KeyFrame>& keyframe : keyframes) {
    const Sim3 after = Sim3(keyframe->T_c_w() * T_w_k) * match.S_c_w;
    keyframe->SetPose(after.ToSE3());
    keyframe->RescaleMap(1.0 / after.scale());
  }
  for (const std::shared_ptr<MapPoint>& point : current->GetAllMapPoints()) {
    point->SetPosition(S_other_current * point->Position());
  }
  current->MergeInto(other);
  atlas_->RemoveMergedMap(current->Id(), other->Id());
  other->InformBigChange();
  *moved = keyframes.size();
  return true;
}

void MapMerging::SewSeam(Map& map, const MergeMatch& match,
                         const std::vector<std::shared_ptr<KeyFrame>>& current_window,
                         const std::vector<std::shared_ptr<KeyFrame>>& other_window, NewLinks* new_links) const {
  // The keyframe takes the points it matched; then each window fuses the
  // other's points (the one with fewer observations is replaced).
  for (size_t i = 0; i < match.matches.size(); ++i) {
    const std::shared_ptr<MapPoint>& other_point = match.matches[i];
    if (!other_point || other_point->IsBad()) continue;
    const std::shared_ptr<MapPoint> own = match.keyframe->GetMapPoint(i);
    if (own && !own->IsBad()) {
      if (own != other_point) map.ReplaceMapPoint(own, other_point);
    } else {
      map.AddObservation(match.keyframe, i, other_point);
    }
  }
  const std::vector<std::shared_ptr<MapPoint>> other_points = WindowPoints(other_window);
  const std::vector<std::shared_ptr<MapPoint>> current_points = WindowPoints(current_window);
  for (const std::shared_ptr<KeyFrame>& keyframe : current_window) {
    if (!keyframe->IsBad()) matcher_.Fuse(map, keyframe, other_points, loop_.fuse_radius_factor);
  }
  for (const std::shared_ptr<KeyFrame>& keyframe : other_window) {
    if (!keyframe->IsBad()) matcher_.Fuse(map, keyframe, current_points, loop_.fuse_radius_factor);
  }

  // One spanning tree (before the connections are refreshed: the active
  // map's old root would otherwise take a parent of its own).
  RerootUnder(match.keyframe, match.other);
  match.keyframe->AddLoopEdge(match.other);
  match.other->AddLoopEdge(match.keyframe);
  (*new_links)[match.keyframe->Id()].insert(match.other->Id());

  std::unordered_set<KeyFrameId> other_side;
  for (const std::shared_ptr<KeyFrame>& keyframe : other_window) other_side.insert(keyframe->Id());
  std::vector<std::shared_ptr<KeyFrame>> seam = current_window;
  seam.insert(seam.end(), other_window.begin(), other_window.end());
  for (const std::shared_ptr<KeyFrame>& keyframe : seam) {
    if (keyframe->IsBad()) continue;
    for (const std::shared_ptr<MapPoint>& point : keyframe->GetMapPoints()) point->UpdateNormalAndDepth();
    keyframe->UpdateConnections(loop_.covisibility_min_weight);
  }
  // Links across the seam: a window keyframe of the active side now covisible with one of the other side.
  for (const std::shared_ptr<KeyFrame>& keyframe : current_window) {
    if (keyframe->IsBad()) continue;
    for (const std::shared_ptr<KeyFrame>& covisible : keyframe->GetCovisibles()) {
      if (other_side.count(covisible->Id()) > 0) (*new_links)[keyframe->Id()].insert(covisible->Id());
    }
  }
}

std::optional<StageTimes> MapMerging::Merge(const std::shared_ptr<Map>& current, const std::shared_ptr<Map>& other,
                                            const MergeMatch& match, size_t* keyframes_moved) {
  StageTimes times;
  Timer total;
  Timer timer;
  // The mapper finishes its keyframe and waits; queued keyframes stay queued
  // and are mapped into the merged map afterwards (SurvivingMap).
  PauseGuard paused;
  if (mapper_) paused = mapper_->Pause();
  // The other map's keyframes before the merge: the gauge of step 4.
  std::unordered_set<KeyFrameId> fixed;
  for (const std::shared_ptr<KeyFrame>& keyframe : other->GetAllKeyFrames()) fixed.insert(keyframe->Id());
  size_t moved = 0;
  if (!MoveIntoOther(current, other, match, &moved)) return std::nullopt;
  if (keyframes_moved) *keyframes_moved = moved;
  Map& map = *other;
  times.Add("move", timer.ElapsedMs());

  timer.Restart();
  const std::vector<std::shared_ptr<KeyFrame>> current_window = Window(match.keyframe, options_.window_keyframes);
  const std::vector<std::shared_ptr<KeyFrame>> other_window = Window(match.other, options_.window_keyframes);
  NewLinks new_links;
  SewSeam(map, match, current_window, other_window, &new_links);
  times.Add("fuse", timer.ElapsedMs());

  // Welding BA: the active side's window free, every other observer fixed.
  timer.Restart();
  CorrectedPoses welded;
  for (const std::shared_ptr<KeyFrame>& keyframe : current_window) {
    if (!keyframe->IsBad()) welded[keyframe->Id()].before = Sim3(keyframe->T_c_w());
  }
  BundleAdjustmentOptions ba;
  ba.max_iterations = options_.weld_ba_iterations;
  BundleAdjustMap(map, current_window, ba);
  std::unordered_map<MapPointId, KeyFrameId> anchors;
  for (const std::shared_ptr<KeyFrame>& keyframe : current_window) {
    if (keyframe->IsBad()) {
      welded.erase(keyframe->Id());
      continue;
    }
    welded[keyframe->Id()].after = Sim3(keyframe->T_c_w());
    fixed.insert(keyframe->Id());
    // Placed by the BA with the window: no further move.
    for (const std::shared_ptr<MapPoint>& point : keyframe->GetMapPoints()) anchors.emplace(point->Id(), keyframe->Id());
  }
  times.Add("weld_ba", timer.ElapsedMs());

  // The rest of the former active map follows the weld.
  timer.Restart();
  const EssentialGraph graph = BuildEssentialGraph(map, fixed, welded, new_links, loop_.essential_min_weight);
  PoseGraphOptions graph_options;
  graph_options.max_iterations = loop_.pose_graph_iterations;
  PoseGraphResult result = OptimizePoseGraph(graph.nodes, graph.edges, graph_options);
  // Keyframes the mapper has not started have no edges yet: they keep their
  // pose relative to the merging keyframe, as the weld moved it.
  const auto weld = welded.find(match.keyframe->Id());
  if (mapper_ && weld != welded.end()) {
    for (const MappedKeyFrame& entry : mapper_->PendingKeyFrames()) {
      const auto it = graph.index.find(entry.keyframe->Id());
      if (it == graph.index.end() || fixed.count(entry.keyframe->Id()) > 0) continue;
      result.S_c_w[it->second] = graph.nodes[it->second].S_c_w * weld->second.before.inverse() * weld->second.after;
    }
  }
  ApplyEssentialGraph(map, graph, result.S_c_w, anchors);
  map.InformBigChange();
  times.Add("pose_graph", timer.ElapsedMs());
  times.Add("total", total.ElapsedMs());
  return times;
}

}  // namespace fwslam
