// LoopClosing's correction: Sim(3) propagation over the current keyframe's
// neighbourhood, loop fusion, the essential-graph optimization and the points
// following their reference keyframes (see loop_closing.h, step 3; the graph
// itself is essential_graph.h's, shared with the map merge).

#include <algorithm>
#include <map>
#include <set>

#include "essential_graph.h"
#include "fwslam/optimization/pose_graph.h"
#include "fwslam/slam/loop_closing.h"
#include "map_optimization.h"

namespace fwslam {

StageTimes LoopClosing::CorrectLoop(Map& map, const std::shared_ptr<KeyFrame>& keyframe, const Verified& loop) {
  StageTimes times;
  Timer total;
  Timer timer;
  // The mapper finishes its keyframe and waits; queued keyframes stay queued.
  PauseGuard paused;
  std::vector<std::shared_ptr<KeyFrame>> pending;  ///< Keyframes Tracking made that the mapper has not started.
  if (mapper_) {
    paused = mapper_->Pause();
    for (const MappedKeyFrame& entry : mapper_->PendingKeyFrames()) {
      if (entry.keyframe != keyframe && !entry.keyframe->IsBad() && map.HasKeyFrame(entry.keyframe->Id()))
        pending.push_back(entry.keyframe);
    }
  }

  keyframe->UpdateConnections(options_.covisibility_min_weight);
  std::vector<std::shared_ptr<KeyFrame>> neighbourhood = keyframe->GetCovisibles();
  neighbourhood.insert(neighbourhood.begin(), keyframe);
  std::unordered_map<KeyFrameId, std::unordered_set<KeyFrameId>> connected_before;
  for (const std::shared_ptr<KeyFrame>& member : neighbourhood) {
    auto& before = connected_before[member->Id()];
    for (const std::shared_ptr<KeyFrame>& other : member->GetCovisibles()) before.insert(other->Id());
  }

  // Propagate the loop's Sim(3) over the neighbourhood (and the pending
  // keyframes, newer than the keyframe) through the relative poses the map
  // has there, and move the points with their observer. Tracking sees the
  // move as one step (it tracks under UpdateMutex) and follows it.
  std::vector<std::shared_ptr<KeyFrame>> moved = neighbourhood;
  for (const std::shared_ptr<KeyFrame>& newer : pending) {
    if (std::find(moved.begin(), moved.end(), newer) == moved.end()) moved.push_back(newer);
  }
  CorrectedPoses corrected;
  std::unordered_map<MapPointId, KeyFrameId> moved_by;
  {
    std::lock_guard<std::mutex> lock(map.UpdateMutex());
    const SE3 T_w_c = keyframe->T_w_c();
    for (const std::shared_ptr<KeyFrame>& member : moved) {
      const SE3 T_i_w = member->T_c_w();
      const Sim3 after = member == keyframe ? loop.S_c_w : Sim3(T_i_w * T_w_c) * loop.S_c_w;
      corrected[member->Id()] = {Sim3(T_i_w), after};
    }
    for (const std::shared_ptr<KeyFrame>& member : moved) {
      const CorrectedPose& c = corrected[member->Id()];
      const Sim3 S_new_old = c.after.inverse() * c.before;
      for (const std::shared_ptr<MapPoint>& point : member->GetMapPoints()) {
        if (!moved_by.emplace(point->Id(), member->Id()).second) continue;
        point->SetPosition(S_new_old * point->Position());
      }
      member->SetPose(c.after.ToSE3());
      member->RescaleMap(c.before.scale() / c.after.scale());
    }
    map.InformBigChange();
  }

  // Loop fusion: the current keyframe takes the loop side's points it
  // matched, then the loop side's points are fused into the neighbourhood.
  for (size_t i = 0; i < loop.matches.size(); ++i) {
    const std::shared_ptr<MapPoint>& loop_point = loop.matches[i];
    if (!loop_point || loop_point->IsBad()) continue;
    const std::shared_ptr<MapPoint> current = keyframe->GetMapPoint(i);
    if (current && !current->IsBad()) {
      if (current != loop_point) map.ReplaceMapPoint(current, loop_point);
    } else {
      map.AddObservation(keyframe, i, loop_point);
    }
  }
  for (const std::shared_ptr<KeyFrame>& member : neighbourhood) {
    if (!member->IsBad()) matcher_.Fuse(map, member, loop.loop_points, options_.fuse_radius_factor);
  }
  NewLinks loop_links;
  for (const std::shared_ptr<KeyFrame>& member : neighbourhood) {
    if (member->IsBad()) continue;
    for (const std::shared_ptr<MapPoint>& point : member->GetMapPoints()) point->UpdateNormalAndDepth();
    member->UpdateConnections(options_.covisibility_min_weight);
    const auto& before = connected_before[member->Id()];
    for (const std::shared_ptr<KeyFrame>& other : member->GetCovisibles()) {
      if (before.count(other->Id()) == 0 && corrected.count(other->Id()) == 0)
        loop_links[member->Id()].insert(other->Id());
    }
  }
  keyframe->AddLoopEdge(loop.loop);
  loop.loop->AddLoopEdge(keyframe);
  loop_links[keyframe->Id()].insert(loop.loop->Id());
  times.Add("fuse", timer.ElapsedMs());

  // The essential graph with the loop keyframe fixed; every point then
  // follows its reference keyframe (the one that moved it above, if any).
  timer.Restart();
  const EssentialGraph graph =
      BuildEssentialGraph(map, {loop.loop->Id()}, corrected, loop_links, options_.essential_min_weight);
  PoseGraphOptions graph_options;
  graph_options.max_iterations = options_.pose_graph_iterations;
  PoseGraphResult result = OptimizePoseGraph(graph.nodes, graph.edges, graph_options);
  // Pending keyframes have no edges yet: they keep their pose relative to the keyframe.
  const auto current = graph.index.find(keyframe->Id());
  for (const std::shared_ptr<KeyFrame>& newer : pending) {
    const auto it = graph.index.find(newer->Id());
    if (it == graph.index.end() || current == graph.index.end()) continue;
    result.S_c_w[it->second] = graph.nodes[it->second].S_c_w * graph.nodes[current->second].S_c_w.inverse() *
                               result.S_c_w[current->second];
  }
  ApplyEssentialGraph(map, graph, result.S_c_w, moved_by);
  times.Add("pose_graph", timer.ElapsedMs());

  map.InformBigChange();
  times.Add("total", total.ElapsedMs());
  return times;
}

double LoopClosing::GlobalBundleAdjustment(Map& map) {
  Timer timer;
  // What the BA starts from; the mapper keeps mapping (and Tracking making
  // keyframes) while it solves.
  const std::vector<std::shared_ptr<KeyFrame>> keyframes = map.GetAllKeyFrames();
  std::unordered_map<KeyFrameId, SE3> before;
  std::shared_ptr<KeyFrame> newest;
  for (const std::shared_ptr<KeyFrame>& keyframe : keyframes) {
    if (keyframe->IsBad()) continue;
    before.emplace(keyframe->Id(), keyframe->T_c_w());
    if (!newest || keyframe->Id() > newest->Id()) newest = keyframe;
  }
  if (!newest) return 0.0;
  std::unordered_set<MapPointId> adjusted;
  for (const std::shared_ptr<MapPoint>& point : map.GetAllMapPoints()) adjusted.insert(point->Id());
  BundleAdjustmentOptions ba;
  ba.max_iterations = options_.global_ba_iterations;
  ba.refine_iterations = 0;
  // Local mapping pauses before the result is written: a local BA begun on
  // the old map would otherwise write over part of it.
  PauseGuard paused;
  BundleAdjustMap(map, keyframes, ba, [&] {
    if (mapper_) paused = mapper_->Pause();
  });
  if (mapper_ && !paused.Active()) paused = mapper_->Pause();  // Nothing was solved.

  // Keyframes made meanwhile keep their pose relative to their nearest
  // adjusted ancestor in the spanning tree (not yet mapped: to the newest
  // adjusted keyframe); points made meanwhile follow their reference keyframe.
  std::vector<std::shared_ptr<MapPoint>> moved_points;
  {
    std::lock_guard<std::mutex> lock(map.UpdateMutex());
    CorrectedPoses corrected;
    for (const std::shared_ptr<KeyFrame>& keyframe : map.GetAllKeyFrames()) {
      if (keyframe->IsBad() || before.count(keyframe->Id()) > 0) continue;
      std::shared_ptr<KeyFrame> anchor = keyframe->GetParent();
      while (anchor && before.count(anchor->Id()) == 0) anchor = anchor->GetParent();
      if (!anchor) anchor = newest;
      const SE3 T_old = keyframe->T_c_w();
      const SE3 T_new = T_old * before.at(anchor->Id()).inverse() * anchor->T_c_w();
      corrected[keyframe->Id()] = {Sim3(T_old), Sim3(T_new)};
    }
    for (const std::shared_ptr<MapPoint>& point : map.GetAllMapPoints()) {
      if (point->IsBad() || adjusted.count(point->Id()) > 0) continue;
      const std::shared_ptr<KeyFrame> reference = point->ReferenceKeyFrame();
      const auto it = reference ? corrected.find(reference->Id()) : corrected.end();
      if (it == corrected.end()) continue;
      point->SetPosition(it->second.after.inverse() * (it->second.before * point->Position()));
      moved_points.push_back(point);
    }
    for (const std::shared_ptr<KeyFrame>& keyframe : map.GetAllKeyFrames()) {
      const auto it = corrected.find(keyframe->Id());
      if (it != corrected.end()) keyframe->SetPose(it->second.after.ToSE3());
    }
    map.InformBigChange();
  }
  for (const std::shared_ptr<MapPoint>& point : moved_points) point->UpdateNormalAndDepth();
  return timer.ElapsedMs();
}

}  // namespace fwslam
