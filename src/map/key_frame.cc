#include "fwslam/map/key_frame.h"

#include <algorithm>
#include <string>

#include "fwslam/core/error.h"
#include "fwslam/map/frame.h"
#include "fwslam/map/map_point.h"

namespace fwslam {

KeyFrame::KeyFrame(KeyFrameId id, const Frame& frame)
    : id_(id),
      frame_id_(frame.Id()),
      timestamp_(frame.Timestamp()),
      features_(frame.SharedFeatures()),
      T_c_w_(frame.T_c_w()),
      T_c_parent_(SE3::Identity()),
      map_points_(frame.NumFeatures()) {}

SE3 KeyFrame::T_c_w() const {
  if (bad_) {
    // Erased: T_c_parent_ was frozen before bad_ was set, and the parent is
    // held strongly, so the chain ends at a live ancestor. The offset scales
    // with the parent's map since then.
    const std::shared_ptr<KeyFrame> parent = GetParent();
    SE3 T_c_parent;
    double parent_scale_then = 1.0;
    {
      std::lock_guard<std::mutex> lock(pose_mutex_);
      T_c_parent = T_c_parent_;
      parent_scale_then = parent_map_scale_erased_;
    }
    if (parent) {
      T_c_parent.translation() *= parent->MapScale() / parent_scale_then;
      return T_c_parent * parent->T_c_w();
    }
  }
  std::lock_guard<std::mutex> lock(pose_mutex_);
  return T_c_w_;
}

void KeyFrame::SetPose(const SE3& T_c_w) {
  std::lock_guard<std::mutex> lock(pose_mutex_);
  T_c_w_ = T_c_w;
}

double KeyFrame::MapScale() const {
  const bool erased = bad_.load();  // Read first: the frozen values are written before bad_ is set.
  double own = 1.0;
  double parent_scale_then = 1.0;
  {
    std::lock_guard<std::mutex> lock(pose_mutex_);
    own = map_scale_;
    parent_scale_then = parent_map_scale_erased_;
  }
  if (erased) {
    if (const std::shared_ptr<KeyFrame> parent = GetParent()) return own * parent->MapScale() / parent_scale_then;
  }
  return own;
}

void KeyFrame::RescaleMap(double factor) {
  if (bad_) return;  // Frozen: an erased keyframe follows its parent.
  std::lock_guard<std::mutex> lock(pose_mutex_);
  map_scale_ *= factor;
}

KeyFrameOffset KeyFrameOffset::Measure(const SE3& T_c_w, const KeyFrame& reference) {
  return {T_c_w * reference.T_w_c(), reference.MapScale()};
}

SE3 KeyFrameOffset::Apply(const KeyFrame& reference) const {
  SE3 T = T_c_ref;
  T.translation() *= ScaleChange(reference);
  return T * reference.T_c_w();
}

std::shared_ptr<MapPoint> KeyFrame::GetMapPoint(size_t i) const {
  std::lock_guard<std::mutex> lock(features_mutex_);
  return map_points_.at(i).lock();
}

std::vector<std::shared_ptr<MapPoint>> KeyFrame::GetMapPointMatches() const {
  std::lock_guard<std::mutex> lock(features_mutex_);
  std::vector<std::shared_ptr<MapPoint>> points;
  points.reserve(map_points_.size());
  for (const std::weak_ptr<MapPoint>& point : map_points_) points.push_back(point.lock());
  return points;
}

std::vector<std::shared_ptr<MapPoint>> KeyFrame::GetMapPoints() const {
  std::vector<std::shared_ptr<MapPoint>> points;
  for (std::shared_ptr<MapPoint>& point : GetMapPointMatches()) {
    if (point && !point->IsBad()) points.push_back(std::move(point));
  }
  return points;
}

int KeyFrame::TrackedMapPoints(int min_observations) const {
  int count = 0;
  for (const std::shared_ptr<MapPoint>& point : GetMapPoints()) {
    if (static_cast<int>(point->NumObservations()) >= min_observations) ++count;
  }
  return count;
}

double KeyFrame::SceneDepthQuantile(double q) const {
  if (!(q >= 0 && q <= 1)) throw Error("KeyFrame::SceneDepthQuantile: q must be in [0, 1]");
  const SE3 T_c_w = this->T_c_w();
  std::vector<double> depths;
  for (const std::shared_ptr<MapPoint>& point : GetMapPoints()) depths.push_back((T_c_w * point->Position()).z());
  if (depths.empty()) return 0;
  const auto k = static_cast<size_t>(q * static_cast<double>(depths.size() - 1));
  std::nth_element(depths.begin(), depths.begin() + static_cast<long>(k), depths.end());
  return depths[k];
}

void KeyFrame::SetMapPointAt(size_t i, const std::shared_ptr<MapPoint>& point) {
  std::lock_guard<std::mutex> lock(features_mutex_);
  map_points_.at(i) = point;
}

void KeyFrame::ClearMapPointAt(size_t i) {
  std::lock_guard<std::mutex> lock(features_mutex_);
  map_points_.at(i).reset();
}

std::vector<std::shared_ptr<MapPoint>> KeyFrame::TakeAllMapPoints() {
  std::vector<std::weak_ptr<MapPoint>> taken(map_points_.size());
  {
    std::lock_guard<std::mutex> lock(features_mutex_);
    taken.swap(map_points_);
  }
  std::vector<std::shared_ptr<MapPoint>> points;
  for (const std::weak_ptr<MapPoint>& weak : taken) {
    if (std::shared_ptr<MapPoint> point = weak.lock()) points.push_back(std::move(point));
  }
  return points;
}

void KeyFrame::UpdateConnections(int min_shared_points) {
  if (bad_) return;
  // Count shared points per keyframe. Entity locks are taken one at a time.
  std::map<KeyFrameId, std::pair<std::shared_ptr<KeyFrame>, int>> counts;
  for (const std::shared_ptr<MapPoint>& point : GetMapPoints()) {
    for (const auto& [other_id, observation] : point->Observations()) {
      if (other_id == id_) continue;
      std::shared_ptr<KeyFrame> other = observation.keyframe.lock();
      if (!other || other->IsBad()) continue;
      auto& entry = counts[other_id];
      entry.first = std::move(other);
      ++entry.second;
    }
  }

  std::map<KeyFrameId, Connection> kept;
  for (const auto& [other_id, entry] : counts) {
    if (entry.second >= min_shared_points) kept[other_id] = Connection{entry.first, entry.second};
  }
  if (kept.empty() && !counts.empty()) {
    // No strong edge: keep the single best so the graph stays connected.
    auto best = counts.begin();
    for (auto it = counts.begin(); it != counts.end(); ++it) {
      if (it->second.second > best->second.second) best = it;
    }
    kept[best->first] = Connection{best->second.first, best->second.second};
  }

  const std::shared_ptr<KeyFrame> self = shared_from_this();
  for (const auto& [other_id, entry] : kept) entry.keyframe.lock()->AddConnection(self, entry.weight);

  std::vector<std::shared_ptr<KeyFrame>> vanished;
  std::shared_ptr<KeyFrame> new_parent;
  {
    std::lock_guard<std::mutex> lock(connections_mutex_);
    for (const auto& [other_id, connection] : connections_) {
      if (kept.count(other_id)) continue;
      if (auto other = connection.keyframe.lock()) vanished.push_back(std::move(other));
    }
    connections_ = kept;
    SortConnectionsLocked();
    if (first_connection_ && !parent_) {
      // The parent is the best covisible among older keyframes, so the tree
      // grows from the map's first keyframe (which stays the root) and can
      // never close a cycle.
      for (const auto& [other_id, weight] : ordered_) {
        if (other_id < id_) {
          new_parent = connections_[other_id].keyframe.lock();
          break;
        }
      }
      if (new_parent) {
        parent_ = new_parent;
        first_connection_ = false;
      }
    }
  }
  // Edges that lost their points (or fell below the threshold) go at both ends.
  for (const std::shared_ptr<KeyFrame>& other : vanished) other->EraseConnection(id_);
  if (new_parent) new_parent->AddChild(self);
}

void KeyFrame::AddConnection(const std::shared_ptr<KeyFrame>& other, int weight) {
  std::lock_guard<std::mutex> lock(connections_mutex_);
  if (bad_) return;
  connections_[other->Id()] = Connection{other, weight};
  SortConnectionsLocked();
}

void KeyFrame::EraseConnection(KeyFrameId other) {
  std::lock_guard<std::mutex> lock(connections_mutex_);
  if (connections_.erase(other) > 0) SortConnectionsLocked();
}

void KeyFrame::SortConnectionsLocked() {
  ordered_.clear();
  for (const auto& [id, connection] : connections_) ordered_.emplace_back(id, connection.weight);
  std::stable_sort(ordered_.begin(), ordered_.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
}

int KeyFrame::GetWeight(KeyFrameId other) const {
  std::lock_guard<std::mutex> lock(connections_mutex_);
  const auto it = connections_.find(other);
  return it == connections_.end() ? 0 : it->second.weight;
}

std::vector<std::pair<KeyFrameId, int>> KeyFrame::GetConnectionWeights() const {
  std::lock_guard<std::mutex> lock(connections_mutex_);
  return ordered_;
}

std::vector<std::shared_ptr<KeyFrame>> KeyFrame::GetCovisiblesWithWeight(int min_weight) const {
  std::lock_guard<std::mutex> lock(connections_mutex_);
  std::vector<std::shared_ptr<KeyFrame>> result;
  for (const auto& [id, weight] : ordered_) {
    if (weight < min_weight) break;
    // An edge to a keyframe erased since the last UpdateConnections() is skipped.
    auto keyframe = connections_.at(id).keyframe.lock();
    if (keyframe && !keyframe->IsBad()) result.push_back(std::move(keyframe));
  }
  return result;
}

std::vector<std::shared_ptr<KeyFrame>> KeyFrame::GetCovisibles() const {
  return GetCovisiblesWithWeight(std::numeric_limits<int>::min());
}

std::vector<std::shared_ptr<KeyFrame>> KeyFrame::GetBestCovisibles(size_t n) const {
  std::vector<std::shared_ptr<KeyFrame>> result = GetCovisibles();
  if (result.size() > n) result.resize(n);
  return result;
}

std::shared_ptr<KeyFrame> KeyFrame::GetParent() const {
  std::lock_guard<std::mutex> lock(connections_mutex_);
  return parent_;
}

std::vector<std::shared_ptr<KeyFrame>> KeyFrame::GetChildren() const {
  std::lock_guard<std::mutex> lock(connections_mutex_);
  std::vector<std::shared_ptr<KeyFrame>> children;
  for (const auto& [id, child] : children_) {
    if (auto keyframe = child.lock()) children.push_back(std::move(keyframe));
  }
  return children;
}

bool KeyFrame::HasChild(KeyFrameId child) const {
  std::lock_guard<std::mutex> lock(connections_mutex_);
  return children_.count(child) > 0;
}

void KeyFrame::ChangeParent(const std::shared_ptr<KeyFrame>& parent) {
  if (!parent || parent.get() == this) {
    throw Error("KeyFrame " + std::to_string(id_.value()) + ": invalid spanning-tree parent");
  }
  std::shared_ptr<KeyFrame> old_parent;
  {
    std::lock_guard<std::mutex> lock(connections_mutex_);
    old_parent = parent_;
    parent_ = parent;
    first_connection_ = false;
  }
  if (old_parent && old_parent != parent) old_parent->EraseChild(id_);
  parent->AddChild(shared_from_this());
}

void KeyFrame::AddChild(const std::shared_ptr<KeyFrame>& child) {
  std::lock_guard<std::mutex> lock(connections_mutex_);
  children_[child->Id()] = child;
}

void KeyFrame::EraseChild(KeyFrameId child) {
  std::lock_guard<std::mutex> lock(connections_mutex_);
  children_.erase(child);
}

void KeyFrame::AddLoopEdge(const std::shared_ptr<KeyFrame>& other) {
  std::lock_guard<std::mutex> lock(connections_mutex_);
  protected_ = true;  // A keyframe closing a loop must survive culling.
  loop_edges_[other->Id()] = other;
}

std::vector<std::shared_ptr<KeyFrame>> KeyFrame::GetLoopEdges() const {
  std::lock_guard<std::mutex> lock(connections_mutex_);
  std::vector<std::shared_ptr<KeyFrame>> edges;
  for (const auto& [id, other] : loop_edges_) {
    if (auto keyframe = other.lock()) edges.push_back(std::move(keyframe));
  }
  return edges;
}

void KeyFrame::SetProtected(bool is_protected) {
  std::lock_guard<std::mutex> lock(connections_mutex_);
  protected_ = is_protected;
}

bool KeyFrame::IsProtected() const {
  std::lock_guard<std::mutex> lock(connections_mutex_);
  return protected_;
}

std::vector<std::shared_ptr<KeyFrame>> KeyFrame::MarkBad() {
  const std::shared_ptr<KeyFrame> parent = GetParent();
  const SE3 T_w_parent = parent ? parent->T_w_c() : SE3::Identity();
  const double parent_scale = parent ? parent->MapScale() : 1.0;
  {
    std::lock_guard<std::mutex> lock(pose_mutex_);
    T_c_parent_ = T_c_w_ * T_w_parent;
    parent_map_scale_erased_ = parent_scale;
  }
  std::vector<std::shared_ptr<KeyFrame>> connected;
  std::lock_guard<std::mutex> lock(connections_mutex_);
  bad_ = true;
  for (const auto& [id, connection] : connections_) {
    if (auto keyframe = connection.keyframe.lock()) connected.push_back(std::move(keyframe));
  }
  connections_.clear();
  ordered_.clear();
  return connected;
}

}  // namespace fwslam
