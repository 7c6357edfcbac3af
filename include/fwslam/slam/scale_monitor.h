#pragma once
// ScaleMonitor: a self-check for a monocular map whose scale collapses (or
// explodes) while tracking still says OK. A map that keeps a wrong geometry
// (e.g. a low-parallax initialization that took the camera to be flying into
// the ground) stays self-consistent frame to frame, so match counts and
// reprojection errors look healthy; what gives it away is that the keyframes'
// speed and the scene depth they see, both in map units, shrink together. A
// real flight changes one without the other: a descent brings the scene
// closer at the same speed, a slowdown keeps the depth. The monitor compares,
// at each keyframe, the last `window_s` seconds with the `window_s` before:
// both ratios beyond `max_change` in the same direction is a collapse.
// Tracking thread only.

#include <deque>
#include <optional>

#include "fwslam/core/types.h"
#include "fwslam/map/ids.h"

namespace fwslam {

struct ScaleMonitorOptions {
  double window_s = 2.0;    ///< Length of each of the two compared windows, s.
  double max_change = 0.25; ///< Fraction both ratios must fall below 1 - this (or rise above 1 / (1 - this)).
};

/// One keyframe's comparison of its last window with the one before.
struct ScaleCheck {
  double timestamp = 0.0;    ///< Of the keyframe, s.
  double speed_ratio = 1.0;  ///< Keyframe speed (map units / s), last window over the one before.
  double depth_ratio = 1.0;  ///< Median scene depth (map units), last window over the one before.
  bool collapse = false;     ///< Both ratios moved beyond max_change in the same direction.
};

/// A collapse Tracking found: where, and what it did about it.
struct ScaleCollapse {
  int frame_index = 0;      ///< Push index of the frame whose keyframe showed it.
  ScaleCheck check;
  bool map_dropped = false;  ///< The map shrank while young: dropped and initialized again.
};

class ScaleMonitor {
 public:
  explicit ScaleMonitor(const ScaleMonitorOptions& options);

  /// A keyframe of `map` at `timestamp` with camera centre `centre_w` and the
  /// median depth of its points (map units). A keyframe of another map than
  /// the last one starts the history again. Returns the check once two full
  /// windows of keyframes are there.
  std::optional<ScaleCheck> AddKeyFrame(MapId map, double timestamp, const Vec3& centre_w, double median_depth);
  void Reset();

 private:
  struct Sample {
    double timestamp;
    Vec3 centre_w;
    double median_depth;
  };
  const ScaleMonitorOptions options_;
  MapId map_;
  bool have_map_ = false;
  std::deque<Sample> samples_;  ///< Oldest first, spanning at most two windows and one keyframe.
};

}  // namespace fwslam
