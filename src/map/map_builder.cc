#include "fwslam/map/map_builder.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "fwslam/core/error.h"

namespace fwslam {

namespace {

std::string Name(KeyFrameId id) { return "keyframe " + std::to_string(id.value()); }
std::string Name(MapPointId id) { return "map point " + std::to_string(id.value()); }

/// Walks `parent_of` up from every key and throws `on_cycle(key)` if a walk
/// comes back to a key it passed. O(n): each key is walked once.
template <typename Key, typename OnCycle>
void CheckAcyclic(const std::map<Key, Key>& parent_of, OnCycle on_cycle) {
  std::set<Key> done;
  for (const auto& [start, unused] : parent_of) {
    std::set<Key> path;
    Key current = start;
    while (!done.count(current)) {
      if (!path.insert(current).second) on_cycle(current);
      const auto parent = parent_of.find(current);
      if (parent == parent_of.end()) break;
      current = parent->second;
    }
    done.insert(path.begin(), path.end());
  }
}

}  // namespace

/// Assembles one Map from MapData, step by step. The map is not shared with
/// any other thread until Build returns it, so the containers are written
/// without the map's locks (the entities' own leaf locks are still taken
/// where their helpers take them). Not restored, by design: MapOptions (the
/// loader's) and BigChangeCount() (a new map starts at 0; Tracking watches it
/// change, not its value).
class MapBuilder::Assembler {
 public:
  Assembler(const MapData& data, std::shared_ptr<IdSource> ids, const MapOptions& options)
      : data_(data), map_(std::make_shared<Map>(data.id, std::move(ids), options)) {}

  std::shared_ptr<Map> Run() {
    AddKeyFrames();
    AddPoints();
    LinkObservations();
    LinkCovisibility();
    LinkSpanningTree();
    LinkLoopEdges();
    AddErasedKeyFrames();
    RaiseIdCounters();
    return map_;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw Error("MapData of map " + std::to_string(data_.id.value()) + ": " + what);
  }

  const std::shared_ptr<KeyFrame>& KeyFrameAt(KeyFrameId id, const std::string& where) const {
    const auto it = map_->keyframes_.find(id);
    if (it == map_->keyframes_.end()) Fail(where + " names " + Name(id) + ", which is not in the map");
    return it->second;
  }

  void AddKeyFrames() {
    for (const KeyFrameData& keyframe_data : data_.keyframes) {
      if (map_->keyframes_.count(keyframe_data.id)) Fail("duplicate " + Name(keyframe_data.id));
      std::shared_ptr<KeyFrame> keyframe;
      try {
        keyframe = std::make_shared<KeyFrame>(keyframe_data);
      } catch (const Error& e) {
        Fail(e.what());
      }
      map_->keyframes_.emplace(keyframe_data.id, std::move(keyframe));
    }
    if (data_.root) {
      map_->root_ = KeyFrameAt(*data_.root, "the root");
    } else if (!data_.keyframes.empty()) {
      Fail("keyframes but no root");
    }
  }

  void AddPoints() {
    for (const MapPointData& point_data : data_.points) {
      if (map_->map_points_.count(point_data.id)) Fail("duplicate " + Name(point_data.id));
      std::shared_ptr<KeyFrame> reference;
      if (point_data.reference_keyframe) {
        reference = KeyFrameAt(*point_data.reference_keyframe, Name(point_data.id) + "'s reference");
      }
      std::shared_ptr<MapPoint> point;
      try {
        point = std::make_shared<MapPoint>(point_data, reference);
      } catch (const Error& e) {
        Fail(e.what());
      }
      map_->map_points_.emplace(point_data.id, std::move(point));
    }
  }

  void LinkObservations() {
    for (const ObservationData& observation : data_.observations) {
      const std::string where = "observation of " + Name(observation.point) + " by " + Name(observation.keyframe);
      const std::shared_ptr<KeyFrame>& keyframe = KeyFrameAt(observation.keyframe, "an " + where);
      const auto point = map_->map_points_.find(observation.point);
      if (point == map_->map_points_.end()) Fail("an " + where + " names a point that is not in the map");
      if (observation.index >= keyframe->NumFeatures()) {
        Fail("the " + where + " is at keypoint " + std::to_string(observation.index) + " of " +
             std::to_string(keyframe->NumFeatures()));
      }
      if (!keyframe->map_points_[observation.index].expired()) {
        Fail("keypoint " + std::to_string(observation.index) + " of " + Name(observation.keyframe) +
             " sees two points");
      }
      if (point->second->observations_.count(observation.keyframe)) Fail("the " + where + " appears twice");
      keyframe->map_points_[observation.index] = point->second;
      point->second->observations_[observation.keyframe] = MapPoint::Observation{keyframe, observation.index};
    }
  }

  void LinkCovisibility() {
    for (const CovisibilityData& edge : data_.covisibility) {
      const std::string where = "covisibility edge " + Name(edge.keyframe) + " -> " + Name(edge.other);
      const std::shared_ptr<KeyFrame>& keyframe = KeyFrameAt(edge.keyframe, "a " + where);
      const std::shared_ptr<KeyFrame>& other = KeyFrameAt(edge.other, "a " + where);
      if (keyframe == other) Fail("a " + where + " to itself");
      if (edge.weight < 1) Fail("the " + where + " has weight " + std::to_string(edge.weight) + " (< 1)");
      if (!keyframe->connections_.emplace(edge.other, KeyFrame::Connection{other, edge.weight}).second) {
        Fail("the " + where + " appears twice");
      }
    }
    for (const auto& [id, keyframe] : map_->keyframes_) {
      std::lock_guard<std::mutex> lock(keyframe->connections_mutex_);
      keyframe->SortConnectionsLocked();
    }
  }

  void LinkSpanningTree() {
    // Validated whole before any link is made: parents are held strongly, so
    // linking a cycle and then throwing would leak it.
    std::map<KeyFrameId, KeyFrameId> parent_of;
    for (const SpanningTreeData& edge : data_.spanning_tree) {
      const std::string where = "spanning-tree edge " + Name(edge.child) + " -> " + Name(edge.parent);
      const std::shared_ptr<KeyFrame>& child = KeyFrameAt(edge.child, "a " + where);
      const std::shared_ptr<KeyFrame>& parent = KeyFrameAt(edge.parent, "a " + where);
      if (child == parent) Fail("a " + where + " to itself");
      if (child == map_->root_) Fail("the root has a parent (" + where + ")");
      if (!parent_of.emplace(edge.child, edge.parent).second) Fail(Name(edge.child) + " has two parents");
    }
    CheckAcyclic(parent_of, [&](KeyFrameId id) { Fail("the spanning tree has a cycle through " + Name(id)); });
    for (const auto& [child_id, parent_id] : parent_of) {
      const std::shared_ptr<KeyFrame>& child = map_->keyframes_.at(child_id);
      const std::shared_ptr<KeyFrame>& parent = map_->keyframes_.at(parent_id);
      child->parent_ = parent;
      child->first_connection_ = false;  // As UpdateConnections leaves a keyframe it attached.
      parent->children_[child_id] = child;
    }
  }

  void LinkLoopEdges() {
    for (const LoopEdgeData& edge : data_.loop_edges) {
      const std::string where = "loop edge " + Name(edge.keyframe) + " -> " + Name(edge.other);
      const std::shared_ptr<KeyFrame>& keyframe = KeyFrameAt(edge.keyframe, "a " + where);
      const std::shared_ptr<KeyFrame>& other = KeyFrameAt(edge.other, "a " + where);
      if (keyframe == other) Fail("a " + where + " to itself");
      // Not AddLoopEdge: that also protects the keyframe, whose protection is KeyFrameData's.
      if (!keyframe->loop_edges_.emplace(edge.other, other).second) Fail("the " + where + " appears twice");
    }
  }

  void AddErasedKeyFrames() {
    std::map<KeyFrameId, KeyFrameId> parent_of;
    for (const ErasedKeyFrame& record : data_.erased_keyframes) {
      const std::string name = "erased " + Name(record.id);
      if (map_->keyframes_.count(record.id)) Fail(name + " is also a live keyframe");
      if (!(record.map_scale > 0) || !std::isfinite(record.map_scale) || !(record.parent_map_scale > 0) ||
          !std::isfinite(record.parent_map_scale)) {
        Fail(name + ": map scales must be finite and positive");
      }
      if (!record.T_c_parent.matrix().allFinite()) Fail(name + ": T_c_parent is not finite");
      if (!map_->erased_keyframes_.emplace(record.id, record).second) Fail("duplicate " + name);
      parent_of.emplace(record.id, record.parent);
    }
    // Every chain of erased parents must end at a live keyframe.
    CheckAcyclic(parent_of, [&](KeyFrameId id) { Fail("erased keyframes form a cycle through " + Name(id)); });
    for (const auto& [id, parent] : parent_of) {
      if (!map_->keyframes_.count(parent) && !parent_of.count(parent)) {
        Fail("erased " + Name(id) + "'s parent " + Name(parent) + " is neither live nor erased");
      }
    }
  }

  void RaiseIdCounters() {
    NextIds next;
    next.map = data_.id.value() + 1;
    auto after_keyframe = [&](KeyFrameId id) { next.keyframe = std::max(next.keyframe, id.value() + 1); };
    for (const KeyFrameData& keyframe : data_.keyframes) after_keyframe(keyframe.id);
    for (const ErasedKeyFrame& record : data_.erased_keyframes) after_keyframe(record.id);
    for (const MapPointData& point : data_.points) {
      after_keyframe(point.first_keyframe_id);  // That keyframe may be gone, its id was used.
      next.map_point = std::max(next.map_point, point.id.value() + 1);
    }
    map_->ids_->EnsureAtLeast(next);
  }

  const MapData& data_;
  const std::shared_ptr<Map> map_;
};

std::shared_ptr<Map> MapBuilder::Build(const MapData& data, std::shared_ptr<IdSource> ids,
                                       const MapOptions& options) {
  if (!ids) throw Error("MapBuilder::Build: null IdSource");
  return Assembler(data, std::move(ids), options).Run();
}

MapData MapBuilder::Snapshot(Map& map) {
  std::lock_guard<std::mutex> graph_lock(map.graph_mutex_);
  MapData data;
  data.id = map.Id();
  std::map<KeyFrameId, std::shared_ptr<KeyFrame>> keyframes;
  std::map<MapPointId, std::shared_ptr<MapPoint>> points;
  {
    std::lock_guard<std::mutex> lock(map.map_mutex_);
    keyframes = map.keyframes_;
    points = map.map_points_;
    if (map.root_) data.root = map.root_->Id();
    for (const auto& [id, record] : map.erased_keyframes_) data.erased_keyframes.push_back(record);
  }
  auto in_map = [&](const std::shared_ptr<KeyFrame>& keyframe) {
    const auto it = keyframe ? keyframes.find(keyframe->Id()) : keyframes.end();
    return it != keyframes.end() && it->second == keyframe;
  };

  for (const auto& [id, keyframe] : keyframes) data.keyframes.push_back(keyframe->Data());
  for (const auto& [id, point] : points) {
    data.points.push_back(point->Data());
    MapPointData& point_data = data.points.back();
    if (point_data.reference_keyframe && !keyframes.count(*point_data.reference_keyframe)) {
      point_data.reference_keyframe.reset();
    }
  }
  for (const auto& [id, keyframe] : keyframes) {
    const std::vector<std::shared_ptr<MapPoint>> matches = keyframe->GetMapPointMatches();
    for (size_t i = 0; i < matches.size(); ++i) {
      const auto point = matches[i] ? points.find(matches[i]->Id()) : points.end();
      if (point != points.end() && point->second == matches[i]) data.observations.push_back({id, i, point->first});
    }
    std::vector<std::pair<KeyFrameId, int>> weights = keyframe->GetConnectionWeights();
    std::sort(weights.begin(), weights.end());
    for (const auto& [other, weight] : weights) {
      if (keyframes.count(other)) data.covisibility.push_back({id, other, weight});
    }
    if (const std::shared_ptr<KeyFrame> parent = keyframe->GetParent(); in_map(parent)) {
      data.spanning_tree.push_back({id, parent->Id()});
    }
    for (const std::shared_ptr<KeyFrame>& other : keyframe->GetLoopEdges()) {
      if (in_map(other)) data.loop_edges.push_back({id, other->Id()});
    }
  }
  return data;
}

}  // namespace fwslam
