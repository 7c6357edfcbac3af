#pragma once
// Replays a recorded sequence at its camera's pace: each frame is handed when
// its timestamp comes due on a steady clock started at the first frame, as a
// live camera would deliver it (ORB-SLAM3's examples sleep the same way). A
// frame that comes due while the system is still busy is handed at once and
// counted late by how long it waited: bounded lateness means the system keeps
// up with the camera, lateness that grows means it does not.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "fwslam/core/timer.h"

namespace fwslam {

class RealtimePacer {
 public:
  /// Sleeps until the frame stamped `timestamp_s` is due; returns how late it
  /// is handed, ms (0 when on time; the first frame is always on time).
  double WaitFor(double timestamp_s) {
    if (!started_) {
      started_ = true;
      first_timestamp_s_ = timestamp_s;
      clock_.Restart();
      return 0.0;
    }
    const double due_ms = 1000.0 * (timestamp_s - first_timestamp_s_);
    const double now_ms = clock_.ElapsedMs();
    if (now_ms < due_ms) {
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(due_ms - now_ms));
      return 0.0;
    }
    return now_ms - due_ms;
  }

 private:
  bool started_ = false;
  double first_timestamp_s_ = 0.0;  ///< The first frame's stamp; its due time is the clock's start.
  Timer clock_;
};

/// Frame by frame, whether a live camera's frames reach the system later and
/// later: a frame's lateness is the wall time passed since the first frame
/// minus its camera time since then (how long it waited for the system).
/// Behind from a frame more than `enter_ms` late until one less than
/// `leave_ms` late (hysteresis, so that one slow frame does not flip it).
class LatenessMonitor {
 public:
  LatenessMonitor(double enter_ms, double leave_ms) : enter_ms_(enter_ms), leave_ms_(leave_ms) {}
  /// The frame stamped `timestamp_s` arrives `wall_ms` after some fixed
  /// origin; returns Behind() after it.
  bool Update(double timestamp_s, double wall_ms) {
    if (!started_) {
      started_ = true;
      first_timestamp_s_ = timestamp_s;
      first_wall_ms_ = wall_ms;
    }
    lateness_ms_ = (wall_ms - first_wall_ms_) - 1000.0 * (timestamp_s - first_timestamp_s_);
    if (lateness_ms_ > enter_ms_) behind_ = true;
    if (lateness_ms_ < leave_ms_) behind_ = false;
    return behind_;
  }
  bool Behind() const { return behind_; }
  double LatenessMs() const { return lateness_ms_; }

 private:
  double enter_ms_, leave_ms_;
  bool started_ = false, behind_ = false;
  double first_timestamp_s_ = 0.0, first_wall_ms_ = 0.0, lateness_ms_ = 0.0;
};

/// What a run's lateness says (all 0 for none).
struct LatenessSummary {
  double median_ms = 0.0;
  double max_ms = 0.0;
  double last_ms = 0.0;  ///< How far behind the camera the run ended.
  /// A frame taken L ms late waited while ceil(L / period) newer ones
  /// arrived: a camera buffering that many frames drops none.
  int camera_buffer_frames = 0;
  int frames_over_a_period = 0;  ///< Frames more than one frame period late.
};

inline LatenessSummary SummarizeLateness(const std::vector<double>& lateness_ms, double fps) {
  LatenessSummary s;
  if (lateness_ms.empty()) return s;
  const double period_ms = 1000.0 / fps;
  s.median_ms = Median(lateness_ms);
  s.max_ms = *std::max_element(lateness_ms.begin(), lateness_ms.end());
  s.last_ms = lateness_ms.back();
  s.camera_buffer_frames = static_cast<int>(std::ceil(s.max_ms / period_ms));
  s.frames_over_a_period = static_cast<int>(
      std::count_if(lateness_ms.begin(), lateness_ms.end(), [&](double ms) { return ms > period_ms; }));
  return s;
}

}  // namespace fwslam
