#include "fwslam/map/map.h"

#include <algorithm>
#include <set>
#include <string>

#include "fwslam/core/error.h"

namespace fwslam {

void MapOptions::Check() const {
  if (min_point_observations < 1) throw Error("MapOptions: min_point_observations must be >= 1");
}

Map::Map(MapId id, std::shared_ptr<IdSource> ids, const MapOptions& options)
    : id_(id), ids_(std::move(ids)), options_(options) {
  if (!ids_) throw Error("Map: null IdSource");
  options_.Check();
}

std::shared_ptr<KeyFrame> Map::CreateKeyFrame(const Frame& frame) {
  if (!frame.HasPose()) {
    throw Error("Map::CreateKeyFrame: frame " + std::to_string(frame.Id().value()) + " has no pose");
  }
  auto keyframe = std::make_shared<KeyFrame>(ids_->NextKeyFrameId(), frame);
  AddKeyFrame(keyframe);
  return keyframe;
}

std::shared_ptr<MapPoint> Map::CreateMapPoint(const Vec3& position_w,
                                              const std::shared_ptr<KeyFrame>& reference) {
  auto point = std::make_shared<MapPoint>(ids_->NextMapPointId(), position_w, reference);
  AddMapPoint(point);
  return point;
}

void Map::AddKeyFrame(const std::shared_ptr<KeyFrame>& keyframe) {
  if (!keyframe) throw Error("Map::AddKeyFrame: null keyframe");
  std::lock_guard<std::mutex> lock(map_mutex_);
  if (erased_keyframes_.count(keyframe->Id()) || !keyframes_.emplace(keyframe->Id(), keyframe).second) {
    throw Error("Map::AddKeyFrame: duplicate keyframe id " + std::to_string(keyframe->Id().value()));
  }
  if (!root_) root_ = keyframe;
}

void Map::AddMapPoint(const std::shared_ptr<MapPoint>& point) {
  if (!point) throw Error("Map::AddMapPoint: null point");
  std::lock_guard<std::mutex> lock(map_mutex_);
  if (!map_points_.emplace(point->Id(), point).second) {
    throw Error("Map::AddMapPoint: duplicate map point id " + std::to_string(point->Id().value()));
  }
}

std::shared_ptr<KeyFrame> Map::GetKeyFrame(KeyFrameId id) const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  const auto it = keyframes_.find(id);
  if (it == keyframes_.end()) {
    throw Error("Map " + std::to_string(id_.value()) + ": no keyframe " + std::to_string(id.value()));
  }
  return it->second;
}

std::shared_ptr<MapPoint> Map::GetMapPoint(MapPointId id) const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  const auto it = map_points_.find(id);
  if (it == map_points_.end()) {
    throw Error("Map " + std::to_string(id_.value()) + ": no map point " + std::to_string(id.value()));
  }
  return it->second;
}

bool Map::HasKeyFrame(KeyFrameId id) const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return keyframes_.count(id) > 0;
}

bool Map::HasMapPoint(MapPointId id) const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return map_points_.count(id) > 0;
}

std::vector<std::shared_ptr<KeyFrame>> Map::GetAllKeyFrames() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  std::vector<std::shared_ptr<KeyFrame>> result;
  result.reserve(keyframes_.size());
  for (const auto& [id, keyframe] : keyframes_) result.push_back(keyframe);
  return result;
}

std::vector<std::shared_ptr<MapPoint>> Map::GetAllMapPoints() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  std::vector<std::shared_ptr<MapPoint>> result;
  result.reserve(map_points_.size());
  for (const auto& [id, point] : map_points_) result.push_back(point);
  return result;
}

size_t Map::NumKeyFrames() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return keyframes_.size();
}

size_t Map::NumMapPoints() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return map_points_.size();
}

std::shared_ptr<KeyFrame> Map::RootKeyFrame() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return root_;
}

KeyFrameId Map::MaxKeyFrameId() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return keyframes_.empty() ? KeyFrameId() : keyframes_.rbegin()->first;
}

std::optional<KeyFramePoseAndScale> Map::ResolveKeyFrame(KeyFrameId id) const {
  // Copy the records up to the first live ancestor under the lock (they are
  // immutable), compute outside it. Were that ancestor erased meanwhile, its
  // KeyFrame follows its own record with the same values, so the result is
  // the same either way.
  std::vector<ErasedKeyFrame> chain;
  std::shared_ptr<KeyFrame> ancestor;
  {
    std::lock_guard<std::mutex> lock(map_mutex_);
    KeyFrameId current = id;
    while (!ancestor) {
      if (const auto live = keyframes_.find(current); live != keyframes_.end()) {
        ancestor = live->second;
      } else if (const auto erased = erased_keyframes_.find(current); erased != erased_keyframes_.end()) {
        chain.push_back(erased->second);
        current = erased->second.parent;
      } else if (chain.empty()) {
        return std::nullopt;
      } else {
        // EraseKeyFrame only erases keyframes with a live parent and Clear
        // drops all records, so a chain always ends at a live keyframe.
        throw Error("Map " + std::to_string(id_.value()) + ": erased keyframe " +
                    std::to_string(chain.back().id.value()) + " has an unknown parent " +
                    std::to_string(current.value()));
      }
    }
  }
  KeyFramePoseAndScale resolved = ancestor->PoseAndScale();
  for (auto record = chain.rbegin(); record != chain.rend(); ++record) resolved = record->Follow(resolved);
  return resolved;
}

bool Map::HasErasedKeyFrame(KeyFrameId id) const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return erased_keyframes_.count(id) > 0;
}

size_t Map::NumErasedKeyFrames() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return erased_keyframes_.size();
}

void Map::AddObservation(const std::shared_ptr<KeyFrame>& keyframe, size_t index,
                         const std::shared_ptr<MapPoint>& point) {
  if (!keyframe || !point) throw Error("Map::AddObservation: null keyframe or point");
  if (index >= keyframe->NumFeatures()) {
    throw Error("Map::AddObservation: keypoint " + std::to_string(index) + " out of range in keyframe " +
                std::to_string(keyframe->Id().value()));
  }
  std::lock_guard<std::mutex> lock(graph_mutex_);
  if (point->IsBad()) return;
  const std::shared_ptr<MapPoint> previous = keyframe->GetMapPoint(index);
  if (previous != point) {
    if (previous) DropObservationLocked(previous, keyframe->Id());
    if (const std::optional<size_t> old_index = point->IndexIn(keyframe->Id())) {
      keyframe->ClearMapPointAt(*old_index);
    }
  }
  keyframe->SetMapPointAt(index, point);
  point->AddObservation(keyframe, index);
}

int Map::AddObservations(const std::shared_ptr<KeyFrame>& keyframe, const Frame& frame) {
  if (!keyframe || &keyframe->Features() != &frame.Features()) {
    throw Error("Map::AddObservations: keyframe " + (keyframe ? std::to_string(keyframe->Id().value()) : "null") +
                " was not made from frame " + std::to_string(frame.Id().value()));
  }
  int linked = 0;
  for (size_t i = 0; i < frame.NumFeatures(); ++i) {
    const std::shared_ptr<MapPoint>& point = frame.GetMapPoint(i);
    if (!point || frame.IsOutlier(i) || point->IsBad()) continue;
    AddObservation(keyframe, i, point);
    ++linked;
  }
  return linked;
}

bool Map::EraseObservation(const std::shared_ptr<KeyFrame>& keyframe, size_t index) {
  if (!keyframe) throw Error("Map::EraseObservation: null keyframe");
  std::lock_guard<std::mutex> lock(graph_mutex_);
  const std::shared_ptr<MapPoint> point = keyframe->GetMapPoint(index);
  if (!point) return false;
  keyframe->ClearMapPointAt(index);
  return DropObservationLocked(point, keyframe->Id());
}

bool Map::DropObservationLocked(const std::shared_ptr<MapPoint>& point, KeyFrameId keyframe) {
  if (point->IsBad()) return false;
  point->EraseObservation(keyframe);
  if (static_cast<int>(point->NumObservations()) >= options_.min_point_observations) return false;
  EraseMapPointLocked(point, nullptr);
  return true;
}

void Map::EraseMapPoint(MapPointId id) {
  std::lock_guard<std::mutex> lock(graph_mutex_);
  std::shared_ptr<MapPoint> point;
  {
    std::lock_guard<std::mutex> map_lock(map_mutex_);
    const auto it = map_points_.find(id);
    if (it == map_points_.end()) return;
    point = it->second;
  }
  EraseMapPointLocked(point, nullptr);
}

void Map::EraseMapPointLocked(const std::shared_ptr<MapPoint>& point,
                              const std::shared_ptr<MapPoint>& replaced_by) {
  for (const auto& [keyframe_id, observation] : point->MarkBad(replaced_by)) {
    const std::shared_ptr<KeyFrame> keyframe = observation.keyframe.lock();
    if (keyframe && keyframe->GetMapPoint(observation.index) == point) {
      keyframe->ClearMapPointAt(observation.index);
    }
  }
  std::lock_guard<std::mutex> map_lock(map_mutex_);
  map_points_.erase(point->Id());
}

void Map::ReplaceMapPoint(const std::shared_ptr<MapPoint>& old, const std::shared_ptr<MapPoint>& by) {
  if (!old || !by) throw Error("Map::ReplaceMapPoint: null point");
  if (old == by) return;
  std::lock_guard<std::mutex> lock(graph_mutex_);
  // Both must be live; a point erased meanwhile by another thread ends the merge.
  if (old->IsBad() || by->IsBad()) return;
  const int visible = old->Visible();
  const int found = old->Found();
  for (const auto& [keyframe_id, observation] : old->MarkBad(by)) {
    const std::shared_ptr<KeyFrame> keyframe = observation.keyframe.lock();
    if (!keyframe) continue;
    if (by->IsObservedBy(keyframe_id)) {
      if (keyframe->GetMapPoint(observation.index) == old) keyframe->ClearMapPointAt(observation.index);
    } else {
      keyframe->SetMapPointAt(observation.index, by);
      by->AddObservation(keyframe, observation.index);
    }
  }
  by->IncreaseVisible(visible);
  by->IncreaseFound(found);
  by->ComputeDistinctiveDescriptor();
  std::lock_guard<std::mutex> map_lock(map_mutex_);
  map_points_.erase(old->Id());
}

bool Map::EraseKeyFrame(KeyFrameId id) {
  std::lock_guard<std::mutex> lock(graph_mutex_);
  std::shared_ptr<KeyFrame> keyframe;
  {
    std::lock_guard<std::mutex> map_lock(map_mutex_);
    const auto it = keyframes_.find(id);
    if (it == keyframes_.end() || it->second == root_) return false;
    keyframe = it->second;
  }
  if (keyframe->IsProtected() || !keyframe->GetParent()) return false;

  const KeyFrame::Erasure erasure = keyframe->MarkBad();
  for (const std::shared_ptr<KeyFrame>& other : erasure.connected) other->EraseConnection(id);
  for (const std::shared_ptr<MapPoint>& point : keyframe->TakeAllMapPoints()) {
    DropObservationLocked(point, id);
  }
  ReparentChildrenLocked(keyframe);
  // Out of its parent's child set, nobody re-parents it again (and
  // KeyFrame::ChangeParent refuses an erased keyframe): the record stays true.
  keyframe->GetParent()->EraseChild(id);

  std::lock_guard<std::mutex> map_lock(map_mutex_);
  keyframes_.erase(id);
  erased_keyframes_.emplace(id, erasure.record);
  return true;
}

void Map::ReparentChildrenLocked(const std::shared_ptr<KeyFrame>& keyframe) {
  const std::shared_ptr<KeyFrame> parent = keyframe->GetParent();
  std::vector<std::shared_ptr<KeyFrame>> children = keyframe->GetChildren();
  std::map<KeyFrameId, std::shared_ptr<KeyFrame>> candidates{{parent->Id(), parent}};
  // Greedy: repeatedly attach the child with the strongest covisibility edge
  // to any candidate; each re-parented child becomes a candidate itself, so a
  // subtree's structure follows its covisibility.
  while (!children.empty()) {
    int best_weight = 0;
    size_t best_child = 0;
    std::shared_ptr<KeyFrame> best_parent;
    for (size_t c = 0; c < children.size(); ++c) {
      for (const auto& [other_id, weight] : children[c]->GetConnectionWeights()) {
        const auto candidate = candidates.find(other_id);
        if (candidate == candidates.end() || weight <= best_weight) continue;
        best_weight = weight;
        best_child = c;
        best_parent = candidate->second;
      }
    }
    if (!best_parent) break;
    children[best_child]->ChangeParent(best_parent);
    candidates.emplace(children[best_child]->Id(), children[best_child]);
    children.erase(children.begin() + static_cast<long>(best_child));
  }
  for (const std::shared_ptr<KeyFrame>& child : children) child->ChangeParent(parent);
}

void Map::Clear() {
  std::lock_guard<std::mutex> lock(graph_mutex_);
  std::map<KeyFrameId, std::shared_ptr<KeyFrame>> keyframes;
  std::map<MapPointId, std::shared_ptr<MapPoint>> points;
  {
    std::lock_guard<std::mutex> map_lock(map_mutex_);
    keyframes.swap(keyframes_);
    points.swap(map_points_);
    root_.reset();
    erased_keyframes_.clear();
  }
  // Mark everything bad so Frames still holding points see it.
  for (const auto& [id, point] : points) point->MarkBad(nullptr);
  for (const auto& [id, keyframe] : keyframes) keyframe->MarkBad();
}

void Map::MergeInto(const std::shared_ptr<Map>& survivor) {
  if (!survivor || survivor.get() == this) throw Error("Map::MergeInto: map " + std::to_string(id_.value()) +
                                                       " cannot be merged into itself or a null map");
  std::lock_guard<std::mutex> graph(graph_mutex_);
  std::lock_guard<std::mutex> survivor_graph(survivor->graph_mutex_);
  std::lock_guard<std::mutex> containers(map_mutex_);
  std::lock_guard<std::mutex> survivor_containers(survivor->map_mutex_);
  if (merged_into_) throw Error("Map::MergeInto: map " + std::to_string(id_.value()) + " was merged already");
  if (survivor->merged_into_) {
    throw Error("Map::MergeInto: map " + std::to_string(survivor->id_.value()) + " was merged itself");
  }
  // Checked before anything moves, so a failure leaves both maps as they were.
  for (const auto& [id, keyframe] : keyframes_) {
    if (survivor->keyframes_.count(id) || survivor->erased_keyframes_.count(id)) {
      throw Error("Map::MergeInto: keyframe " + std::to_string(id.value()) + " is in both maps");
    }
  }
  for (const auto& [id, record] : erased_keyframes_) {
    if (survivor->keyframes_.count(id) || survivor->erased_keyframes_.count(id)) {
      throw Error("Map::MergeInto: keyframe " + std::to_string(id.value()) + " is in both maps");
    }
  }
  for (const auto& [id, point] : map_points_) {
    if (survivor->map_points_.count(id)) {
      throw Error("Map::MergeInto: map point " + std::to_string(id.value()) + " is in both maps");
    }
  }
  survivor->keyframes_.merge(keyframes_);
  survivor->map_points_.merge(map_points_);
  survivor->erased_keyframes_.merge(erased_keyframes_);
  if (!survivor->root_) survivor->root_ = root_;
  std::vector<MapId>& absorbed = survivor->absorbed_;
  absorbed.push_back(id_);
  absorbed.insert(absorbed.end(), absorbed_.begin(), absorbed_.end());
  std::sort(absorbed.begin(), absorbed.end());
  keyframes_.clear();
  map_points_.clear();
  erased_keyframes_.clear();
  root_.reset();
  merged_into_ = survivor;
}

std::shared_ptr<Map> Map::MergedInto() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return merged_into_;
}

bool Map::Absorbed(MapId id) const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return std::binary_search(absorbed_.begin(), absorbed_.end(), id);
}

std::vector<MapId> Map::AbsorbedMaps() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return absorbed_;
}

std::shared_ptr<Map> SurvivingMap(std::shared_ptr<Map> map) {
  while (map) {
    std::shared_ptr<Map> next = map->MergedInto();
    if (!next) break;
    map = std::move(next);
  }
  return map;
}

}  // namespace fwslam
