#include "fwslam/map/key_frame.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "fwslam/core/error.h"
#include "fwslam/map/frame.h"
#include "fwslam/map/map_point.h"

namespace fwslam {

namespace {

/// Loaded rotations are orthonormal to ~1e-15 (they were written from exact
/// rotation matrices); this catches a corrupted or non-rotation matrix
/// without rejecting rounding.
constexpr double kRotationTolerance = 1e-6;

bool IsRotation(const Mat3& R) {
  return R.allFinite() && (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() < kRotationTolerance &&
         R.determinant() > 0;
}

std::string KeyFrameName(KeyFrameId id) { return "KeyFrame " + std::to_string(id.value()); }

}  // namespace

KeyFrame::KeyFrame(KeyFrameId id, const Frame& frame)
    : id_(id),
      frame_id_(frame.Id()),
      timestamp_(frame.Timestamp()),
      features_(frame.SharedFeatures()),
      R_virtual_real_(frame.R_virtual_real()),
      T_c_w_(frame.T_c_w()),
      map_points_(frame.NumFeatures()) {}

KeyFrame::KeyFrame(const KeyFrameData& data)
    : id_(data.id),
      frame_id_(data.source_frame_id),
      timestamp_(data.timestamp),
      features_(data.features),
      R_virtual_real_(data.R_virtual_real),
      T_c_w_(data.T_c_w),
      map_scale_(data.map_scale),
      protected_(data.is_protected) {
  if (!features_) throw Error(KeyFrameName(id_) + ": no features");
  if (!std::isfinite(timestamp_)) throw Error(KeyFrameName(id_) + ": timestamp is not finite");
  if (!IsRotation(T_c_w_.linear()) || !T_c_w_.translation().allFinite()) {
    throw Error(KeyFrameName(id_) + ": T_c_w is not a finite rigid transform");
  }
  if (!IsRotation(R_virtual_real_)) throw Error(KeyFrameName(id_) + ": R_virtual_real is not a rotation");
  if (!(map_scale_ > 0) || !std::isfinite(map_scale_)) {
    throw Error(KeyFrameName(id_) + ": map scale must be finite and positive");
  }
  map_points_.resize(features_->NumFeatures());
}

KeyFrameData KeyFrame::Data() const {
  KeyFrameData data;
  data.id = id_;
  data.source_frame_id = frame_id_;
  data.timestamp = timestamp_;
  data.features = features_;
  data.R_virtual_real = R_virtual_real_;
  {
    std::lock_guard<std::mutex> lock(pose_mutex_);
    data.T_c_w = T_c_w_;
    data.map_scale = map_scale_;
  }
  data.is_protected = IsProtected();
  return data;
}

KeyFramePoseAndScale KeyFrame::PoseAndScale() const {
  if (bad_) {
    // Erased: erased_ was frozen before bad_ was set, and the parent is held
    // strongly, so the chain ends at a live ancestor.
    if (const std::shared_ptr<KeyFrame> parent = GetParent()) {
      ErasedKeyFrame record;
      {
        std::lock_guard<std::mutex> lock(pose_mutex_);
        record = erased_;
      }
      return record.Follow(parent->PoseAndScale());
    }
  }
  std::lock_guard<std::mutex> lock(pose_mutex_);
  return {T_c_w_, map_scale_};
}

void KeyFrame::SetPose(const SE3& T_c_w) {
  std::lock_guard<std::mutex> lock(pose_mutex_);
  T_c_w_ = T_c_w;
}

void KeyFrame::RescaleMap(double factor) {
  // Checked under the lock MarkBad freezes with, so a rescale racing with the
  // erasure lands wholly before the frozen record or not at all.
  std::lock_guard<std::mutex> lock(pose_mutex_);
  if (frozen_) return;  // An erased keyframe follows its parent.
  map_scale_ *= factor;
}

KeyFrameOffset KeyFrameOffset::Measure(const SE3& T_c_w, const KeyFramePoseAndScale& reference) {
  return {T_c_w * reference.T_c_w.inverse(), reference.map_scale};
}

SE3 KeyFrameOffset::Apply(const KeyFramePoseAndScale& reference) const {
  SE3 T = T_c_ref;
  T.translation() *= ScaleChange(reference);
  return T * reference.T_c_w;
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
  // Map::EraseKeyFrame re-parents only live children (an erased keyframe
  // leaves its parent's child set), so this never happens in the map; a
  // caller doing it would make the pose diverge from the Map's record.
  if (bad_) throw Error("KeyFrame " + std::to_string(id_.value()) + ": erased, its parent is frozen");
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

KeyFrame::Erasure KeyFrame::MarkBad() {
  const std::shared_ptr<KeyFrame> parent = GetParent();
  const SE3 T_w_parent = parent ? parent->T_w_c() : SE3::Identity();
  const double parent_scale = parent ? parent->MapScale() : 1.0;
  Erasure erasure;
  {
    std::lock_guard<std::mutex> lock(pose_mutex_);
    erased_.id = id_;
    erased_.parent = parent ? parent->Id() : KeyFrameId();
    erased_.T_c_parent = T_c_w_ * T_w_parent;
    erased_.map_scale = map_scale_;
    erased_.parent_map_scale = parent_scale;
    frozen_ = true;
    erasure.record = erased_;
  }
  std::lock_guard<std::mutex> lock(connections_mutex_);
  bad_ = true;
  for (const auto& [id, connection] : connections_) {
    if (auto keyframe = connection.keyframe.lock()) erasure.connected.push_back(std::move(keyframe));
  }
  connections_.clear();
  ordered_.clear();
  return erasure;
}

}  // namespace fwslam
