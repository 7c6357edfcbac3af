#pragma once
// Typed ids of the map entities. A KeyFrameId cannot be passed where a
// MapPointId is expected; ids are unique across all maps of an Atlas (they come
// from one IdSource), so entities can move between maps when maps merge.

#include <atomic>
#include <cstdint>
#include <functional>
#include <ostream>

namespace fwslam {

template <typename Tag>
class TypedId {
 public:
  constexpr TypedId() = default;
  constexpr explicit TypedId(uint64_t value) : value_(value) {}
  constexpr uint64_t value() const { return value_; }
  constexpr bool operator==(TypedId other) const { return value_ == other.value_; }
  constexpr bool operator!=(TypedId other) const { return value_ != other.value_; }
  constexpr bool operator<(TypedId other) const { return value_ < other.value_; }
  constexpr bool operator>(TypedId other) const { return value_ > other.value_; }
  constexpr bool operator<=(TypedId other) const { return value_ <= other.value_; }
  constexpr bool operator>=(TypedId other) const { return value_ >= other.value_; }

 private:
  uint64_t value_ = 0;
};

template <typename Tag>
std::ostream& operator<<(std::ostream& os, TypedId<Tag> id) {
  return os << id.value();
}

using FrameId = TypedId<struct FrameIdTag>;
using KeyFrameId = TypedId<struct KeyFrameIdTag>;
using MapPointId = TypedId<struct MapPointIdTag>;
using MapId = TypedId<struct MapIdTag>;

/// The values the next ids of each kind will take (IdSource::Peek).
struct NextIds {
  uint64_t keyframe = 0;
  uint64_t map_point = 0;
  uint64_t map = 0;
};

/// Hands out ids; shared (std::shared_ptr) by an Atlas and all its Maps.
/// Thread-safe: the counters are atomics, no mutex needed.
class IdSource {
 public:
  KeyFrameId NextKeyFrameId() { return KeyFrameId(next_keyframe_++); }
  MapPointId NextMapPointId() { return MapPointId(next_map_point_++); }
  MapId NextMapId() { return MapId(next_map_++); }

  NextIds Peek() const { return {next_keyframe_.load(), next_map_point_.load(), next_map_.load()}; }
  /// Raises each counter to at least `next` (never lowers one), so that ids
  /// handed out after a map was loaded continue after the loaded ones and a
  /// second load cannot move a counter back. Safe against concurrent Next*().
  void EnsureAtLeast(const NextIds& next) {
    RaiseTo(next_keyframe_, next.keyframe);
    RaiseTo(next_map_point_, next.map_point);
    RaiseTo(next_map_, next.map);
  }

 private:
  static void RaiseTo(std::atomic<uint64_t>& counter, uint64_t value) {
    uint64_t current = counter.load();
    // On failure compare_exchange reloads `current`; stop once it is high enough.
    while (current < value && !counter.compare_exchange_weak(current, value)) {
    }
  }

  std::atomic<uint64_t> next_keyframe_{0};
  std::atomic<uint64_t> next_map_point_{0};
  std::atomic<uint64_t> next_map_{0};
};

}  // namespace fwslam

namespace std {
template <typename Tag>
struct hash<fwslam::TypedId<Tag>> {
  size_t operator()(fwslam::TypedId<Tag> id) const { return std::hash<uint64_t>()(id.value()); }
};
}  // namespace std
