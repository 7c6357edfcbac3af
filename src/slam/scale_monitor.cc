// ScaleMonitor: see scale_monitor.h.

#include "fwslam/slam/scale_monitor.h"

#include <vector>

#include "fwslam/core/error.h"
#include "fwslam/core/timer.h"

namespace fwslam {

ScaleMonitor::ScaleMonitor(const ScaleMonitorOptions& options) : options_(options) {
  if (!(options_.window_s > 0) || !(options_.max_change > 0 && options_.max_change < 1))
    throw Error("ScaleMonitor: window_s must be > 0 and max_change in (0, 1)");
}

void ScaleMonitor::Reset() {
  samples_.clear();
  have_map_ = false;
}

std::optional<ScaleCheck> ScaleMonitor::AddKeyFrame(MapId map, double timestamp, const Vec3& centre_w,
                                                    double median_depth) {
  if (!have_map_ || map != map_) {
    samples_.clear();
    map_ = map;
    have_map_ = true;
  }
  if (!(median_depth > 0)) return std::nullopt;  // A keyframe without points says nothing of the depth.
  samples_.push_back({timestamp, centre_w, median_depth});
  const double start = timestamp - 2 * options_.window_s;
  // Keep the last sample at or before the start of the older window.
  while (samples_.size() >= 2 && samples_[1].timestamp <= start) samples_.pop_front();
  if (samples_.front().timestamp > start) return std::nullopt;

  // The window border: the last sample at or before timestamp - window_s.
  size_t middle = 0;
  for (size_t i = 0; i < samples_.size(); ++i) {
    if (samples_[i].timestamp <= timestamp - options_.window_s) middle = i;
  }
  const Sample& first = samples_.front();
  const Sample& border = samples_[middle];
  const Sample& last = samples_.back();
  const double older_s = border.timestamp - first.timestamp;
  const double newer_s = last.timestamp - border.timestamp;
  if (!(older_s > 0 && newer_s > 0)) return std::nullopt;
  const double older_speed = (border.centre_w - first.centre_w).norm() / older_s;
  const double newer_speed = (last.centre_w - border.centre_w).norm() / newer_s;
  if (!(older_speed > 0)) return std::nullopt;  // Hovering: no speed to compare.
  std::vector<double> older_depths, newer_depths;
  for (size_t i = 0; i < samples_.size(); ++i) {
    (i <= middle ? older_depths : newer_depths).push_back(samples_[i].median_depth);
  }

  ScaleCheck check;
  check.timestamp = timestamp;
  check.speed_ratio = newer_speed / older_speed;
  check.depth_ratio = Median(newer_depths) / Median(older_depths);
  const double low = 1.0 - options_.max_change;
  const double high = 1.0 / low;
  check.collapse = (check.speed_ratio < low && check.depth_ratio < low) ||
                   (check.speed_ratio > high && check.depth_ratio > high);
  return check;
}

}  // namespace fwslam
