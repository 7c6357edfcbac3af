// LoopClosing's correction: Sim(3) propagation over the current keyframe's
// neighbourhood, loop fusion, the essential-graph optimization and the points
// following their reference keyframes (see loop_closing.h, step 3).

#include <algorithm>
#include <map>
#include <set>

#include "fwslam/optimization/pose_graph.h"
#include "fwslam/slam/loop_closing.h"
#include "map_optimization.h"

namespace fwslam {
namespace {

/// Sim(3) poses of the keyframes the correction moved: before and after.
struct Corrected {
  Sim3 before;
  Sim3 after;
};

/// A keyframe's pose in the graph before the optimization: corrected for the
/// neighbourhood, the map's for the others.
Sim3 InitialPose(const KeyFrame& keyframe, const std::unordered_map<KeyFrameId, Corrected>& corrected) {
  const auto it = corrected.find(keyframe.Id());
  return it == corrected.end() ? Sim3(keyframe.T_c_w()) : it->second.after;
}

/// The same pose as the map's relative poses knew it (before the correction).
Sim3 UncorrectedPose(const KeyFrame& keyframe, const std::unordered_map<KeyFrameId, Corrected>& corrected) {
  const auto it = corrected.find(keyframe.Id());
  return it == corrected.end() ? Sim3(keyframe.T_c_w()) : it->second.before;
}

/// The essential graph over the map's keyframes: edges measured on the
/// uncorrected poses, except the new loop links, measured on the corrected ones.
struct EssentialGraph {
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  std::vector<PoseGraphNode> nodes;
  std::vector<PoseGraphEdge> edges;
};

EssentialGraph BuildEssentialGraph(const Map& map, const std::shared_ptr<KeyFrame>& loop_keyframe,
                                   const std::unordered_map<KeyFrameId, Corrected>& corrected,
                                   const std::map<KeyFrameId, std::unordered_set<KeyFrameId>>& loop_links,
                                   int min_weight) {
  EssentialGraph graph;
  std::unordered_map<KeyFrameId, int> index;
  std::vector<Sim3> uncorrected;
  for (const std::shared_ptr<KeyFrame>& keyframe : map.GetAllKeyFrames()) {
    if (keyframe->IsBad()) continue;
    index.emplace(keyframe->Id(), static_cast<int>(graph.keyframes.size()));
    graph.keyframes.push_back(keyframe);
    graph.nodes.push_back({InitialPose(*keyframe, corrected), keyframe == loop_keyframe});
    uncorrected.push_back(UncorrectedPose(*keyframe, corrected));
  }
  std::set<std::pair<int, int>> added;
  auto add = [&](int i, int j, bool use_corrected) {
    if (i == j || !added.insert({std::min(i, j), std::max(i, j)}).second) return;
    const Sim3& S_i = use_corrected ? graph.nodes[static_cast<size_t>(i)].S_c_w : uncorrected[static_cast<size_t>(i)];
    const Sim3& S_j = use_corrected ? graph.nodes[static_cast<size_t>(j)].S_c_w : uncorrected[static_cast<size_t>(j)];
    graph.edges.push_back({i, j, S_i * S_j.inverse(), 1.0});
  };
  auto find = [&](KeyFrameId id) {
    const auto it = index.find(id);
    return it == index.end() ? -1 : it->second;
  };
  // New loop links first: they are measured on the corrected poses.
  for (const auto& [id, links] : loop_links) {
    const int i = find(id);
    if (i < 0) continue;
    std::vector<KeyFrameId> sorted(links.begin(), links.end());
    std::sort(sorted.begin(), sorted.end());
    for (const KeyFrameId other : sorted) {
      const int j = find(other);
      if (j >= 0) add(i, j, true);
    }
  }
  for (size_t i = 0; i < graph.keyframes.size(); ++i) {
    const KeyFrame& keyframe = *graph.keyframes[i];
    const int self = static_cast<int>(i);
    if (const std::shared_ptr<KeyFrame> parent = keyframe.GetParent()) {
      const int j = find(parent->Id());
      if (j >= 0) add(self, j, false);
    }
    for (const std::shared_ptr<KeyFrame>& other : keyframe.GetLoopEdges()) {
      const int j = find(other->Id());
      if (j >= 0) add(self, j, false);
    }
    for (const std::shared_ptr<KeyFrame>& other : keyframe.GetCovisiblesWithWeight(min_weight)) {
      const int j = find(other->Id());
      if (j >= 0) add(self, j, false);
    }
  }
  return graph;
}

}  // namespace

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
  std::unordered_map<KeyFrameId, Corrected> corrected;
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
      const Corrected& c = corrected[member->Id()];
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
  std::map<KeyFrameId, std::unordered_set<KeyFrameId>> loop_links;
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
  const EssentialGraph graph = BuildEssentialGraph(map, loop.loop, corrected, loop_links, options_.essential_min_weight);
  PoseGraphOptions graph_options;
  graph_options.max_iterations = options_.pose_graph_iterations;
  PoseGraphResult result = OptimizePoseGraph(graph.nodes, graph.edges, graph_options);
  {
    std::unordered_map<KeyFrameId, size_t> index;
    for (size_t k = 0; k < graph.keyframes.size(); ++k) index.emplace(graph.keyframes[k]->Id(), k);
    // Pending keyframes have no edges yet: they keep their pose relative to the keyframe.
    const auto current = index.find(keyframe->Id());
    for (const std::shared_ptr<KeyFrame>& newer : pending) {
      const auto it = index.find(newer->Id());
      if (it == index.end() || current == index.end()) continue;
      result.S_c_w[it->second] = graph.nodes[it->second].S_c_w * graph.nodes[current->second].S_c_w.inverse() *
                                 result.S_c_w[current->second];
    }
    std::lock_guard<std::mutex> lock(map.UpdateMutex());
    for (const std::shared_ptr<MapPoint>& point : map.GetAllMapPoints()) {
      if (point->IsBad()) continue;
      KeyFrameId reference;
      const auto moved = moved_by.find(point->Id());
      if (moved != moved_by.end()) {
        reference = moved->second;
      } else if (const std::shared_ptr<KeyFrame> keyframe_ref = point->ReferenceKeyFrame()) {
        reference = keyframe_ref->Id();
      } else {
        continue;
      }
      const auto it = index.find(reference);
      if (it == index.end()) continue;
      const Sim3 S_new_old = result.S_c_w[it->second].inverse() * graph.nodes[it->second].S_c_w;
      point->SetPosition(S_new_old * point->Position());
    }
    for (size_t k = 0; k < graph.keyframes.size(); ++k) {
      graph.keyframes[k]->SetPose(result.S_c_w[k].ToSE3());
      graph.keyframes[k]->RescaleMap(graph.nodes[k].S_c_w.scale() / result.S_c_w[k].scale());
    }
  }
  for (const std::shared_ptr<MapPoint>& point : map.GetAllMapPoints()) {
    if (!point->IsBad()) point->UpdateNormalAndDepth();
  }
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
    std::unordered_map<KeyFrameId, Corrected> corrected;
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
