#include "essential_graph.h"

#include <algorithm>
#include <set>

namespace fwslam {
namespace {

/// A keyframe's pose in the graph before the optimization: corrected if moved, the map's otherwise.
Sim3 InitialPose(const KeyFrame& keyframe, const CorrectedPoses& corrected) {
  const auto it = corrected.find(keyframe.Id());
  return it == corrected.end() ? Sim3(keyframe.T_c_w()) : it->second.after;
}

/// The same pose as the map's relative poses knew it (before the correction).
Sim3 UncorrectedPose(const KeyFrame& keyframe, const CorrectedPoses& corrected) {
  const auto it = corrected.find(keyframe.Id());
  return it == corrected.end() ? Sim3(keyframe.T_c_w()) : it->second.before;
}

}  // namespace

EssentialGraph BuildEssentialGraph(const Map& map, const std::unordered_set<KeyFrameId>& fixed,
                                   const CorrectedPoses& corrected, const NewLinks& new_links, int min_weight) {
  EssentialGraph graph;
  std::vector<Sim3> uncorrected;
  for (const std::shared_ptr<KeyFrame>& keyframe : map.GetAllKeyFrames()) {
    if (keyframe->IsBad()) continue;
    graph.index.emplace(keyframe->Id(), graph.keyframes.size());
    graph.keyframes.push_back(keyframe);
    graph.nodes.push_back({InitialPose(*keyframe, corrected), fixed.count(keyframe->Id()) > 0});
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
    const auto it = graph.index.find(id);
    return it == graph.index.end() ? -1 : static_cast<int>(it->second);
  };
  // New links first: they are measured on the corrected poses.
  for (const auto& [id, links] : new_links) {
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

void ApplyEssentialGraph(Map& map, const EssentialGraph& graph, const std::vector<Sim3>& optimized,
                         const std::unordered_map<MapPointId, KeyFrameId>& anchors) {
  {
    std::lock_guard<std::mutex> lock(map.UpdateMutex());
    for (const std::shared_ptr<MapPoint>& point : map.GetAllMapPoints()) {
      if (point->IsBad()) continue;
      KeyFrameId reference;
      const auto anchor = anchors.find(point->Id());
      if (anchor != anchors.end()) {
        reference = anchor->second;
      } else if (const std::shared_ptr<KeyFrame> keyframe = point->ReferenceKeyFrame()) {
        reference = keyframe->Id();
      } else {
        continue;
      }
      const auto it = graph.index.find(reference);
      if (it == graph.index.end()) continue;
      const Sim3 S_new_old = optimized[it->second].inverse() * graph.nodes[it->second].S_c_w;
      point->SetPosition(S_new_old * point->Position());
    }
    for (size_t k = 0; k < graph.keyframes.size(); ++k) {
      graph.keyframes[k]->SetPose(optimized[k].ToSE3());
      graph.keyframes[k]->RescaleMap(graph.nodes[k].S_c_w.scale() / optimized[k].scale());
    }
  }
  for (const std::shared_ptr<MapPoint>& point : map.GetAllMapPoints()) {
    if (!point->IsBad()) point->UpdateNormalAndDepth();
  }
}

}  // namespace fwslam
