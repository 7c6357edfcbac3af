#include "fwslam/map/map_point.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "fwslam/core/error.h"
#include "fwslam/features/descriptor.h"
#include "fwslam/map/key_frame.h"

namespace fwslam {

MapPoint::MapPoint(MapPointId id, const Vec3& position_w, const std::shared_ptr<KeyFrame>& reference)
    : id_(id),
      first_keyframe_id_(reference ? reference->Id() : KeyFrameId()),
      position_w_(position_w),
      reference_(reference) {}

MapPoint::MapPoint(const MapPointData& data, const std::shared_ptr<KeyFrame>& reference)
    : id_(data.id),
      first_keyframe_id_(data.first_keyframe_id),
      position_w_(data.position_w),
      normal_(data.normal),
      min_distance_(data.min_distance),
      max_distance_(data.max_distance),
      reference_(reference),
      has_descriptor_(data.descriptor.has_value()),
      visible_(data.visible),
      found_(data.found) {
  const std::string name = "MapPoint " + std::to_string(id_.value());
  const std::optional<KeyFrameId> reference_id =
      reference ? std::optional<KeyFrameId>(reference->Id()) : std::nullopt;
  if (reference_id != data.reference_keyframe) throw Error(name + ": reference keyframe does not match its data");
  if (!position_w_.allFinite() || !normal_.allFinite()) throw Error(name + ": position or normal is not finite");
  if (!std::isfinite(min_distance_) || !std::isfinite(max_distance_) || !(min_distance_ >= 0) ||
      !(min_distance_ <= max_distance_)) {
    throw Error(name + ": distance range must be finite with 0 <= min <= max");
  }
  if (visible_ < 0 || found_ < 0) throw Error(name + ": visible and found counts must be >= 0");
  if (data.descriptor) descriptor_ = *data.descriptor;
}

MapPointData MapPoint::Data() const {
  MapPointData data;
  data.id = id_;
  data.first_keyframe_id = first_keyframe_id_;
  {
    std::lock_guard<std::mutex> lock(position_mutex_);
    data.position_w = position_w_;
    data.normal = normal_;
    data.min_distance = min_distance_;
    data.max_distance = max_distance_;
  }
  std::shared_ptr<KeyFrame> reference;
  {
    std::lock_guard<std::mutex> lock(features_mutex_);
    if (has_descriptor_) data.descriptor = descriptor_;
    reference = reference_.lock();
    data.visible = visible_;
    data.found = found_;
  }
  // Outside the point's lock: a point never holds its mutex while calling into a keyframe.
  if (reference && !reference->IsBad()) data.reference_keyframe = reference->Id();
  return data;
}

Vec3 MapPoint::Position() const {
  std::lock_guard<std::mutex> lock(position_mutex_);
  return position_w_;
}

void MapPoint::SetPosition(const Vec3& position_w) {
  std::lock_guard<std::mutex> lock(position_mutex_);
  position_w_ = position_w;
}

Vec3 MapPoint::Normal() const {
  std::lock_guard<std::mutex> lock(position_mutex_);
  return normal_;
}

double MapPoint::MinDistance() const {
  std::lock_guard<std::mutex> lock(position_mutex_);
  return min_distance_;
}

double MapPoint::MaxDistance() const {
  std::lock_guard<std::mutex> lock(position_mutex_);
  return max_distance_;
}

MapPoint::Geometry MapPoint::GetGeometry() const {
  std::lock_guard<std::mutex> lock(position_mutex_);
  return {position_w_, normal_, min_distance_, max_distance_};
}

void MapPoint::UpdateNormalAndDepth() {
  std::vector<std::pair<KeyFrameId, Observation>> observations;
  std::shared_ptr<KeyFrame> reference;
  {
    std::lock_guard<std::mutex> lock(features_mutex_);
    if (bad_) return;
    observations.assign(observations_.begin(), observations_.end());
    reference = reference_.lock();
  }
  if (observations.empty() || !reference) return;
  const Vec3 position = Position();

  Vec3 normal_sum = Vec3::Zero();
  int n = 0;
  for (const auto& [id, observation] : observations) {
    const std::shared_ptr<KeyFrame> keyframe = observation.keyframe.lock();
    if (!keyframe) continue;
    const Vec3 ray = position - keyframe->CameraCenter();
    if (ray.norm() <= 0) continue;
    normal_sum += ray.normalized();
    ++n;
  }
  const auto reference_observation =
      std::find_if(observations.begin(), observations.end(),
                   [&](const auto& entry) { return entry.first == reference->Id(); });
  if (n == 0 || reference_observation == observations.end()) return;

  // The reference keyframe saw the point at level L from distance d, so at
  // level 0 it would appear at distance d * scale(L) (the farthest it can be
  // detected) and at the top level at that distance / scale(top).
  const ScalePyramid& pyramid = reference->Pyramid();
  const int level = reference->UndistortedKeypoint(reference_observation->second.index).octave;
  const double distance = (position - reference->CameraCenter()).norm();
  const double max_distance = distance * pyramid.scale_factors[static_cast<size_t>(level)];
  const double min_distance = max_distance / pyramid.scale_factors.back();

  std::lock_guard<std::mutex> lock(position_mutex_);
  normal_ = normal_sum.normalized();
  max_distance_ = max_distance;
  min_distance_ = min_distance;
}

int MapPoint::PredictScale(double distance, const ScalePyramid& pyramid) const {
  const double max_distance = MaxDistance();
  const int top = pyramid.NumLevels() - 1;
  if (top == 0 || !(distance > 0) || !(max_distance > 0)) return 0;
  const double ratio = max_distance / distance;
  const int level = static_cast<int>(std::ceil(std::log(ratio) / std::log(pyramid.ScaleFactor())));
  return std::clamp(level, 0, top);
}

std::vector<std::pair<KeyFrameId, MapPoint::Observation>> MapPoint::Observations() const {
  std::lock_guard<std::mutex> lock(features_mutex_);
  return {observations_.begin(), observations_.end()};
}

size_t MapPoint::NumObservations() const {
  std::lock_guard<std::mutex> lock(features_mutex_);
  return observations_.size();
}

bool MapPoint::IsObservedBy(KeyFrameId keyframe) const {
  std::lock_guard<std::mutex> lock(features_mutex_);
  return observations_.count(keyframe) > 0;
}

std::optional<size_t> MapPoint::IndexIn(KeyFrameId keyframe) const {
  std::lock_guard<std::mutex> lock(features_mutex_);
  const auto it = observations_.find(keyframe);
  if (it == observations_.end()) return std::nullopt;
  return it->second.index;
}

std::shared_ptr<KeyFrame> MapPoint::ReferenceKeyFrame() const {
  std::lock_guard<std::mutex> lock(features_mutex_);
  return reference_.lock();
}

cv::Mat MapPoint::Descriptor() const {
  std::lock_guard<std::mutex> lock(features_mutex_);
  if (!has_descriptor_) return cv::Mat();
  cv::Mat descriptor(1, kDescriptorBytes, CV_8U);
  std::copy(descriptor_.begin(), descriptor_.end(), descriptor.ptr<uint8_t>(0));
  return descriptor;
}

bool MapPoint::GetDescriptor(std::array<uint8_t, kDescriptorBytes>* out) const {
  std::lock_guard<std::mutex> lock(features_mutex_);
  if (has_descriptor_) *out = descriptor_;
  return has_descriptor_;
}

void MapPoint::ComputeDistinctiveDescriptor() {
  std::vector<std::pair<KeyFrameId, Observation>> observations;
  {
    std::lock_guard<std::mutex> lock(features_mutex_);
    if (bad_) return;
    observations.assign(observations_.begin(), observations_.end());
  }
  // Descriptors are immutable parts of the keyframes' FeatureSets; the
  // shared_ptrs keep them alive while we read.
  std::vector<std::shared_ptr<KeyFrame>> holders;
  std::vector<const uint8_t*> descriptors;
  for (const auto& [id, observation] : observations) {
    std::shared_ptr<KeyFrame> keyframe = observation.keyframe.lock();
    if (!keyframe || keyframe->IsBad()) continue;
    descriptors.push_back(keyframe->Descriptor(observation.index));
    holders.push_back(std::move(keyframe));
  }
  if (descriptors.empty()) return;

  const size_t n = descriptors.size();
  std::vector<int> distances(n * n, 0);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const int d = DescriptorDistance(descriptors[i], descriptors[j]);
      distances[i * n + j] = d;
      distances[j * n + i] = d;
    }
  }
  size_t best = 0;
  int best_median = std::numeric_limits<int>::max();
  std::vector<int> row(n);
  for (size_t i = 0; i < n; ++i) {
    std::copy(distances.begin() + static_cast<long>(i * n),
              distances.begin() + static_cast<long>((i + 1) * n), row.begin());
    // Lower median over all n distances (including the zero to itself), so
    // the choice is the same for any order of the observations.
    std::nth_element(row.begin(), row.begin() + static_cast<long>((n - 1) / 2), row.end());
    const int median = row[(n - 1) / 2];
    if (median < best_median) {
      best_median = median;
      best = i;
    }
  }
  std::lock_guard<std::mutex> lock(features_mutex_);
  std::copy(descriptors[best], descriptors[best] + kDescriptorBytes, descriptor_.begin());
  has_descriptor_ = true;
}

void MapPoint::IncreaseVisible(int n) {
  std::lock_guard<std::mutex> lock(features_mutex_);
  visible_ += n;
}

void MapPoint::IncreaseFound(int n) {
  std::lock_guard<std::mutex> lock(features_mutex_);
  found_ += n;
}

int MapPoint::Visible() const {
  std::lock_guard<std::mutex> lock(features_mutex_);
  return visible_;
}

int MapPoint::Found() const {
  std::lock_guard<std::mutex> lock(features_mutex_);
  return found_;
}

double MapPoint::FoundRatio() const {
  std::lock_guard<std::mutex> lock(features_mutex_);
  return visible_ > 0 ? static_cast<double>(found_) / visible_ : 1.0;
}

std::shared_ptr<MapPoint> MapPoint::ReplacedBy() const {
  std::lock_guard<std::mutex> lock(features_mutex_);
  return replaced_by_;
}

void MapPoint::AddObservation(const std::shared_ptr<KeyFrame>& keyframe, size_t index) {
  std::lock_guard<std::mutex> lock(features_mutex_);
  observations_[keyframe->Id()] = Observation{keyframe, index};
  if (reference_.expired()) reference_ = keyframe;
}

void MapPoint::EraseObservation(KeyFrameId keyframe) {
  std::lock_guard<std::mutex> lock(features_mutex_);
  observations_.erase(keyframe);
  const std::shared_ptr<KeyFrame> reference = reference_.lock();
  if (!reference || reference->Id() == keyframe) {
    reference_.reset();
    // The oldest remaining observer becomes the reference (deterministic).
    for (const auto& [id, observation] : observations_) {
      if (!observation.keyframe.expired()) {
        reference_ = observation.keyframe;
        break;
      }
    }
  }
}

std::map<KeyFrameId, MapPoint::Observation> MapPoint::MarkBad(
    const std::shared_ptr<MapPoint>& replaced_by) {
  std::lock_guard<std::mutex> lock(features_mutex_);
  bad_ = true;
  replaced_by_ = replaced_by;
  std::map<KeyFrameId, Observation> observations;
  observations.swap(observations_);
  return observations;
}

}  // namespace fwslam
